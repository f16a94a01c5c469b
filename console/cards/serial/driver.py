"""SerialCard: the Card interface over the serial protocol (docs/card-protocol.md) with pyserial."""

from __future__ import annotations

import time

from console.cards.base import AXIS_COUNT, CardReading, CardStatus
from console.cards.serial import frames as fr
from console.cards.serial.decoder import StreamDecoder
from console.cards.serial.errors import ErrorCounter
from console.cards.serial.port import DEFAULT_BAUD, LinkLost, Port
from console.cards.serial.session import Stepper, ask, clear_card_fault, handshake, reconnect

LOST_AFTER_MISSES = 3          # consecutive periods without a good reply = link lost


class SerialCardError(ConnectionError):
    """open() failed: no card answers, or it does not match the profile."""


class SerialCard:
    """A card on a serial link; read()/write() never raise once open: faults go into CardStatus."""

    name = "serial"

    def __init__(self, path_or_url: str, profile, *, baudrate: int = DEFAULT_BAUD,
                 reply_timeout_s: float | None = None, watchdog_s: float | None = None):
        self.path = path_or_url
        self.profile = profile
        self.period_s = profile.period_s
        # The reply to a write must be back before the next read needs it: by default 0.8 period.
        self.reply_timeout_s = 0.8 * self.period_s if reply_timeout_s is None else reply_timeout_s
        self.watchdog_s = max(5 * self.period_s, 0.02) if watchdog_s is None else watchdog_s
        self.port = Port(path_or_url, baudrate=baudrate, write_timeout_s=max(self.period_s, 0.01))
        self.decoder = StreamDecoder(fr.card_frame_sizes(None))
        self.errors = ErrorCounter()
        self.hello: dict = {}
        self.sent_log: list[tuple[int, list[int], bool]] | None = None   # tests: (tick, dac, enable)
        self._codec: fr.CardCyclicCodec | None = None
        self._latest = fr.CardCyclic()
        self._latest_seen = False
        self._replies: dict[int, fr.Frame] = {}
        self._req_id = 0
        self._tick = 0                      # tick of the next host cyclic frame
        self._awaiting: int | None = None   # tick whose reply the next read() wants
        self._write_time = 0.0
        self._fresh = False
        self._misses = 0
        self._lost = ""
        self._bad_seen = 0
        self._arm_gen = [0] * AXIS_COUNT
        self._t0 = time.monotonic()
        self.good_frames = 0
        self.missing_frames = 0
        self.stale_frames = 0               # discarded: not the answer to the tick awaited (docs/decisions.md)
        self._last_card_seq: int | None = None
        self._clearing: Stepper | None = None   # a reset or reconnect the engine steps once per sample
        self._reconnecting = False

    # --- Card interface -------------------------------------------------
    def open(self) -> None:
        """Open the port and run the handshake to its end (blocking: before the loop, or in a tool)."""
        self._lost, self._misses, self._awaiting, self._replies = "", 0, None, {}
        self.errors.reset()
        try:
            self.port.open()
        except LinkLost as exc:
            raise SerialCardError(str(exc)) from None
        ok, reason = Stepper(handshake(self)).run(self)
        if not ok:
            self.port.close()
            raise SerialCardError(reason)

    def read(self) -> CardReading:
        if not self._lost and self._awaiting is not None:
            self._await_reply()
        clearing = self._clearing
        if clearing is not None and clearing.result is None:
            self._step_clearing()
        return self._reading()

    def write(self, dac_counts: list[int], enable: bool) -> None:
        if self._lost:
            return
        lim = self.profile.dac_max_counts
        dac = [max(-lim, min(lim, int(d))) for d in dac_counts]
        tick = self._tick
        self._tick += 1
        payload = fr.HostCyclic(dac, bool(enable), self._arm_gen).to_payload()
        if self.sent_log is not None:
            self.sent_log.append((tick & fr.SEQ_MASK, dac, bool(enable)))
        try:
            self.port.write(fr.pack(fr.HOST_CYCLIC, tick, self._clock_us(), payload))
        except LinkLost as exc:
            self._lose(str(exc))
            return
        self._awaiting = tick & fr.SEQ_MASK
        self._fresh = False
        self._write_time = time.monotonic()

    def arm_index(self, axis: int) -> None:
        self._arm_gen[axis] = (self._arm_gen[axis] + 1) & 0xFF   # a level: survives a lost frame

    def close(self) -> None:
        self.port.close()
        self._lost = self._lost or "closed"

    # --- extras (the SimCard has clear_faults too) ------------------------
    def clear_faults(self) -> bool:
        """Clear the card's latched fault (RESET) and the host's error counter; True if the card agreed.

        After a lost link this reconnects (close, open, handshake); False if the card is still gone.
        Blocking (tests, tools): the engine uses start_clear_faults(), which never waits.
        """
        self._begin_clearing()
        self._clearing.run(self)
        self._cleared()
        return self._clearing.result[0]

    def start_clear_faults(self) -> None:
        """Begin a reset (RESET on a live link) or a reconnect (after a lost one); each read() steps it.

        While the link is up the cyclic frames go on every period meanwhile; a reconnect sends only
        its requests (the RESET it sends disarms the card's watchdog until the next cyclic frame).
        """
        self._begin_clearing()
        self._step_clearing()           # the first request goes out now

    @property
    def clearing(self) -> bool:
        """A reset or reconnect is in progress."""
        return self._clearing is not None and self._clearing.result is None

    def clear_faults_result(self) -> tuple[bool, str] | None:
        """None while clearing; then (ok, reason) of the last start_clear_faults() (None if none ran)."""
        return None if self._clearing is None else self._clearing.result

    def _begin_clearing(self) -> None:
        self._reconnecting = bool(self._lost)
        self._clearing = Stepper(reconnect(self) if self._reconnecting else clear_card_fault(self))

    def _step_clearing(self) -> None:
        if self._clearing.result is None:
            self._clearing.step(self)
            self._cleared()

    def _cleared(self) -> None:
        """What a finished exchange means for the link."""
        clearing, reconnecting = self._clearing, self._reconnecting
        if clearing.result is None:
            return
        ok, reason = clearing.result
        if reconnecting and ok:         # a new session: the link is up again
            self._lost, self._misses, self._awaiting = "", 0, None
            self.errors.reset()
        elif reconnecting:
            self.port.close()
            self._lost = f"card link lost: {reason}"
        elif clearing.broken:
            self._lose(reason)

    def card_stats(self) -> dict | None:
        """The card's own counters (STATS request), or None when it does not answer."""
        try:
            reply = None if self._lost else self._ask_blocking(fr.STATS, b"")
        except LinkLost as exc:
            self._lose(str(exc))
            return None
        if reply is None:
            return None
        _, good, bad, missing, tx = fr.STATS_REPLY.unpack(reply.payload)
        return {"rx_good": good, "rx_bad": bad, "rx_missing": missing, "tx": tx}

    @property
    def latest(self) -> fr.CardCyclic:
        """The last good CARD_CYCLIC (with the card's fault code and applied DAC)."""
        return self._latest

    def stats(self) -> dict:
        """The host's link counters."""
        c = self.decoder.counts
        return {"good": self.good_frames, "missing": self.missing_frames, "stale": self.stale_frames,
                "bad": c.bad, "crc": c.crc,
                "cobs": c.cobs, "bad_length": c.bad_length, "unknown_type": c.unknown_type,
                "overlong": c.overlong, "error_counter": self.errors.value, "tx_timeouts": self.port.tx_timeouts,
                "lost": self._lost}

    # --- internals -------------------------------------------------------
    def _clock_us(self) -> int:
        return int((time.monotonic() - self._t0) * 1e6)

    def _ask_blocking(self, frame_type: int, payload: bytes) -> fr.Frame | None:
        exchange = ask(self, frame_type, payload)
        try:
            while True:
                self._pump(next(exchange))
        except StopIteration as done:
            return done.value

    def _pump(self, deadline: float) -> None:
        """Read what has arrived (waiting until the deadline for something) and handle its frames."""
        for frame in self.decoder.feed(self.port.read_until(deadline)):
            if frame.type == fr.CARD_CYCLIC:
                self._on_cyclic(frame)
            elif frame.type & fr.REPLY:
                self._replies[frame.seq] = frame

    def _on_cyclic(self, frame: fr.Frame) -> None:
        """Taken: the answer to the tick we wait for, or, while we wait for none, the card's own frames
        about the last tick it answered (a watchdog trip). Discarded and counted: a frame older than
        the last one taken (a replay, a duplicate) or answering another tick (late, out of order):
        its counters are old, and taking them makes a following error out of the link's delay."""
        reading = self._codec.unpack(frame.payload)
        answer = self._awaiting is not None and not self._fresh and reading.echo == self._awaiting
        own = self._awaiting is None and reading.echo == self._latest.echo
        if not fr.seq_after(frame.seq, self._last_card_seq) or (self._latest_seen and not (answer or own)):
            self.stale_frames += 1
            return
        self._last_card_seq = frame.seq
        self._latest = reading
        self._latest_seen = True
        self._fresh = answer or self._fresh

    def _await_reply(self) -> None:
        deadline = self._write_time + self.reply_timeout_s
        try:
            while not self._fresh:
                self._pump(deadline)
                if time.monotonic() >= deadline:
                    break
            if not self._fresh:                       # one last look: the reply may sit in the buffer
                self._pump(0.0)
        except LinkLost as exc:
            self._lose(str(exc))
            return
        self._account()

    def _account(self) -> None:
        bad = self.decoder.counts.bad
        self.errors.bad(bad - self._bad_seen)
        self._bad_seen = bad
        self._awaiting = None
        if self._fresh:
            self.good_frames += 1
            self._misses = 0
            self.errors.good()
        else:
            self.missing_frames += 1
            self._misses += 1
            self.errors.bad()
            if self._misses >= LOST_AFTER_MISSES:
                self._lose(f"no frames from the card for {self._misses} periods")

    def _lose(self, reason: str) -> None:
        if not self._lost:
            self._lost = f"card link lost: {reason}"

    def _reading(self) -> CardReading:
        c = self._latest
        if self._lost:
            ok, reason = False, self._lost
        elif self.errors.tripped:
            ok, reason = False, f"card link error limit reached ({self.errors.value})"
        elif c.fault != fr.FAULT_NONE:
            ok, reason = False, fr.FAULT_TEXT.get(c.fault, f"card fault {c.fault}")
        else:
            ok, reason = True, ""
        status = CardStatus(ok=ok, reason=reason, estop_input=c.estop_input,
                            link_errors=self.decoder.counts.bad + self.missing_frames + self.stale_frames)
        return CardReading(counters=list(c.counters), index_latched=list(c.index_latched),
                           index_counts=list(c.index_counts), home_switch=list(c.home_switch),
                           limit_min=list(c.limit_min), limit_max=list(c.limit_max),
                           table_pos=list(c.table_pos), status=status)

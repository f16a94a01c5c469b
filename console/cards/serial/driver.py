"""SerialCard: the Card interface over the serial protocol (docs/card-protocol.md) with pyserial."""

from __future__ import annotations

import time

from console.cards.base import AXIS_COUNT, CardReading, CardStatus
from console.cards.serial import frames as fr
from console.cards.serial.decoder import StreamDecoder
from console.cards.serial.errors import ErrorCounter
from console.cards.serial.port import DEFAULT_BAUD, LinkLost, Port

LOST_AFTER_MISSES = 3          # consecutive periods without a good reply = link lost
REQUEST_TRIES = 5
REQUEST_TIMEOUT_S = 0.05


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

    # --- Card interface -------------------------------------------------
    def open(self) -> None:
        self._lost, self._misses, self._awaiting, self._replies = "", 0, None, {}
        self.errors.reset()
        try:
            self.port.open()
            self._handshake()
        except LinkLost as exc:
            self.port.close()
            raise SerialCardError(str(exc)) from None
        except SerialCardError:
            self.port.close()
            raise

    def read(self) -> CardReading:
        if not self._lost and self._awaiting is not None:
            self._await_reply()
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
        """
        if self._lost:
            self.port.close()
            try:
                self.open()
            except SerialCardError as exc:
                self._lost = f"card link lost: {exc}"
                return False
            return True
        try:
            reply = self._request(fr.RESET, b"")
        except LinkLost as exc:
            self._lose(str(exc))
            return False
        ok = reply is not None and reply.payload[0] == fr.OK
        if ok:
            self.errors.reset()
            self._latest.fault = fr.FAULT_NONE   # the card acknowledged: frames still queued predate it
        return ok

    def card_stats(self) -> dict | None:
        """The card's own counters (STATS request), or None when it does not answer."""
        try:
            reply = None if self._lost else self._request(fr.STATS, b"")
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

    def _handshake(self) -> None:
        p = self.profile
        reply = self._request(fr.HELLO, fr.HELLO_REQ.pack(fr.PROTOCOL_VERSION))
        if reply is None:
            raise SerialCardError(f"no card answers on {self.path}")
        result, version, axes, cbits, dbits, caps, max_hz, name = fr.HELLO_REPLY.unpack(reply.payload)
        self.hello = {"version": version, "axes": axes, "counter_bits": cbits, "dac_bits": dbits,
                      "caps": caps, "max_rate_hz": max_hz, "name": name.rstrip(b"\0").decode("ascii", "replace")}
        wrong = [f"{k} {got} (profile {want})" for k, got, want in
                 (("protocol version", version, fr.PROTOCOL_VERSION), ("axes", axes, AXIS_COUNT),
                  ("counter bits", cbits, p.counter_bits), ("DAC bits", dbits, p.dac_bits)) if got != want]
        if p.dac_bits > 16:
            wrong.append(f"profile DAC bits {p.dac_bits} (protocol {fr.PROTOCOL_VERSION} carries at most 16)")
        if result != fr.OK or wrong:
            raise SerialCardError(f"card on {self.path} does not match: {', '.join(wrong) or f'result {result}'}")
        self._codec = fr.CardCyclicCodec(cbits, bool(caps & fr.CAP_TABLE_POS))
        self.decoder.sizes = fr.card_frame_sizes(self._codec)
        period_us, watchdog_us = round(self.period_s * 1e6), round(self.watchdog_s * 1e6)
        reply = self._request(fr.CONFIG, fr.CONFIG_REQ.pack(period_us, watchdog_us))
        if reply is None or reply.payload[0] != fr.OK:
            why = "no answer" if reply is None else f"refused (result {reply.payload[0]})"
            raise SerialCardError(f"card config (period {period_us} us, watchdog {watchdog_us} us): {why}")
        # A new session clears what an earlier one left latched (its watchdog trip): the engine
        # starts in ESTOP with the amps off, so nothing moves until the operator says so.
        reply = self._request(fr.RESET, b"")
        if reply is None or reply.payload[0] != fr.OK:
            raise SerialCardError(f"card on {self.path} did not accept a reset")
        self._latest_seen = False
        self._last_card_seq = None          # a new session: the card's frame numbering starts again
        reply = self._request(fr.START, b"")
        deadline = time.monotonic() + REQUEST_TIMEOUT_S * REQUEST_TRIES
        while not self._latest_seen and time.monotonic() < deadline:
            self._pump(deadline)
        if reply is None or not self._latest_seen:
            raise SerialCardError(f"card on {self.path} did not start its cyclic data")
        self._bad_seen = self.decoder.counts.bad    # noise before the start is not a link error

    def _request(self, frame_type: int, payload: bytes) -> fr.Frame | None:
        self._req_id = (self._req_id + 1) & fr.SEQ_MASK
        req = self._req_id
        data = fr.pack(frame_type, req, self._clock_us(), payload)
        for _ in range(REQUEST_TRIES):
            self.port.write(data)
            deadline = time.monotonic() + REQUEST_TIMEOUT_S
            while time.monotonic() < deadline:
                self._pump(deadline)
                reply = self._replies.pop(req, None)
                if reply is not None and reply.type == frame_type | fr.REPLY:
                    return reply
        return None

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

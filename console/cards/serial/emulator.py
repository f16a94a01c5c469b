"""The card side of docs/card-protocol.md: wraps any Card (the simulated mill) behind the serial protocol.

Timing (docs/decisions.md): host-synchronous. Each good HOST_CYCLIC frame
applies its setpoints and advances the wrapped card by one period (plus held
periods for skipped ticks), then the card answers with the inputs after that
period. The card's own clock only runs the watchdog, the stall and, after a
watchdog trip, the free-running periods in which the motors coast to rest.
"""

from __future__ import annotations

import os
import select
import threading
import time

from console.cards.serial import frames as fr
from console.cards.serial.decoder import StreamDecoder
from console.cards.serial.errors import ErrorCounter
from console.cards.serial.inject import FaultInjector, FrameSplitter

AXES = fr.AXES
MAX_RATE_HZ = 20000
IDLE_WAIT_S = 0.05


class CardEmulator:
    """Serves one Card over a link (PtyLink or TcpLink); call serve() in a thread or as the main loop."""

    def __init__(self, card, profile, link, *, drop_rate: float = 0.0, corrupt_rate: float = 0.0,
                 seed: int = 1, stall_after_s: float | None = None, record: bool = False, name: str = "emulator"):
        self.card, self.profile, self.link, self.name = card, profile, link, name
        self.plant_period_s = profile.period_s
        self.period_s = profile.period_s
        self.watchdog_s = max(5 * self.period_s, 0.02)
        self.rx_faults = FaultInjector(drop_rate, corrupt_rate, seed)
        self.tx_faults = FaultInjector(drop_rate, corrupt_rate, seed + 1)
        self.stall_after_s = stall_after_s
        self.applied_log: list[tuple[int, list[int], bool]] | None = [] if record else None
        self._splitter = FrameSplitter()
        self.decoder = StreamDecoder(fr.host_frame_sizes())
        self.errors = ErrorCounter()
        card.open()
        self._reading = card.read()
        self.table_pos = any(p is not None for p in self._reading.table_pos)
        self.codec = fr.CardCyclicCodec(profile.counter_bits, self.table_pos)
        self.fault = fr.FAULT_NONE
        self.dac = [0] * AXES
        self.enable = False
        self._arm_gen = [0] * AXES
        self.started = False
        self.stalled = False
        self._start_time = 0.0
        self._last_host_time: float | None = None   # None: watchdog not armed (no cyclic frame yet)
        self._last_tick: int | None = None
        self._echo = fr.NO_ECHO
        self._next_free = 0.0
        self._bad_seen = 0
        self._tx_seq = 0
        self._t0 = time.monotonic()
        self.rx_good = self.rx_missing = self.tx = self.periods = self.watchdog_trips = 0
        self._stop = threading.Event()
        self._unplug = threading.Event()
        self._wake_r, self._wake_w = os.pipe()

    # --- control from another thread ----------------------------------------
    def stop(self) -> None:
        self._stop.set()
        self._wake()

    def unplug(self) -> None:
        """Close the link as if the cable were pulled (done by the serving thread)."""
        self._unplug.set()
        self._wake()

    def _wake(self) -> None:
        try:
            os.write(self._wake_w, b"x")
        except OSError:
            pass

    # --- main loop ---------------------------------------------------------
    def serve(self) -> None:
        try:
            while not self._stop.is_set():
                self.step()
        finally:
            self.close()

    def close(self) -> None:
        """Release the link, the wrapped card and the wake-up pipe."""
        self.link.close()
        self.card.close()
        for fd in (self._wake_r, self._wake_w):
            try:
                os.close(fd)
            except OSError:
                pass
        self._wake_r = self._wake_w = -1

    def step(self) -> None:
        """Wait for bytes or the next clock event, then handle both."""
        if self._unplug.is_set() and not self.link.closed:
            self.link.close()
        fd = None if (self.link.closed or self.stalled) else self.link.fileno()
        fds = [self._wake_r] + ([fd] if fd is not None else [])
        try:
            ready, _, _ = select.select(fds, [], [], self._wait_s())
        except (OSError, ValueError):
            ready = []
        if self._wake_r in ready:
            os.read(self._wake_r, 64)
        if fd is not None and not self.link.closed:
            try:
                self.link.poll()
                data = self.link.recv()
            except OSError:              # the link broke under us: as good as unplugged
                self.link.close()
                data = b""
            if data:
                self._receive(data)
        self._clock(time.monotonic())

    def _wait_s(self) -> float:
        if not self.started or self.stalled:
            return IDLE_WAIT_S
        now = time.monotonic()
        if self._last_host_time is None:
            return IDLE_WAIT_S
        if self._silent(now):
            return max(0.0, min(IDLE_WAIT_S, self._next_free - now))
        return max(0.0, min(IDLE_WAIT_S, self._last_host_time + self.watchdog_s - now))

    def _silent(self, now: float) -> bool:
        return self._last_host_time is not None and now - self._last_host_time > self.watchdog_s

    def _clock(self, now: float) -> None:
        """Card-clock duties: stall, watchdog, and free-running periods while the host is silent.

        A closed link is the most silent host of all: the watchdog still zeroes the DAC and drops enable.
        """
        if not self.started or self.stalled:
            return
        if self.stall_after_s is not None and now - self._start_time >= self.stall_after_s:
            self.stalled = True          # a hung card: no more reading, answering or advancing
            return
        if not self._silent(now):
            return
        if self.fault == fr.FAULT_NONE:
            self.fault = fr.FAULT_WATCHDOG
            self.watchdog_trips += 1
            self._next_free = now
        self.dac, self.enable = [0] * AXES, False
        self._last_tick = None           # after silence, no catch-up of skipped ticks
        if now >= self._next_free:
            self._advance()
            self._send_cyclic()
            self._next_free = max(self._next_free + self.period_s, now - self.period_s)

    # --- receiving -------------------------------------------------------------
    def _receive(self, data: bytes) -> None:
        for wire in self._splitter.feed(data):
            for frame in self.decoder.feed(self.rx_faults.apply(wire)):
                self._handle(frame)
        bad = self.decoder.counts.bad
        if self.started and bad > self._bad_seen:
            self.errors.bad(bad - self._bad_seen)
        self._bad_seen = bad
        self._check_errors()

    def _handle(self, frame: fr.Frame) -> None:
        if frame.type == fr.HOST_CYCLIC:
            if self.started:
                self._on_cyclic(frame)
            return
        handler = {fr.HELLO: self._on_hello, fr.CONFIG: self._on_config, fr.START: self._on_start,
                   fr.RESET: self._on_reset, fr.STATS: self._on_stats}[frame.type]
        self._reply(frame, handler(frame.payload))
        if frame.type == fr.START:
            self._send_cyclic()          # the inputs as they are, before any host frame

    def _on_cyclic(self, frame: fr.Frame) -> None:
        self.rx_good += 1
        self.errors.good()
        self._last_host_time = time.monotonic()
        gap = 1 if self._last_tick is None else (frame.seq - self._last_tick) & fr.SEQ_MASK
        if gap == 0 or gap > 0x8000:     # a duplicate or an old frame: answer, apply nothing
            self._send_cyclic()
            return
        held = gap - 1
        if held:
            self.rx_missing += held
            self.errors.bad(held)
            self._check_errors()
            for _ in range(min(held, max(1, round(self.watchdog_s / self.plant_period_s)))):
                self._advance()          # skipped ticks: the DAC kept its last value
        self._last_tick = frame.seq
        self._echo = frame.seq
        if self.fault == fr.FAULT_NONE:
            self._apply(fr.HostCyclic.from_payload(frame.payload), frame.seq)
        self._advance()
        self._send_cyclic()

    def _apply(self, host: fr.HostCyclic, tick: int) -> None:
        for a in range(AXES):
            if host.arm_gen[a] != self._arm_gen[a]:
                self._arm_gen[a] = host.arm_gen[a]
                self.card.arm_index(a)
        lim = self.profile.dac_max_counts
        self.dac = [max(-lim, min(lim, d)) for d in host.dac_counts]
        self.enable = host.enable
        if self.applied_log is not None:
            self.applied_log.append((tick, list(self.dac), self.enable))

    def _check_errors(self) -> None:
        if self.errors.tripped and self.fault == fr.FAULT_NONE:
            self.fault = fr.FAULT_LINK
        if self.fault != fr.FAULT_NONE:
            self.dac, self.enable = [0] * AXES, False

    # --- configuration channel -----------------------------------------------
    def _on_hello(self, payload: bytes) -> bytes:
        (version,) = fr.HELLO_REQ.unpack(payload)
        result = fr.OK if version == fr.PROTOCOL_VERSION else fr.BAD_VERSION
        caps = fr.CAP_INDEX | fr.CAP_ESTOP | (fr.CAP_TABLE_POS if self.table_pos else 0)
        return fr.HELLO_REPLY.pack(result, fr.PROTOCOL_VERSION, AXES, self.profile.counter_bits,
                                   self.profile.dac_bits, caps, MAX_RATE_HZ, self.name.encode()[:16])

    def _on_config(self, payload: bytes) -> bytes:
        period_us, watchdog_us = fr.CONFIG_REQ.unpack(payload)
        plant_us = round(self.plant_period_s * 1e6)
        # The emulated plant runs at its profile's rate, so the period must be that one.
        if abs(period_us - plant_us) > 1 or period_us < 1e6 / MAX_RATE_HZ or watchdog_us < 2 * period_us:
            return fr.CONFIG_REPLY.pack(fr.BAD_VALUE, plant_us, round(self.watchdog_s * 1e6))
        self.period_s, self.watchdog_s = period_us / 1e6, watchdog_us / 1e6
        return fr.CONFIG_REPLY.pack(fr.OK, period_us, watchdog_us)

    def _on_start(self, payload: bytes) -> bytes:
        now = time.monotonic()
        if not self.started:
            self._start_time = now
        self.started = True
        # The watchdog arms at the first cyclic frame: until then the DAC is zero and the amps
        # off anyway, and a host may take a while between START and its first sample.
        self._last_host_time = None
        self._last_tick = None
        self._echo = fr.NO_ECHO
        if self.fault == fr.FAULT_NONE:  # a latched fault keeps its counter until RESET
            self.errors.reset()
        return fr.RESULT_ONLY.pack(fr.OK)

    def _on_reset(self, payload: bytes) -> bytes:
        self.fault = fr.FAULT_NONE
        self.errors.reset()
        self._last_host_time = None      # re-armed by the next cyclic frame
        self._last_tick = None
        return fr.RESULT_ONLY.pack(fr.OK)

    def _on_stats(self, payload: bytes) -> bytes:
        return fr.STATS_REPLY.pack(fr.OK, self.rx_good, self.decoder.counts.bad, self.rx_missing, self.tx)

    # --- plant and sending ------------------------------------------------------
    def _advance(self) -> None:
        self.card.write(list(self.dac), self.enable)
        self._reading = self.card.read()
        self.periods += 1

    def _reply(self, request: fr.Frame, payload: bytes) -> None:
        self._send(fr.pack(request.type | fr.REPLY, request.seq, self._clock_us(), payload))

    def _send_cyclic(self) -> None:
        r = self._reading
        fault = self.fault or (fr.FAULT_INTERNAL if not r.status.ok else fr.FAULT_NONE)
        c = fr.CardCyclic(echo=self._echo, counters=list(r.counters), index_counts=list(r.index_counts),
                          index_latched=list(r.index_latched), home_switch=list(r.home_switch),
                          limit_min=list(r.limit_min), limit_max=list(r.limit_max),
                          estop_input=bool(r.status.estop_input), enable_applied=self.enable, fault=fault,
                          rx_errors=self.errors.value, dac_applied=list(self.dac), table_pos=list(r.table_pos))
        self._tx_seq += 1
        self._send(fr.pack(fr.CARD_CYCLIC, self._tx_seq, self._clock_us(), self.codec.pack(c)))

    def _send(self, wire: bytes) -> None:
        self.tx += 1
        self.link.send(self.tx_faults.apply(wire))

    def _clock_us(self) -> int:
        return int((time.monotonic() - self._t0) * 1e6)

    def counts(self) -> dict:
        """Everything the emulator counted and injected (tests and the CLI's exit summary)."""
        return {"rx_good": self.rx_good, "rx_bad": self.decoder.counts.bad, "rx_missing": self.rx_missing,
                "tx": self.tx, "periods": self.periods, "fault": self.fault, "watchdog_trips": self.watchdog_trips,
                "injected_rx_drop": self.rx_faults.dropped, "injected_rx_corrupt": self.rx_faults.corrupted,
                "injected_tx_drop": self.tx_faults.dropped, "injected_tx_corrupt": self.tx_faults.corrupted,
                "dac": list(self.dac), "enable": bool(self.enable)}

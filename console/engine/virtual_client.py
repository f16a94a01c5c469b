"""VirtualClient: the engine cycle in-process on a virtual clock (tests, `run --virtual`, wizards on the sim)."""

from __future__ import annotations

import numpy as np

from console.engine.api import Ack, Event, LoopStats, Status
from console.engine.client_base import CLIENT_TIMEOUT_S, ClientBase, HeartbeatWatch, event_of
from console.engine.cycle import Engine
from console.engine.dispatch import Later, handle, poll
from console.engine.status_layout import VECTOR_LEN, pack, texts, unpack
from console.engine.trace import TraceRing, trace_rows

EXPORT_PERIOD_S = 0.01          # engine time between two exported status snapshots


class VirtualClient(ClientBase):
    """sleep(s) runs s worth of cycles as fast as the CPU allows; commands act between two cycles.

    Engine time is sample * period_s, so every run is the same, sample for sample.
    """

    def __init__(self, profile, card, clu=None):
        self.profile = profile
        self.card = card
        self.engine = Engine(profile, card, clu)
        self.trace_ring = TraceRing(trace_rows(profile.sample_hz))
        self._vec = np.zeros(VECTOR_LEN)
        self._events: list[Event] = []
        self._seq = 0
        self._started = False
        self._client_beats = True
        self._client_watch = HeartbeatWatch(CLIENT_TIMEOUT_S)
        self._beat = 0
        self.on_cycle = None            # tests: called after every cycle with the engine
        self._export = None             # status memory for a reader beside us (the OPC UA server)
        self._export_every = 1
        self._export_text_gen = -1

    # --- lifecycle ---
    def start(self) -> None:
        if not self._started:
            self.card.open()
            self._started = True
            self._cycle()               # seat the counters: the machine is known from sample 1

    def export_status(self) -> str:
        """Also publish the status into shared memory laid out as the engine process's; returns its name.

        The virtual engine has no memory of its own: this lets a separate reader (OPC UA) watch it.
        """
        from console.engine.ipc import EngineShm
        if self._export is None:
            self._export = EngineShm.create(self.profile.sample_hz)
            self._export_every = max(1, int(round(self.profile.sample_hz * EXPORT_PERIOD_S)))
        return self._export.name

    def _publish_export(self, eng) -> None:
        import json
        text = None
        if eng.text_gen != self._export_text_gen:
            text = json.dumps(texts(eng)).encode()
            self._export_text_gen = eng.text_gen
        self._export.publish_engine(eng, text)

    def close(self) -> None:
        if self._export is not None:
            self._export.close()
            self._export = None
        if self._started:
            self.engine.drop_amps()
            try:
                self.card.write([0, 0, 0], False)
            finally:
                self.card.close()
            self._started = False

    def __enter__(self):
        self.start()
        return self

    def __exit__(self, *exc):
        self.close()

    # --- the clock ---
    def _cycle(self, overrun: bool = False) -> None:
        eng = self.engine
        eng.cycle((eng.sample + 1) * eng.period_s, overrun)
        self.trace_ring.append(eng.time_s, eng.servo_ref, eng.actual, eng.ferr, eng.dac, eng.program_numbers()[0])
        if self._client_beats:
            self._beat += 1
        if self._client_watch.see(self._beat, eng.time_s):
            eng.lose_client()
        if self._export is not None and eng.sample % self._export_every == 0:
            self._publish_export(eng)
        if self.on_cycle is not None:
            self.on_cycle(eng)

    def sleep(self, seconds: float) -> None:
        self.start()
        self.engine.frame_gaps.pause()      # the pause since the last call is the caller's, not a gap
        for _ in range(max(0, int(round(seconds / self.engine.period_s)))):
            self._cycle()

    def cycles(self, n: int, overrun: bool = False) -> None:
        """Run exactly n samples (tests: overrun=True marks each as having missed its deadline)."""
        self.start()
        self.engine.frame_gaps.pause()
        for _ in range(n):
            self._cycle(overrun)

    def drop_client(self) -> None:
        """Tests: the client's heartbeat stops, as when the UI process dies."""
        self._client_beats = False

    # --- the API ---
    def command(self, name: str, /, **args) -> Ack:
        self.start()
        routed = self._client_side(name, args)
        if routed is not None:
            return routed
        self._seq += 1
        result = handle(self.engine, name, args)
        while isinstance(result, Later):     # a card's reset: the engine cycles until it has the answer
            self._cycle()
            result = poll(result) or result
        ok, reason = result
        if not ok:
            self.engine.emit("ack", f"{name} refused: {reason}", seq=self._seq, command=name, reason=reason)
        return Ack(self._seq, ok, reason)

    def status(self) -> Status:
        self.start()
        eng = self.engine
        pack(eng, self._vec)
        loop = LoopStats(rate_hz=1.0 / eng.period_s, policy="virtual", overruns=eng.faults.overruns_total)
        return unpack(self._vec, texts(eng), seq=eng.sample, loop=loop)

    def events(self) -> list[Event]:
        queue = self.engine.events
        out = [event_of(e) for e in queue]
        queue.clear()
        return out

    def trace(self, seconds: float | None = None) -> np.ndarray:
        return self.trace_ring.last(seconds, self.profile.sample_hz)

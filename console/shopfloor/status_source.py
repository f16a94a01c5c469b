"""Read the engine's status from its shared memory (seqlock snapshot), never writing a byte of it."""

from __future__ import annotations

import json
import time

from console.engine.api import Status
from console.engine.ipc import EngineShm
from console.engine.status_layout import unpack

LOST_AFTER_S = 1.0        # no new status for this long: the engine is gone


class ShmStatusSource:
    """snapshot() -> the newest Status, or one with engine_alive False once the writer has stopped."""

    def __init__(self, shm_name: str, sample_hz: float, clock=time.monotonic, untrack: bool = True):
        self.shm = EngineShm.attach(shm_name, sample_hz)
        if untrack:                 # a process of our own tree shares the owner's tracker: leave it alone
            _untrack(self.shm)
        self.clock = clock
        self._last_seq = -1
        self._last_change_s = clock()
        self._last: Status | None = None
        self._text_cache: tuple[bytes, dict] = (b"", {})

    def snapshot(self) -> Status | None:
        snap = self.shm.snapshot()
        if snap is None:
            return self._last
        seq, vec, text = snap
        now = self.clock()
        if seq != self._last_seq:
            self._last_seq, self._last_change_s = seq, now
        alive = now - self._last_change_s < LOST_AFTER_S
        self._last = unpack(vec, self._texts(text), seq=seq, alive=alive,
                            lost_reason="engine stopped publishing status")
        return self._last

    def _texts(self, text: bytes) -> dict:
        if text != self._text_cache[0]:
            try:
                self._text_cache = (text, json.loads(text) if text else {})
            except ValueError:
                pass                   # torn text (outside the seqlock's vector): keep the previous one
        return self._text_cache[1]

    def close(self) -> None:
        self.shm.close()


def _untrack(shm: EngineShm) -> None:
    """Python 3.11 registers an attached segment with this process's resource tracker, which would unlink
    the engine's memory when this reader exits; only the owner may remove it."""
    from multiprocessing import resource_tracker
    try:
        resource_tracker.unregister(shm.shm._name, "shared_memory")   # noqa: SLF001 (no public API before 3.13)
    except (AttributeError, KeyError, ValueError):
        pass

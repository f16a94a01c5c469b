"""The engine process's loop dying of an exception still leaves the card with DAC 0, enable off, closed."""

import gc
import multiprocessing as mp

import pytest

from engine_helpers import RecordingCard
from console.cards.sim import SimCard
from console.engine import process_main
from console.engine.cycle import Engine
from console.engine.ipc import EngineShm


def test_a_cycle_that_raises_still_zeroes_and_closes_the_card(profile, monkeypatch):
    card = RecordingCard(SimCard(profile))
    real_cycle = Engine.cycle
    calls = []

    def cycle_then_raise(eng, now_s, overrun=False, late_s=0.0):
        calls.append(now_s)
        real_cycle(eng, now_s, overrun, late_s)
        if len(calls) == 20:
            eng.enabled, eng.dac = True, [5, 5, 5]     # as if driving when the loop dies
            raise RuntimeError("boom")

    monkeypatch.setattr(process_main, "open_card", lambda spec, prof: card)
    monkeypatch.setattr(Engine, "cycle", cycle_then_raise)
    shm = EngineShm.create(profile.sample_hz)
    parent, child = mp.Pipe()
    try:
        with pytest.raises(RuntimeError, match="boom"):
            process_main.engine_main(profile, "sim", shm.name, child, {"realtime": False})
    finally:
        parent.close()
        shm.close()
        gc.unfreeze()          # the loop froze and disabled the collector of this test process
        gc.enable()
    _, dac, enable = card.writes[-1]
    assert dac == [0, 0, 0] and enable is False
    assert not card.inner.is_open

"""The UI tests' fake engine keeps the real engine's rules: the same commands give the same acks and states."""

from __future__ import annotations

import pytest
from ui_fakes import FakeEngineClient

from console.engine import connect

# (command, args); each step's (ack ok, task state after) must be the same on both
SEQUENCE = [
    ("run", {}), ("machine_on", {}), ("home", {}), ("jog", {"axis": "x", "direction": 1}),
    ("estop_reset", {}), ("estop_reset", {}), ("run", {}), ("machine_on", {}), ("machine_on", {}),
    ("run", {}), ("step", {}), ("hold", {}), ("resume", {}), ("reset", {}),
    ("set_feed_override", {"value": 0.5}), ("estop", {}), ("machine_on", {}), ("estop_reset", {}),
    ("machine_on", {}), ("machine_off", {}), ("machine_on", {}),
]


@pytest.fixture
def both(lc30a):
    real = connect(lc30a, "sim", virtual=True)
    yield FakeEngineClient(lc30a), real
    real.close()


def test_fake_and_real_engine_agree_on_every_step(both):
    fake, real = both
    disagreements = []
    for name, args in SEQUENCE:
        a, b = fake.command(name, **args), real.command(name, **args)
        fake.sleep(0.05)
        real.sleep(0.05)
        got = ((a.ok, fake.status().state.value), (b.ok, real.status().state.value))
        if got[0] != got[1]:
            disagreements.append(f"{name}{args}: fake {got[0]} ({a.reason!r}), real {got[1]} ({b.reason!r})")
    assert not disagreements, "\n".join(disagreements)

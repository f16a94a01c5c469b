"""Manual backlash: the operator marks the dial gauge late, the table's own travel is taken off."""

import pytest
from calib_helpers import StatusOverride

from console.calibration.backlash import BacklashWizard
from console.engine import connect
from console.profile import load_profile


@pytest.mark.parametrize("late_by", [0.0001, 0.0008])
def test_a_late_mark_costs_no_accuracy(late_by):
    profile = load_profile("lc30a")
    client = connect(profile, "sim", virtual=True)
    w = BacklashWizard(client, profile, "z", repeats=2, auto=False, save=False)
    assert "press M" in w.step.moves
    w.confirm()
    marks = 0
    while w.state == "running" and w.index == 0:
        wait = w.pump()
        if wait:
            client.sleep(wait)
        if w.gauge <= -late_by and not w._marked:       # the needle has moved by late_by on the - run
            w.mark()
            marks += 1
    assert w.state == "waiting" and w.index == 1, w.error
    assert marks >= 2
    truth = profile.sim.axes["z"].backlash
    assert all(abs(v - truth) <= 1e-4 + 1e-12 for v in w.samples)   # one reading each: +-1 count
    assert abs(w.stats.proposal - truth) <= 1e-4 + 1e-12
    client.close()


def test_no_mark_fails_with_a_reason():
    profile = load_profile("lc30a")
    client = connect(profile, "sim", virtual=True)
    w = BacklashWizard(client, profile, "z", repeats=1, auto=False, save=False)
    assert w.run_to_end() == "failed"
    assert "press M" in w.error
    # the failure put the engine's settings back once the axis was at rest
    assert client.engine.profile.backlash_mode == "takeup"
    client.close()


def NoSensor(client):
    """A client whose card has no readable table sensor (a real dial gauge the operator watches)."""
    return StatusOverride(client, table_pos=(None, None, None))


def test_manual_mode_without_a_readable_gauge_counts_to_the_mark():
    profile = load_profile("lc30a")
    real = connect(profile, "sim", virtual=True)
    client = NoSensor(real)
    w = BacklashWizard(client, profile, "z", repeats=1, auto=False, save=False)
    w.confirm()
    top = -1e9
    while w.state == "running" and w.index == 0:
        wait = w.pump()
        if wait:
            real.sleep(wait)
        # the operator sees the needle move (the test peeks at the simulated table)
        dial, vel = real.card.dial_gauge(2), real.engine.vel[2]
        if vel >= 0:
            top = max(top, dial)      # where the table came to rest after the + run
        elif vel < 0 and dial < top - 0.0001 and not w._marked:
            w.mark()
    assert w.state == "waiting" and not w.has_sensor, w.error
    assert abs(w.samples[0] - profile.sim.axes["z"].backlash) <= 2e-4   # a plain count: a little late
    assert w.run_to_end() == "done"
    assert w.result()["residual"] is None
    real.close()


def test_auto_mode_needs_a_table_side_sensor():
    profile = load_profile("lc30a")
    real = connect(profile, "sim", virtual=True)
    w = BacklashWizard(NoSensor(real), profile, "y", repeats=1, auto=True, save=False)
    assert w.run_to_end(sleep=real.sleep) == "failed"
    assert "no table-side sensor" in w.error
    real.close()

"""Homing on the index pulse: finds the index, repeats within 1 BLU, warns about ambiguous switches."""

import dataclasses
import random

import pytest

from engine_helpers import RecordingCard, sim_start
from console.cards.sim import SimCard
from console.engine import TaskState as S, connect


def _home_once(profile, axis, **starts):
    card = SimCard(sim_start(profile, **starts))
    c = connect(profile, virtual=True, card=card)
    try:
        c.estop_reset(), c.machine_on()
        assert c.home(axis).ok
        assert c.wait_until(lambda s: s.state != S.HOMING, 300.0, 0.5)
        c.sleep(0.5)                         # let the servo settle on the home position
        st = c.status()
        events = c.events()
        i = "xyz".index(axis)
        return st, card.motor_pos(i), events
    finally:
        c.close()


def test_z_homing_repeats_within_one_blu_from_random_starts(profile):
    rng = random.Random(6)
    blu = profile.axes["z"].units_per_count
    motors = []
    for _ in range(10):
        st, motor, events = _home_once(profile, "z", z=rng.uniform(-1.5, 0.1))
        assert st.homed[2] and st.state == S.IDLE
        assert st.machine_pos[2] == pytest.approx(profile.axes["z"].homing.offset, abs=blu)
        homed = [e for e in events if e.kind == "homed"]
        assert homed and not homed[0].data["ambiguous"]
        motors.append(motor)
    assert max(motors) - min(motors) <= blu


def _with_x_switch(profile, home_switch):
    sim_x = dataclasses.replace(profile.sim.axes["x"], home_switch=home_switch)
    return dataclasses.replace(profile, sim=dataclasses.replace(profile.sim, axes={**profile.sim.axes, "x": sim_x}))


def test_x_homing_repeats_with_a_well_placed_switch(profile):
    # lc30a's simulated x switch sits half a revolution from an index mark:
    # homing must repeat to the count.
    assert profile.sim.axes["x"].home_switch == pytest.approx(-0.255)
    rng = random.Random(7)
    blu = profile.axes["x"].units_per_count
    motors = []
    for _ in range(10):
        st, motor, events = _home_once(profile, "x", x=rng.uniform(-0.2, 0.6))
        assert st.homed[0]
        assert not [e for e in events if e.kind == "homed"][0].data["ambiguous"]
        motors.append(motor)
    assert max(motors) - min(motors) <= blu


def test_switch_on_an_index_mark_is_warned(profile):
    st, _, events = _home_once(_with_x_switch(profile, -0.25), "x")   # exactly on a mark
    assert st.homed[0]
    homed = [e for e in events if e.kind == "homed"][0]
    assert homed.data["ambiguous"]
    assert any(e.kind == "warning" and "quarter revolution" in e.text for e in events)


def test_homing_starting_on_the_switch_backs_off_first(profile):
    st, motor, events = _home_once(profile, "z", z=0.3)      # switch made above 0.25
    assert st.homed[2]
    _, motor_ref, _ = _home_once(profile, "z")
    assert abs(motor - motor_ref) <= profile.axes["z"].units_per_count


def test_homing_reports_phases_and_sets_flags(on, profile):
    assert on.home("z").ok
    phases = set()
    for _ in range(200):
        on.sleep(0.1)
        st = on.status()
        if st.state != S.HOMING:
            break
        assert st.homing_axis == "z" and st.motion == "homing"
        phases.add(st.homing_phase)
    assert {"search", "backoff", "latch"} <= phases
    assert on.status().homed == (False, False, True)


def test_homing_without_a_switch_fails_cleanly(profile):
    # a z switch beyond the hard stop is never reached
    sim_z = dataclasses.replace(profile.sim.axes["z"], home_switch=5.0)
    broken = dataclasses.replace(profile, sim=dataclasses.replace(profile.sim, axes={**profile.sim.axes, "z": sim_z}))
    c = connect(profile, virtual=True, card=RecordingCard(SimCard(broken)))
    c.estop_reset(), c.machine_on()
    assert c.home("z").ok
    c.wait_until(lambda s: s.state != S.HOMING, 300.0, 0.5)
    st = c.status()
    # the search runs into the limit switch, which trips (latched) and stops everything
    assert st.state == S.FAULT and st.fault == "limit switch z+ tripped" and not st.homed[2]
    assert st.dac == (0, 0, 0) and not st.enabled
    # after reset the axis may be jogged off the switch, but not further into it
    assert c.reset().ok and c.machine_on().ok
    assert c.jog_increment("z", -0.2).ok
    c.sleep(5.0)
    assert c.status().state == S.IDLE and c.status().limits == ()

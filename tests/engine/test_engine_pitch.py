"""Leadscrew pitch map: forward/reverse trims, interpolated, added to the servo reference; bad maps refused."""

import dataclasses
import math

import numpy as np
import pytest

from console.cards.sim import SimCard
from console.engine import connect
from console.engine.pitch import PitchComp, validate_pitch_map
from console.gcode.canon import Block, Kind, blocks_to_array
from console.profile.schema import PitchPoint

# x: +2 thou per inch forward, -1 thou per inch reverse, from 0 to 2 in
MAP = [[0.0, 0.0, 0.0], [1.0, 0.002, -0.001], [2.0, 0.0, 0.002]]


def _trim(pos, column):
    return float(np.interp(pos, [r[0] for r in MAP], [r[column] for r in MAP]))


def _settled_ref(client, seconds=0.5):
    client.sleep(seconds)
    return client.trace(0.02)["ref"][-1]


def _jog_to(client, axis, target):
    here = client.status().commanded_pos["xyz".index(axis)]
    assert client.set_jog_feed(12.0).ok
    assert client.jog_increment(axis, target - here).ok
    assert client.wait_until(lambda s: s.state.value == "IDLE", 30.0)


def test_jog_reads_the_forward_then_the_reverse_trim(homed):
    assert homed.status().commanded_pos[0] == pytest.approx(0.0, abs=1e-9)
    assert homed.set_axis("x", pitch_map=MAP).ok
    _jog_to(homed, "x", 0.5)                        # moving +: forward column, interpolated
    ref = _settled_ref(homed)
    assert ref[0] == pytest.approx(0.5 + _trim(0.5, 1), abs=1e-9)
    assert ref[1] == pytest.approx(homed.status().commanded_pos[1], abs=1e-12)   # no map on y
    st = homed.status()
    assert st.commanded_pos[0] == pytest.approx(0.5, abs=1e-12)          # the command is untrimmed
    assert st.machine_pos[0] == pytest.approx(0.5, abs=2e-4)             # the DRO takes the trim out
    assert abs(st.ferror[0]) < 2e-4                                      # the loop follows the trimmed ref
    _jog_to(homed, "x", 1.75)
    assert _settled_ref(homed)[0] == pytest.approx(1.75 + _trim(1.75, 1), abs=1e-9)
    _jog_to(homed, "x", 1.25)                       # moving -: reverse column; held while still
    assert _settled_ref(homed)[0] == pytest.approx(1.25 + _trim(1.25, 2), abs=1e-9)
    _jog_to(homed, "x", 2.5)                        # outside the map: the end value holds
    assert _settled_ref(homed, 1.0)[0] == pytest.approx(2.5 + MAP[-1][1], abs=1e-9)


def test_reversal_slews_the_trim_instead_of_stepping(homed):
    assert homed.set_axis("x", pitch_map=MAP).ok
    _jog_to(homed, "x", 1.0)
    homed.sleep(0.2)
    _jog_to(homed, "x", 0.9)                        # fwd 0.002 -> rev -0.001 at once would be a 30-count step
    rows = homed.trace(1.0)["ref"][:, 0]
    step = np.max(np.abs(np.diff(rows)))
    eng = homed.engine
    jog_step = 12.0 / 60.0 * eng.period_s
    assert step <= jog_step + eng.pitch.step_max[0] + 1e-12
    assert _settled_ref(homed)[0] == pytest.approx(0.9 + _trim(0.9, 2), abs=1e-9)


def test_program_and_mdi_get_the_trim(homed):
    assert homed.set_axis("x", pitch_map=MAP).ok
    z = homed.status().commanded_pos[2]
    y = homed.status().commanded_pos[1]
    prog = blocks_to_array([Block(Kind.LINE, 1, end=(0.8, y, z), feed=12.0), Block(Kind.END, 2)])
    assert homed.load_program(prog, "line").ok and homed.run().ok
    assert homed.wait_until(lambda s: s.state.value == "IDLE", 60.0)
    assert _settled_ref(homed)[0] == pytest.approx(0.8 + _trim(0.8, 1), abs=1e-9)
    mdi = blocks_to_array([Block(Kind.LINE, 1, end=(0.3, y, z), feed=12.0), Block(Kind.END, 2)])
    assert homed.mdi(mdi).ok
    assert homed.wait_until(lambda s: s.state.value == "IDLE", 60.0)
    # the motor side carries the planner's backlash offset; the trim is on top of it
    eng = homed.engine
    assert eng.path_ref[0] == pytest.approx(0.3, abs=1e-9)
    assert _settled_ref(homed)[0] == pytest.approx(eng.ref[0] + _trim(0.3, 2), abs=1e-9)


def test_no_trim_before_homing_then_it_applies(profile):
    from engine_helpers import RecordingCard, fast_home, quick_profile
    quick = quick_profile(profile)
    axes = dict(quick.axes)
    axes["x"] = dataclasses.replace(axes["x"], pitch_map=tuple(PitchPoint(*r) for r in [[-1, 0.001, 0.001],
                                                                                          [3, 0.001, 0.001]]))
    quick = dataclasses.replace(quick, axes=axes)
    c = connect(quick, virtual=True, card=RecordingCard(SimCard(quick)))
    assert c.estop_reset().ok and c.machine_on().ok
    c.sleep(0.1)
    assert c.engine.pitch.trim[0] == 0.0                 # from the profile, but not homed yet
    fast_home(c, quick)
    ref = _settled_ref(c)
    assert ref[0] == pytest.approx(c.status().commanded_pos[0] + 0.001, abs=1e-9)
    c.close()


@pytest.mark.parametrize("bad,why", [
    ([[0.0, 0.0, 0.0], [0.0, 0.001, 0.001]], "increase strictly"),
    ([[1.0, 0.0, 0.0], [0.5, 0.0, 0.0]], "increase strictly"),
    ([[0.0, 0.0]], "expected [position, forward, reverse]"),
    ([[0.0, math.nan, 0.0]], "not finite"),
    ([[0.0, 0.0, math.inf]], "not finite"),
    ([[0.0, "a", 0.0]], "not a number"),
    ([[0.0, 0.5, 0.0]], "larger than"),
    (5, "must be a list"),
])
def test_bad_map_is_refused_and_changes_nothing(homed, bad, why):
    assert homed.set_axis("x", pitch_map=MAP).ok
    _jog_to(homed, "x", 0.5)
    eng = homed.engine
    before = (eng.profile.axes["x"].pitch_map, eng.clu.gains(0), _settled_ref(homed)[0])
    ack = homed.set_axis("x", kp=3.0, pitch_map=bad)
    assert not ack.ok and why in ack.reason
    assert (eng.profile.axes["x"].pitch_map, eng.clu.gains(0), _settled_ref(homed)[0]) == before


def test_valid_map_becomes_pitch_points():
    pts = validate_pitch_map([(0, 0.001, -0.001), PitchPoint(1.0, 0.0, 0.0)], 0.1)
    assert pts == (PitchPoint(0.0, 0.001, -0.001), PitchPoint(1.0, 0.0, 0.0))
    assert validate_pitch_map([], 0.1) == ()


def test_a_profile_with_a_bad_map_is_refused_at_start(profile):
    axes = dict(profile.axes)
    axes["y"] = dataclasses.replace(axes["y"], pitch_map=(PitchPoint(0.0, math.nan, 0.0),))
    bad = dataclasses.replace(profile, axes=axes)
    with pytest.raises(ValueError, match="axes.y.pitch_map row 0"):
        PitchComp(bad)
    with pytest.raises(ValueError, match="not finite"):
        connect(bad, virtual=True, card=SimCard(profile))

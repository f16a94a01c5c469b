"""The engine checks every block and parameter it is given, whoever sends it: a refusal names why, nothing moves."""

import math

import numpy as np
import pytest

from console.engine import TaskState as S
from console.gcode import MdiSession
from console.gcode.canon import Block, Kind, blocks_to_array
from console.profile import PROFILE_DIR, ProfileError, parse_profile


def _still(client, seconds=1.0):
    """Some engine time after the refusal: the command never changed, the axes only settle (a count or two)."""
    before = client.status()
    client.sleep(seconds)
    after = client.status()
    assert after.state == S.IDLE and not after.fault, after
    assert after.commanded_pos == before.commanded_pos
    assert after.machine_pos == pytest.approx(before.machine_pos, abs=1e-3)


def _mdi_text(client, text):
    """The console's own MDI path: the session decodes the line, the client sends its blocks."""
    session = MdiSession(client.profile, "ngc")
    program = session.execute(text, client.status().machine_pos)
    assert not program.errors, program.errors
    return client.mdi(program.blocks)


def test_mdi_move_beyond_the_soft_limit_is_refused_before_motion(homed):
    ack = _mdi_text(homed, "G1 X-0.5 F24")
    assert not ack.ok and "soft limit" in ack.reason and "X" in ack.reason, ack
    _still(homed)
    assert not homed.status().limits


def test_mdi_arc_whose_bulge_leaves_the_soft_limits_is_refused(homed):
    assert _mdi_text(homed, "G0 X1 Y0.2").ok
    assert homed.wait_until(lambda s: s.state == S.IDLE, 30.0)
    # both end points are inside; the arc's lowest point is Y-0.2, below Y's soft minimum 0
    ack = _mdi_text(homed, "G3 X1.8 Y0.2 I0.4 J0 F24")
    assert not ack.ok and "Y goes to -0.19" in ack.reason and "below the soft limit" in ack.reason, ack
    _still(homed)
    assert _mdi_text(homed, "G2 X1.8 Y0.2 I0.4 J0 F24").ok      # the same arc over the top fits


def _raw(**fields):
    base = dict(kind=Kind.LINE, line=7, end=(0.5, 0.5, -0.1), feed=12.0)
    base.update(fields)
    return blocks_to_array([Block(**base)])


BAD_BLOCKS = {
    "nan end": (_raw(end=(math.nan, 0.5, 0.0)), "not a finite position"),
    "inf end": (_raw(end=(0.5, math.inf, 0.0)), "not a finite position"),
    "zero feed": (_raw(feed=0.0), "feed 0 is out of range"),
    "negative feed": (_raw(feed=-5.0), "feed -5 is out of range"),
    "nan feed": (_raw(feed=math.nan), "feed nan is out of range"),
    "endless dwell": (_raw(kind=Kind.DWELL, p=1e300), "dwell seconds 1e+300 is out of range"),
    "negative dwell": (_raw(kind=Kind.DWELL, p=-1.0), "dwell seconds -1 is out of range"),
    "a billion turns": (_raw(kind=Kind.ARC, end=(0.5, 0.5, -0.1), center=(0.7, 0.5, 0.0), turns=10**9,
                             direction=-1), "arc turns 1e+09 is out of range"),
    "unknown kind": (_raw(kind=99), "unknown block kind 99"),
}


@pytest.mark.parametrize("name", BAD_BLOCKS)
def test_raw_mdi_block_out_of_bounds_is_refused(homed, name):
    blocks, words = BAD_BLOCKS[name]
    ack = homed.command("mdi", blocks=blocks.tobytes())      # raw: no client-side check on the way
    assert not ack.ok and "line 7" in ack.reason and words in ack.reason, ack
    _still(homed, 0.5)


@pytest.mark.parametrize("name", ["nan end", "zero feed", "endless dwell", "a billion turns"])
def test_raw_program_chunk_out_of_bounds_is_refused(homed, name):
    blocks, words = BAD_BLOCKS[name]
    assert homed.command("program_begin", program_name="raw", total=1).ok
    ack = homed.command("program_chunk", data=blocks.tobytes())
    assert not ack.ok and words in ack.reason, ack
    assert homed.command("program_end").reason == "no program load in progress"
    assert homed.run().reason == "no program loaded"


def test_program_whose_arc_leaves_the_soft_limits_is_refused_at_run(homed):
    program = blocks_to_array([
        Block(Kind.RAPID, 1, end=(1.0, 0.2, -0.1), feed=24.0),
        Block(Kind.ARC, 2, end=(1.8, 0.2, -0.1), center=(1.4, 0.2, 0.0), direction=1, turns=1, feed=24.0),
        Block(Kind.END, 3),
    ])
    assert homed.load_program(program, "bulge").ok          # the end points are all inside
    ack = homed.run()
    assert not ack.ok and "line 2" in ack.reason and "Y goes to -0.2000" in ack.reason, ack
    _still(homed)


def test_program_inside_the_limits_still_runs(homed):
    program = blocks_to_array([
        Block(Kind.RAPID, 1, end=(1.0, 0.6, -0.1), feed=24.0),
        Block(Kind.ARC, 2, end=(1.8, 0.6, -0.1), center=(1.4, 0.6, 0.0), direction=1, turns=2, feed=24.0),
        Block(Kind.DWELL, 3, p=0.1),
        Block(Kind.END, 4),
    ])
    assert homed.load_program(program, "fits").ok
    assert homed.run().ok
    assert homed.wait_until(lambda s: s.state == S.IDLE, 120.0)
    assert homed.status().machine_pos[:2] == pytest.approx((1.8, 0.6), abs=0.05)


@pytest.mark.parametrize("params, words", [
    ({"kp": -1.0}, "kp: -1 is out of range (expected >= 0 and <= 1000)"),
    ({"kp": 5000.0}, "kp: 5000 is out of range"),
    ({"kd": math.nan}, "kd: expected a finite number"),
    ({"gain_factor": 0.1}, "gain_factor: 0.1 is out of range (expected >= 0.5 and <= 2)"),
    ({"backlash": 0.9}, "backlash: 0.9 is out of range (expected >= 0 and <= 0.5)"),
    ({"kp": 2.0, "ki": -3.0}, "ki: -3 is out of range"),
])
def test_set_axis_takes_the_loaders_bounds(client, params, words):
    before = client.profile.axes["x"]
    ack = client.set_axis("x", **params)
    assert not ack.ok and words in ack.reason, ack
    assert client.set_axis("x", kp=before.pid.kp * 1.1).ok       # a value inside the bounds is taken


def test_loader_refuses_a_vanishing_gear_ratio():
    text = (PROFILE_DIR / "lc30a.toml").read_text()
    line = next(ln for ln in text.splitlines() if ln.startswith("gear_ratio"))
    with pytest.raises(ProfileError) as info:
        parse_profile(text.replace(line, "gear_ratio = 1e-300", 1), "tiny.toml")
    assert "axes.x.gear_ratio" in str(info.value) and "out of range" in str(info.value)


def test_the_engine_and_the_loader_read_one_table():
    from console.engine.validate import check_axis_params
    from console.profile.bounds import AXIS_PARAMS, BOUNDS
    profile = parse_profile((PROFILE_DIR / "lc30a.toml").read_text())
    for name, key in AXIS_PARAMS.items():
        b = BOUNDS[key]
        too_big = (b.maxval if b.maxval is not None else 1e9) * 1.5 + 1.0
        with pytest.raises(ValueError, match=name):
            check_axis_params({name: too_big}, profile)
    assert np.isfinite(list(check_axis_params({"kp": 1.0}, profile).values())).all()

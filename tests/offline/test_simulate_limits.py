"""simulate's axis figures are the planned path's, the backlash take-up ramp's apart, and limits_exceeded names what is over."""

import dataclasses

import numpy as np

from console.gcode import decode_text
from console.offline.runner import simulate
from console.profile import load_profile

START = (100.0, 80.0, -20.0)
# x out and back (a reversal: the offset ramp takes up the backlash), then a diagonal
REVERSAL = "G21 G90 G64 P0.01\nG1 X110 F3000\nX100\nX105 Y85\nM2\n"


def _bench(max_accel=None, **kw):
    prof = load_profile("bench-mill-mm")
    if max_accel is not None:
        prof = dataclasses.replace(prof, axes={a: dataclasses.replace(ax, max_accel=max_accel)
                                               for a, ax in prof.axes.items()})
    return dataclasses.replace(prof, **kw)


def _sim(prof, text, trace=False):
    prog = decode_text(text, prof, start=START)
    assert not prog.errors
    return simulate(prof, prog.blocks, start=START, settle_s=0.05, estimate=False, trace=trace)


def test_axis_acceleration_is_the_planned_paths_and_the_takeup_is_apart():
    prof = _bench()
    res = _sim(prof, REVERSAL, trace=True)
    js = res.to_json()
    limit = prof.axes["x"].max_accel
    assert 0.9 * limit < js["max_axis_acceleration"]["x"] <= limit * (1 + 1e-6)
    assert js["limits_exceeded"] == []
    assert js["max_takeup_acceleration"]["x"] > 0 and js["max_takeup_velocity"]["x"] > 0
    # the motor-side reference (path + offset ramp) is over the path's limit: what the old figure reported
    ref = res.trace.ref[:np.flatnonzero(res.trace.block_index == res.trace.block_index[-1])[0]]
    motor = np.abs(np.diff(np.vstack([START, START, ref]), n=2, axis=0)).max(axis=0)[0] * prof.sample_hz ** 2
    assert motor > limit * 1.05
    # with no backlash there is no ramp: the same path figures, a zero take-up
    none = _sim(_bench(backlash_mode="none"), REVERSAL).to_json()
    assert none["max_takeup_acceleration"] == {"x": 0.0, "y": 0.0, "z": 0.0}
    assert np.isclose(none["max_axis_acceleration"]["x"], js["max_axis_acceleration"]["x"], rtol=1e-6)


def test_limits_exceeded_names_the_axis_over_its_limit():
    # G61.1 is the seed's trapezoid at the path's 500 mm/s^2: it does not look at an axis's own 400
    prof = _bench(max_accel=400.0, backlash_mode="none")
    js = _sim(prof, "G21 G90 G61.1\nG1 X110 F3000\nM2\n").to_json()
    over = js["limits_exceeded"]
    assert [(e["axis"], e["quantity"], e["limit"]) for e in over] == [("x", "acceleration", 400.0)]
    assert over[0]["value"] == js["max_axis_acceleration"]["x"] > 400.0
    # the same move blended (G64) keeps the axis limit
    assert _sim(prof, "G21 G90 G64\nG1 X110 F3000\nM2\n").to_json()["limits_exceeded"] == []


def test_the_text_output_names_the_limit_exceeded(tmp_path, capsys):
    from console.cli import build_parser
    from console.commands import simulate as simulate_command
    from console.profile.loader import resolve_profile_path
    text = resolve_profile_path("bench-mill-mm").read_text(encoding="utf-8")
    text = text.replace('path_mode = "G64"', 'path_mode = "G61.1"')
    text = text.replace("max_accel_per_s2 = 500.0", "max_accel_per_s2 = 400.0")
    (tmp_path / "x400.toml").write_text(text, encoding="utf-8")
    (tmp_path / "x.ngc").write_text("G21 G90\nG1 X110 F3000\nM2\n")
    args = build_parser(only="simulate").parse_args(["simulate", str(tmp_path / "x.ngc"), "--profile",
                                                     str(tmp_path / "x400.toml")])
    simulate_command.run(args)
    lines = [line for line in capsys.readouterr().out.splitlines() if line.startswith("axis limits")]
    assert lines == ["axis limits          x acceleration 500 over the profile's 400 mm/s^2"]

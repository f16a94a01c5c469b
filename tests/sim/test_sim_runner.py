"""The offline runner with the real planner: following error, backlash compensation, determinism, output."""

import dataclasses

import numpy as np
import pytest
from sim_blocks import line_blocks

from console.offline.runner import simulate

START = (3.0, 2.0, -1.0)


def _run(profile, moves, feed, **kw):
    return simulate(profile, line_blocks(START, moves, feed), start=START, trace=True, estimate=False, **kw)


@pytest.mark.parametrize("speed_ipm", [6, 24])
def test_following_error_is_speed_over_kt_at_constant_speed(lc30a, speed_ipm):
    res = _run(lc30a, [(1.0, 0, 0)], speed_ipm)
    tr = res.trace
    v = speed_ipm / 60.0
    speed = np.abs(np.diff(tr.ref[:, 0], prepend=tr.ref[0, 0])) * lc30a.sample_hz
    at = np.flatnonzero(np.abs(speed - v) < 1e-6 * v)
    steady = at[(at > at[0] + 30) & (at < at[-1])]            # 30 samples ~ 7 closed-loop time constants
    ferr = tr.following_error[steady, 0]
    sim = lc30a.sim.axes["x"]
    kt_true = lc30a.axis_model("x").kt_per_s * sim.rpm_at_full_scale / lc30a.axes["x"].drive.rpm_at_full_scale
    # the friction deadband needs its volts on top: that many DAC counts more, at Kp = 1 as many counts of error
    friction = sim.friction_v / lc30a.kdac_v_per_count * lc30a.axes["x"].units_per_count
    expected = v / kt_true + friction
    # the DAC takes whole counts: the error dithers within a count of speed/Kt
    assert abs(ferr.mean() - expected) < 0.3e-4
    assert np.all(np.abs(ferr - expected) < 1.0e-4)


@pytest.mark.parametrize("mode", ["takeup", "offset"])
def test_planner_backlash_compensation_removes_the_plants_lost_motion(lc30a, mode):
    moves = [(0.3, 0.2, 0.1), (-0.3, -0.2, -0.1)]           # out and back: every axis reverses
    lost = _run(dataclasses.replace(lc30a, backlash_mode="none"), moves, 12)
    b = [lc30a.sim.axes[a].backlash for a in "xyz"]
    for a, bb in zip("xyz", b):                               # uncompensated: short by the backlash
        assert lost.final_position_error[a] == pytest.approx(bb, abs=1.5e-4)
    comp = _run(dataclasses.replace(lc30a, backlash_mode=mode), moves, 12)
    for a, bb in zip("xyz", b):                               # compensated: off by what the profile has wrong
        assert abs(comp.final_position_error[a]) <= abs(bb - lc30a.axes[a].backlash) + 1.5e-4
    assert comp.max_contour_error < lost.max_contour_error


def test_same_run_twice_gives_identical_traces(lc30a):
    noisy = dataclasses.replace(lc30a, sim=dataclasses.replace(lc30a.sim, noise_counts=0.7))
    a = _run(noisy, [(0.3, 0.2, 0.0), (-0.1, 0.3, -0.05)], 18, ff=True)
    b = _run(noisy, [(0.3, 0.2, 0.0), (-0.1, 0.3, -0.05)], 18, ff=True)
    assert a.samples == b.samples
    for name in ("ref", "actual", "table", "dac", "contour_error"):
        assert np.array_equal(getattr(a.trace, name), getattr(b.trace, name))
    assert a.to_json() | {"wall_time_s": 0} == b.to_json() | {"wall_time_s": 0}


def test_json_shape(lc30a):
    res = _run(lc30a, [(0.1, 0.1, 0.0)], 24)
    js = res.to_json()
    assert list(js) == ["ok", "samples", "sim_time_s", "wall_time_s", "estimated_time_s",
                        "max_following_error", "max_contour_error", "rms_contour_error",
                        "final_position_error", "units", "max_path_deviation", "max_axis_velocity",
                        "max_axis_acceleration",
                        "max_takeup_velocity", "max_takeup_acceleration", "limits_exceeded"]
    assert set(js["max_following_error"]) == {"x", "y", "z"} and js["units"] == "inch"
    assert js["max_axis_velocity"]["x"] == js["max_axis_velocity"]["y"] > 0    # a 45-degree move
    assert js["ok"] is True and js["samples"] == res.trace.t_s.size
    assert js["sim_time_s"] == pytest.approx(js["samples"] / 150.0)


def test_leaving_the_travel_is_not_ok(lc30a):
    res = _run(lc30a, [(0.0, 0.0, 1.48)], 24)                 # Z to +0.48: past the +0.45 limit switch
    assert not res.ok and "limit switch" in res.problems[0]


def test_trace_csv(lc30a, tmp_path):
    res = _run(lc30a, [(0.05, 0, 0)], 6)
    out = tmp_path / "t.csv"
    res.trace.write_csv(out)
    lines = out.read_text().splitlines()
    assert lines[0].split(",") == ["t_s", "ref_x", "ref_y", "ref_z", "actual_x", "actual_y", "actual_z",
                                   "dac_x", "dac_y", "dac_z", "contour_error"]
    assert len(lines) == res.samples + 1

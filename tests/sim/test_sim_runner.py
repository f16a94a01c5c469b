"""The offline runner on a stand-in reference generator: following error, backlash, determinism."""

import dataclasses

import numpy as np
import pytest
from conftest import LineRefs, line_blocks

from console.offline.runner import simulate

START = (3.0, 2.0, -1.0)


def _run(profile, moves, feed, **kw):
    blocks = line_blocks(START, moves, feed)
    return simulate(profile, blocks, start=START, planner=LineRefs(profile, blocks, START), trace=True, **kw)


@pytest.mark.parametrize("speed_ipm", [6, 24])
def test_following_error_is_speed_over_kt_at_constant_speed(lc30a, speed_ipm):
    res = _run(lc30a, [(2.0, 0, 0)], speed_ipm)
    tr = res.trace
    v = speed_ipm / 60.0
    steady = np.abs(np.linalg.norm(tr.ref - np.roll(tr.ref, 1, axis=0), axis=1) * lc30a.sample_hz - v) < 1e-9
    steady &= np.arange(len(steady)) > np.argmax(steady) + 50       # past the transient
    ferr = tr.following_error[steady, 0]
    km = 2878.5 / 2850.0                                            # the [sim] drive gain of X
    kt_true = lc30a.axis_model("x").kt_per_s * km
    # the DAC takes whole counts: the error dithers within a count of speed/Kt
    assert abs(ferr.mean() - v / kt_true) < 0.5e-4
    assert np.all(np.abs(ferr - v / kt_true) < 1.0e-4)


def test_backlash_is_lost_motion_without_compensation(lc30a):
    res = _run(lc30a, [(0.5, 0, 0), (-0.5, 0, 0)], 12)
    assert res.final_position_error["x"] == pytest.approx(lc30a.sim.axes["x"].backlash, abs=1.5e-4)
    assert abs(res.trace.actual[-1, 0] - START[0]) < 1.5e-4              # the encoder is back home


def test_same_run_twice_gives_identical_traces(lc30a):
    noisy = dataclasses.replace(lc30a, sim=dataclasses.replace(lc30a.sim, noise_counts=0.7))
    a = _run(noisy, [(0.3, 0.2, 0.0), (-0.1, 0.3, -0.05)], 18)
    b = _run(noisy, [(0.3, 0.2, 0.0), (-0.1, 0.3, -0.05)], 18)
    assert a.samples == b.samples
    for name in ("ref", "actual", "table", "dac", "contour_error"):
        assert np.array_equal(getattr(a.trace, name), getattr(b.trace, name))
    assert a.to_json() | {"wall_time_s": 0} == b.to_json() | {"wall_time_s": 0}


def test_json_shape(lc30a):
    res = _run(lc30a, [(0.1, 0.1, 0.0)], 24)
    js = res.to_json()
    assert list(js) == ["ok", "samples", "sim_time_s", "wall_time_s", "estimated_time_s",
                        "max_following_error", "max_contour_error", "rms_contour_error",
                        "final_position_error", "units"]
    assert set(js["max_following_error"]) == {"x", "y", "z"} and js["units"] == "inch"
    assert js["ok"] is True and js["samples"] == res.trace.t_s.size


def test_trace_csv(lc30a, tmp_path):
    res = _run(lc30a, [(0.05, 0, 0)], 6)
    out = tmp_path / "t.csv"
    res.trace.write_csv(out)
    lines = out.read_text().splitlines()
    assert lines[0].split(",") == ["t_s", "ref_x", "ref_y", "ref_z", "actual_x", "actual_y", "actual_z",
                                   "dac_x", "dac_y", "dac_z", "contour_error"]
    assert len(lines) == res.samples + 1

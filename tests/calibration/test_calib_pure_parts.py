"""Backlash statistics, pitch table, gain matching, contour model and text plots, without an engine."""

import math

import numpy as np
import pytest

from console.calibration.backlash_stats import backlash_stats, lost_motion
from console.calibration.contour_model import identified_profile, predict_contours
from console.calibration.gain_match import constant_speed_gain, matching_factors, mismatch_pct
from console.calibration.pitch_table import build_table, errors, peak_error, points
from console.calibration.textplot import plot_lines
from console.profile import load_profile


def test_backlash_stats_proposal_rounds_to_blu():
    s = backlash_stats([0.04098, 0.04102, 0.0410, 0.04101], 0.0001)
    assert s.proposal == pytest.approx(0.0410)
    assert s.spread == pytest.approx(0.00004)
    assert s.samples == 4
    with pytest.raises(ValueError):
        backlash_stats([], 0.0001)


def test_lost_motion_takes_the_table_travel_off():
    # noticed late: the screw went 0.0450, the table had already moved 0.0040 of it
    assert lost_motion(-0.0450, -0.0040) == pytest.approx(0.0410)


def _sine_error(pos, amp=0.003, period=2.0):
    return amp * np.sin(2 * math.pi * pos / period)


def test_pitch_table_cancels_a_sinusoidal_error():
    nodes = points(0.0, 4.0, 0.1)
    assert len(nodes) == 41
    err = _sine_error(nodes) + 0.5               # an arbitrary table-sensor offset
    table = build_table(nodes, err, err + 0.0001)
    assert table.fwd[0] == 0.0 and table.rev[0] == pytest.approx(-0.0001)
    check = points(0.0, 4.0, 0.05)
    # a motor at command + trim puts the table at (command + trim) + error(command + trim)
    landed = np.array([p + table.trim(p, +1) for p in check])
    table_pos = landed + _sine_error(landed) + 0.5
    after = peak_error(errors(table_pos, check), 0.5)
    before = peak_error(err, 0.5)
    assert before == pytest.approx(0.003, rel=0.01)
    assert after < before / 10
    assert table.rows()[1][0] == pytest.approx(0.1)


def test_pitch_table_refuses_bad_positions():
    with pytest.raises(ValueError):
        build_table(np.array([0.0, 0.0]), np.zeros(2), np.zeros(2))


def test_constant_speed_gain_of_a_first_order_loop():
    period = 1 / 150
    t = np.arange(600) * period
    speed = 0.2
    ref = np.minimum(t, 3.0) * speed
    k = 37.1
    act = np.zeros_like(ref)
    for i in range(1, len(t)):               # a pure K/s loop, discretised exactly
        act[i] = ref[i - 1] + (act[i - 1] - ref[i - 1]) * math.exp(-k * period) + speed * (
            period - (1 - math.exp(-k * period)) / k) * (t[i] <= 3.0)
    g = constant_speed_gain(t, ref, ref - act, k)
    assert g.gain_per_s == pytest.approx(k, rel=0.02)
    with pytest.raises(ValueError):
        constant_speed_gain(t, np.zeros_like(t), np.zeros_like(t), k)


def test_matching_factors_and_mismatch():
    f = matching_factors({"x": 37.5, "y": 36.7}, {"x": 1.0, "y": 1.0}, 37.1)
    assert 37.5 * f["x"] == pytest.approx(37.1) and 36.7 * f["y"] == pytest.approx(37.1)
    assert mismatch_pct({"x": 37.5, "y": 36.7}) == pytest.approx(100 * 0.8 / 37.1)


def test_gain_mismatch_makes_contour_error_and_matching_removes_it():
    p = load_profile("lc30a")
    kt = {"x": 37.47, "y": 36.73, "z": 37.1}
    before = predict_contours(p, kt, {"x": 1.0, "y": 1.0, "z": 1.0}, 24.0, 2.0)
    after = predict_contours(p, kt, {a: 37.1 / k for a, k in kt.items()}, 24.0, 2.0)
    assert before["line45_max"] > 1.2e-4 > after["line45_max"]
    assert after["circle_max"] < before["circle_max"]


def test_identified_profile_carries_the_measured_gain():
    p = load_profile("lc30a")
    m = identified_profile(p, {"x": 40.0}, {"x": 0.9})
    assert m.axes["x"].gain_factor == 0.9 and m.axes["x"].backlash == 0.0
    model_kt = m.sim.axes["x"].rpm_at_full_scale / p.axes["x"].drive.rpm_at_full_scale * p.axis_model("x").kt_per_s
    assert model_kt == pytest.approx(40.0)


def test_text_plot_marks_every_series():
    lines = plot_lines([1, 10, 100], {"a": [0, 1, 2], "b": [2, 1, 0]}, width=20, height=5, log_x=True)
    body = "\n".join(lines)
    assert "*" in body and "o" in body and "* a" in lines[1]
    assert plot_lines([], {"a": []}) == ["(no data)"]

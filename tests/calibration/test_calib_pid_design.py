"""PD design by pole-zero cancellation reproduces the seed's §2.3.4 and §2.5.2 figures for lc30a."""

import math
import sys

import numpy as np
import pytest

from console.calibration.pid_design import choose_kp, design_pid, predict_response
from console.profile import load_profile


@pytest.fixture(scope="module")
def lc30a_design():
    m = load_profile("lc30a").axis_model("x")
    return design_pid(m.km_rad_per_s_per_v, m.tau_s, m.kdac_v_per_count, m.ke_counts_per_rad)


def test_seed_figures(lc30a_design):
    d = lc30a_design
    assert d.kt_per_s == pytest.approx(37.1, abs=0.05)
    assert d.crossover_rad_s == pytest.approx(35.2, abs=0.05)
    assert d.bandwidth_hz == pytest.approx(5.6, abs=0.01)
    assert d.recommended_sample_hz == 112.0
    assert (d.kp, d.ki, d.kd_s) == (1.0, 0.0, pytest.approx(0.030))
    assert d.ff1_dac_per_count_per_s == pytest.approx(1 / 37.109, rel=1e-3)


def test_python_control_figures(lc30a_design):
    d = lc30a_design
    assert d.crossover_exact_rad_s == pytest.approx(28.29, abs=0.02)
    # pole-zero cancellation leaves Kp*Kt/s: crossover Kt, 90 degrees of margin
    assert d.compensated_crossover_rad_s == pytest.approx(d.kt_per_s, rel=1e-3)
    assert d.phase_margin_deg == pytest.approx(90.0, abs=0.1)
    assert d.closed_loop_bandwidth_hz == pytest.approx(d.kt_per_s / (2 * math.pi), rel=5e-3)
    assert d.bode_compensated.mag_db[0] > 0 > d.bode_compensated.mag_db[-1]
    assert d.bode_drive.phase_deg[-1] < -170


def test_weak_drive_gets_more_kp_and_a_good_kp_is_kept():
    assert choose_kp(40.0) == 1.0
    assert choose_kp(20.0) * 20.0 >= 33.3
    assert choose_kp(6.1, current_kp=20.0) == 20.0          # bench-mill-mm: 122 1/s, kept


def test_rate_follows_the_loop_gain_with_kp():
    # bench-mill-mm: Kt 6.1 1/s, Kp 20, tau 10 ms -> Kp*Kt = 122 1/s, asymptotic crossover sqrt(122/0.01)
    m = load_profile("bench-mill-mm").axis_model("x")
    d = design_pid(m.km_rad_per_s_per_v, m.tau_s, m.kdac_v_per_count, m.ke_counts_per_rad, current_kp=20.0)
    assert d.kd_s == pytest.approx(0.2)
    assert d.crossover_rad_s == pytest.approx(math.sqrt(20 * m.kt_per_s / 0.01), rel=1e-6)
    assert d.recommended_sample_hz == m.recommended_sample_hz


def test_predicted_step_is_critically_damped():
    ref = np.r_[np.zeros(5), np.full(100, 50.0)]
    y = predict_response(37.1, 0.03, 1.0, 0.03, 1 / 150, ref)
    assert y[-1] == pytest.approx(50.0, abs=0.05)
    assert y.max() <= 50.0 * 1.001
    assert np.all(np.diff(y) >= -1e-9)


def test_predicted_step_with_low_kd_overshoots():
    ref = np.r_[np.zeros(5), np.full(100, 50.0)]
    assert predict_response(37.1, 0.03, 3.0, 0.0, 1 / 150, ref).max() > 51.0


def test_control_imported_only_when_designing():
    import subprocess
    code = "import console.calibration.pid_design, sys; print('control' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"

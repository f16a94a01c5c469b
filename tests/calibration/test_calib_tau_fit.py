"""The least-squares step fit recovers tau and speed; current-limited steps are flagged."""

import math

import numpy as np
import pytest

from console.calibration.tau_fit import StepFit, combine_steps, fit_step, flag_current_limit

T = 1.0 / 150.0


def synth_step(speed_counts_per_s, tau_s, accel_limit=math.inf, n=60, v0=0.0):
    """ZOH first-order speed with an acceleration cap, position quantised to counts."""
    x, v, out = 0.0, v0, []
    sub = 50
    dt = T / sub
    for _ in range(n):
        out.append(math.floor(x + 0.5))
        for _ in range(sub):
            a = (speed_counts_per_s - v) / tau_s
            a = max(-accel_limit, min(accel_limit, a))
            v += a * dt
            x += v * dt
    return np.arange(n) * T + 12.34, np.array(out, float)


@pytest.mark.parametrize("tau_s", [0.02, 0.03, 0.05])
def test_fit_recovers_tau_and_speed(tau_s):
    t, x = synth_step(1500.0, tau_s)
    tau, speed, res = fit_step(t, x)
    assert tau == pytest.approx(tau_s, rel=0.03)
    assert speed == pytest.approx(1500.0, rel=0.005)
    assert res < 0.6


def test_fit_does_not_need_rest_at_start():
    t, x = synth_step(2000.0, 0.03, v0=-300.0)
    tau, speed, _ = fit_step(t, x)
    assert tau == pytest.approx(0.03, rel=0.03)
    assert speed == pytest.approx(2000.0, rel=0.005)


def test_too_few_samples_is_refused():
    with pytest.raises(ValueError):
        fit_step(np.arange(3.0), np.arange(3.0))


def test_large_steps_flagged_as_current_limited():
    fits = []
    for dac in (8, 16, 32, 48, 64, 96, 127):
        speed = 37.5 * dac
        t, x = synth_step(speed, 0.03, accel_limit=50000.0)   # limits steps above ~40 counts
        tau, sp, res = fit_step(t, x)
        fits.append(StepFit(dac, dac * 10 / 128, tau, sp, res, len(t), sp / tau))
    flagged = flag_current_limit(fits)
    limited = {f.dac_counts for f in flagged if f.current_limited}
    assert limited == {96, 127}
    drive = combine_steps(fits, 100 / (2 * math.pi))
    assert drive.tau_s == pytest.approx(0.03, rel=0.03)
    assert drive.linear_steps == 5
    assert all(f.current_limited == (f.dac_counts >= 96) for f in drive.steps)
    # 37.5 counts/s per DAC count = Kdac * Km * Ke
    assert drive.km_rad_per_s_per_v * (10 / 128) * (100 / (2 * math.pi)) == pytest.approx(37.5, rel=0.01)

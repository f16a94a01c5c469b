"""The CLU: three loops from a profile, unwrapping, quantised clipped output, set_axis, reset."""

import numpy as np
import pytest

from console.profile import load_profile
from console.servo import Clu


@pytest.fixture(scope="module")
def lc30a():
    return load_profile("lc30a")


def test_proportional_output_is_quantised_and_clipped(lc30a):
    clu = Clu(lc30a)
    clu.set_axis(0, kd=0.0)
    clu.set_axis(1, kd=0.0)
    clu.set_axis(2, kd=0.0)
    clu.reset([0, 0, 0], [0, 0, 0])
    dac = clu.update([0, 0, 0], [10.4, -1000.0, 0.6])
    assert isinstance(dac, np.ndarray)
    assert dac.tolist() == [10, -127, 1]
    assert clu.ferror_counts.tolist() == [10.4, -1000.0, 0.6]


def test_unwraps_the_profile_counter_width(lc30a):
    clu = Clu(lc30a)
    clu.reset([4095, 0, 0], [5000, 0, 0])
    clu.update([3, 0, 0], [5004, 0, 0])
    assert clu.actual_counts[0] == 5004
    assert clu.counts_per_unit.tolist() == [10000.0, 10000.0, 10000.0]


def test_feedforward_asks_for_the_speed_of_the_coming_period(lc30a):
    clu = Clu(lc30a)
    clu.set_axis(0, kp=0.0, kd=0.0, ff1=0.01, ff2=0.0)
    clu.reset([0, 0, 0], [0, 0, 0])
    dac = clu.update([0, 0, 0], [0, 0, 0], [1000.0, 0, 0], [7500.0, 0, 0])
    # (1000 + 7500 * Ts) * 0.01 = 10.5 -> 11 (the backward-difference speed advanced one period)
    assert dac[0] == 11
    half = Clu(lc30a, ff_lead_s=0.5 / 150)
    half.set_axis(0, kp=0.0, kd=0.0, ff1=0.01, ff2=0.0)
    half.reset([0, 0, 0], [0, 0, 0])
    assert half.update([0, 0, 0], [0, 0, 0], [1000.0, 0, 0], [7500.0, 0, 0])[0] == 10


def test_reset_clears_derivative_memory(lc30a):
    clu = Clu(lc30a)
    clu.reset([0, 0, 0], [0, 0, 0])
    clu.update([0, 0, 0], [50, 0, 0])
    clu.reset([0, 0, 0], [0, 0, 0])
    assert clu.update([0, 0, 0], [0, 0, 0]).tolist() == [0, 0, 0]


def test_dac_error_feedback_makes_the_mean_output_the_command(lc30a):
    plain = Clu(lc30a, dac_error_feedback=False)
    carry = Clu(lc30a)
    for clu in (plain, carry):
        clu.set_axis(0, kd=0.0)
        clu.reset([0, 0, 0], [0, 0, 0])
    outs = {id(c): [] for c in (plain, carry)}
    for _ in range(100):
        for clu in (plain, carry):
            outs[id(clu)].append(int(clu.update([0, 0, 0], [10.3, 0, 0])[0]))
    assert set(outs[id(plain)]) == {10}
    assert sum(outs[id(carry)]) / 100 == pytest.approx(10.3, abs=0.011)
    assert set(outs[id(carry)]) == {10, 11}

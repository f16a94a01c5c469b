"""Seed §3.3.2 trapezoid worked by hand: 1.0 in/s^2, 150 Hz, BLU 0.0001 in, 6..24 in/min."""

import math

import pytest

from console.motion.trapezoid import accel_blu_per_sample2, plan, rate_blu_per_sample

HZ, BLU = 150.0, 0.0001
ACL = accel_blu_per_sample2(1.0, 1 / HZ, BLU)          # 1/150^2/1e-4 = 0.4444 BLU/sample^2


def test_units_conversion_matches_the_seed():
    assert ACL == pytest.approx(1.0 / 22500 / 1e-4)
    # 24 in/min at 150 Hz: the seed's 0.00267 in segment = 26.67 BLU a sample
    assert rate_blu_per_sample(24.0, 1 / HZ, BLU) == pytest.approx(26.6667, abs=1e-4)


@pytest.mark.parametrize("feed, pt1", [(6, 15), (12, 30), (18, 45), (24, 60)])
def test_pt1_pt3_area_by_hand(feed, pt1):
    rate = rate_blu_per_sample(feed, 1 / HZ, BLU)
    t = plan(10000.0, rate, ACL, ACL)                  # a 1 inch move
    assert t.pt1 == pytest.approx(pt1) and t.pt3 == pytest.approx(pt1)        # eq. 3.1
    assert t.area1 == pytest.approx(0.5 * pt1 * rate)                          # eq. 3.2
    assert t.area2 == pytest.approx(10000.0 - 2 * t.area1)                     # eq. 3.3
    assert t.pt2 == pytest.approx(t.area2 / rate)                              # eq. 3.4
    assert t.area3m == pytest.approx(t.area3 + rate)                           # eq. 3.6
    assert t.dclmod == pytest.approx(0.5 * rate * rate / t.area3m)             # eq. 3.7
    assert t.pt3mod == pytest.approx(pt1 + 2)                                  # eq. 3.8: PT3 + 2
    assert t.reductions == 0


def test_one_inch_at_24_ipm_is_437_samples():
    # PT1 = 60, PT2 = 8400/26.67 = 315, PT3MOD = 62 -> 437 samples, 2.913 s
    t = plan(10000.0, rate_blu_per_sample(24, 1 / HZ, BLU), ACL, ACL)
    assert (t.n1, t.n2, t.n3) == (60, 315, 62)
    assert t.dcl_last == pytest.approx(t.dclmod, rel=1e-9)   # PT3MOD whole: no scaling needed


def test_one_inch_at_6_ipm_is_1517_samples():
    t = plan(10000.0, rate_blu_per_sample(6, 1 / HZ, BLU), ACL, ACL)
    assert (t.n1, t.n2, t.n3) == (15, 1485, 17)
    assert t.dclmod == pytest.approx(0.5 * (6 / 60 / 150 / 1e-4) ** 2 / (50 + 6 / 60 / 150 / 1e-4))


def test_short_move_cuts_the_feed_to_90_percent_until_it_fits():
    # 0.1 in at 24 in/min: AREA1 + AREA3 = 1600 BLU > 1000, so 24 -> 21.6 -> 19.44 -> 17.496
    t = plan(1000.0, rate_blu_per_sample(24, 1 / HZ, BLU), ACL, ACL)
    assert t.reductions == 3
    assert t.rate_blu == pytest.approx(rate_blu_per_sample(24 * 0.9 ** 3, 1 / HZ, BLU))
    assert t.area2 >= 0


def _staircase(t):
    return [t.speed_blu(k) for k in range(1, t.samples + 1)]


@pytest.mark.parametrize("delta", [1.0, 7.3, 99.0, 1000.0, 1234.567, 10000.0, 98765.4])
@pytest.mark.parametrize("feed", [0.5, 6, 13.7, 24, 60])
def test_staircase_sums_exactly_to_delta_and_respects_limits(delta, feed):
    rate = rate_blu_per_sample(feed, 1 / HZ, BLU)
    t = plan(delta, rate, ACL, ACL * 1.3)
    v = _staircase(t)
    assert math.fsum(v) == pytest.approx(delta, abs=1e-9)
    assert t.distance_blu(t.samples) == pytest.approx(delta, abs=1e-9)
    assert v[0] == 0.0 and max(v) <= t.rate_blu + 1e-12 <= rate + 1e-12
    steps = [b - a for a, b in zip([0.0] + v, v + [0.0])]
    assert max(steps) <= ACL + 1e-12                          # acceleration limit
    assert min(steps) >= -ACL * 1.3 - 1e-12                   # DCLMOD' never above DCL
    assert all(x >= 0 for x in v)


def test_distance_closed_form_matches_the_sum():
    t = plan(5555.5, 20.0, ACL, ACL)
    acc = 0.0
    for k in range(1, t.samples + 1):
        acc += t.speed_blu(k)
        assert t.distance_blu(k) == pytest.approx(acc, abs=1e-7)


def test_too_short_is_no_move():
    assert plan(0.0, 10.0, ACL, ACL) is None

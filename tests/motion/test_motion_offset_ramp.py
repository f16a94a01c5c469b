"""The offset ramp (backlash.OffsetRamp) when the path reverses again while the offset still moves."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from console.motion.backlash import OffsetRamp, ramp_samples

B = 0.01                                   # mm of backlash
N = ramp_samples(B, 500.0 / 60.0, 500.0, 1000.0)   # bench-mill-mm's: 10 samples


def _offsets(directions, n=N):
    """The x offset after each sample of a path whose x step has the given signs (0: standing), and active."""
    ramp = OffsetRamp((B, 0.0, 0.0), (n, 0, 0), 1e-9)
    out, active = [0.0], []
    for d in directions:
        ramp.update(1e-3 * d, 0.0, 0.0)
        out.append(ramp.offset[0])
        active.append(ramp.active)
    return out, active


def _check_smooth(xs, n):
    """Speed within the full ramp's peak pi/2 B/n, acceleration within its pi^2/2 B/n^2, offset in [-B, 0]."""
    v = [b - a for a, b in zip(xs, xs[1:])]
    acc = [b - a for a, b in zip(v, v[1:])]
    assert max(abs(a) for a in acc) <= 0.5 * math.pi ** 2 * B / n ** 2 * (1 + 1e-9)
    assert max(abs(s) for s in v) <= 0.5 * math.pi * B / n * (1 + 1e-9)
    assert all(-B * (1 + 1e-12) <= x <= 1e-15 for x in xs)


def test_a_reversal_at_the_ramps_fastest_point_brakes_instead_of_restarting_from_rest():
    # - for half a ramp (the offset runs toward -B at its fastest), then + again: the old ramp restarted
    # from rest there, a speed step of ~pi/2 B/N in one sample (Cereal's z: 1,705 mm/s^2)
    xs, _ = _offsets([-1] * (N // 2) + [1] * (3 * N) + [0] * (2 * N))
    _check_smooth(xs, N)
    assert xs[-1] == 0.0


@pytest.mark.parametrize("n", [1, 3, N, 37])
@settings(max_examples=150, deadline=None)
@given(runs=st.lists(st.tuples(st.sampled_from([-1, 0, 1]), st.integers(1, 80)), min_size=1, max_size=12))
def test_any_reversals_keep_the_offset_smooth_bounded_and_countable(n, runs):
    dirs = [d for d, k in runs for _ in range(k)] + [0] * (3 * n + 3)
    xs, active = _offsets(dirs, n)
    _check_smooth(xs, n)
    last, flips = 1, []
    for k, d in enumerate(dirs):
        if d != 0 and d != last:
            last = d
            flips.append(k)
    if flips:
        # the last reversal's ramp ends a fixed span after it, whatever the offset was doing (the
        # estimate counts a program's tail from that): ramp n, the brake's share, then rest at the target
        end = max(k for k, a in enumerate(active) if a) + 1     # the sample whose end makes it inactive
        assert end - flips[-1] + 1 == n + math.floor(n / math.pi) + 1
        assert xs[end + 1] == (0.0 if last > 0 else -B)

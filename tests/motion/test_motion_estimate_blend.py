"""The blended estimate (estimate_blend.py) against the planner's samples: within 2.5% plus 2 samples a move."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from blend_helpers import limited_profile, mode_block
from console.gcode.canon import Block, Kind, blocks_to_array
from console.motion import estimate_time_s
from console.motion.estimate import count_samples
from test_motion_blend_random import START, build, moves

REL, PER_MOVE = 0.025, 2.0          # the stated tolerance: 2.5% of the planner's count + 2 samples a move


def _check(prof, blocks, start, n_moves):
    exact = count_samples(prof, blocks, start)              # the planner's own samples
    est = estimate_time_s(prof, blocks, start) * prof.sample_hz
    assert abs(est - exact) <= REL * exact + PER_MOVE * n_moves, (est, exact)
    return est, exact


@pytest.mark.parametrize("backlash", ["none", "takeup"])
@pytest.mark.parametrize("name", ["bench-mill-mm", "lc30a"])
@pytest.mark.parametrize("mode", ["G64", "G61"])
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(moves=moves, tol=st.floats(0.002, 0.1))
def test_random_blended_programs_estimate_within_tolerance(name, mode, backlash, moves, tol):
    prof = limited_profile(name=name, mode=mode, tol=0.05, backlash=backlash)
    blocks, _ = build(moves, tol)
    if mode == "G61":
        blocks = blocks[1:]                                  # the profile's G61, not the program's G64
    _check(prof, blocks, START, len(moves))


def _zigzag(n, step_mm, z_mm, feed, seed=3):
    """CAM-like surface: n short segments along X with random Z steps (as stellabee1's)."""
    rng = np.random.default_rng(seed)
    pos = np.array(START)
    out = []
    for k in range(n):
        pos = pos + (step_mm * rng.uniform(0.5, 1.5), 0.0, z_mm * rng.uniform(-1, 1))
        out.append(Block(Kind.LINE, k + 2, end=tuple(pos), feed=feed))
    return out


@pytest.mark.parametrize("backlash", ["none", "offset", "takeup"])
def test_long_zigzag_with_stops_is_within_the_relative_tolerance(backlash):
    """Many runs (a dwell, a spindle event, takeups cut the program) of short segments turning tens of degrees."""
    prof = limited_profile(tol=0.02, backlash=backlash)
    segs = _zigzag(600, 0.15, 0.08, 3000.0)
    blocks = [mode_block(1, 64.0, p=0.02)] + segs[:200] + [Block(Kind.DWELL, 900, p=0.05)] + segs[200:400] \
        + [Block(Kind.SPINDLE, 901, p=1000.0, direction=1)] + segs[400:]
    est, exact = _check(prof, blocks_to_array(blocks), START, len(segs))
    assert abs(est - exact) <= REL * exact                    # without the per-move allowance (measured 1.5%)


def test_exact_path_corners_are_counted_at_their_crawl():
    """G61 square: the corner speed limit (not the feed) sets most of the time; the estimate must see it."""
    prof = limited_profile(mode="G61")
    c = START
    pts = [(c[0] + 5, c[1], c[2]), (c[0] + 5, c[1] + 5, c[2]), (c[0], c[1] + 5, c[2]), c]
    blocks = blocks_to_array([Block(Kind.LINE, k + 1, end=p, feed=3000.0) for k, p in enumerate(pts * 3)])
    est, exact = _check(prof, blocks, START, 12)
    assert abs(est - exact) <= 0.01 * exact                    # measured 0.6%


def test_polygon_circle_in_g64_holds_its_feed():
    prof = limited_profile(tol=0.02)
    r, n = 50.0, 360
    pts = [(START[0] + r * math.cos(2 * math.pi * k / n), START[1] + r * math.sin(2 * math.pi * k / n), START[2])
           for k in range(n + 1)]
    blocks = blocks_to_array([Block(Kind.LINE, k + 1, end=p, feed=1000.0) for k, p in enumerate(pts[1:])])
    est, exact = _check(prof, blocks, pts[0], n)
    assert abs(est - exact) <= 2.0

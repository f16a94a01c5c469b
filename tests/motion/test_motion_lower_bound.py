"""The corner-aware lower bound (motion/lower_bound.py): a hand case, and never above a real run's time."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from blend_helpers import limited_profile, mode_block
from console.gcode.canon import Block, Kind, blocks_to_array
from console.motion.estimate import count_samples
from console.motion.lower_bound import corner_bound_s, lower_bound_s, segment_distances
from test_motion_blend_random import START, build, moves


def test_a_zigzag_in_exact_path_costs_the_deviation_time_of_its_middle_vertex():
    # G61: the tool passes through every vertex; the middle one is h off the outer two's line, in y
    prof = limited_profile(mode="G61")
    h = 0.5
    x, y, z = START
    blocks = blocks_to_array([Block(Kind.LINE, 1, end=(x + 1.0, y + h, z), feed=5000.0),
                              Block(Kind.LINE, 2, end=(x + 2.0, y, z), feed=5000.0),
                              Block(Kind.END, 3, end=(x + 2.0, y, z))])
    feed_s = lower_bound_s(prof, blocks, START)
    corner_s = math.sqrt(8.0 * h / prof.axes["y"].max_accel)      # |y''| <= a: off the chord by a T^2 / 8 at most
    assert corner_s > feed_s
    assert math.isclose(corner_bound_s(prof, blocks, START), 0.5 * (corner_s + feed_s), rel_tol=1e-9)


def test_within_a_tolerance_wide_enough_the_zigzag_costs_only_its_shortened_moves():
    # G64 P0.4: both tubes reach within 0.4 / cos(theta / 2) of the corner, more than h = 0.1
    prof = limited_profile(mode="G64", tol=0.4)
    x, y, z = START
    blocks = blocks_to_array([mode_block(1, 64.0, p=0.4),
                              Block(Kind.LINE, 2, end=(x + 1.0, y + 0.1, z), feed=1000.0),
                              Block(Kind.LINE, 3, end=(x + 2.0, y, z), feed=1000.0),
                              Block(Kind.END, 4, end=(x + 2.0, y, z))])
    assert corner_bound_s(prof, blocks, START) < lower_bound_s(prof, blocks, START)


def test_a_sampled_sine_run_at_its_axis_limit_is_never_faster_than_the_bound():
    # y = A sin(k x) at constant x speed vx passes through all its sample points with |y''| = A k^2 vx^2
    # at most: at vx = sqrt(a_y / A) / k that is a feasible path (speeds inside F and the axis limits)
    prof = limited_profile(mode="G61")
    amp, wave, n = 2.0, 10.0, 400
    k = 2.0 * math.pi / wave
    vx = math.sqrt(prof.axes["y"].max_accel / amp) / k
    assert math.hypot(vx, amp * k * vx) * 60.0 < min(prof.axes["y"].max_feed, prof.axes["x"].max_feed)
    x0, y0, z0 = START
    xs = np.linspace(0.0, 4 * wave, n + 1)[1:]
    blocks = blocks_to_array([Block(Kind.LINE, j + 1, end=(x0 + x, y0 + amp * math.sin(k * x), z0), feed=5000.0)
                              for j, x in enumerate(xs)] + [Block(Kind.END, n + 1, end=(x0, y0, z0))])
    sine_s = 4 * wave / vx
    bound = corner_bound_s(prof, blocks, START)
    assert lower_bound_s(prof, blocks, START) < bound <= sine_s
    assert bound > 0.6 * sine_s             # exact at the peaks, sqrt(|sin|) of it between (measured 0.69)


def test_segment_distances_against_hand_cases():
    p0 = np.array([[0.0, 0, 0], [0, 0, 0], [0, 0, 0]])
    p1 = np.array([[1.0, 0, 0], [1, 0, 0], [1, 0, 0]])
    q0 = np.array([[0.5, 1, 0], [2, 0, 0], [0.5, -1, 1]])      # above the middle, beyond the end, crossing skew
    q1 = np.array([[0.5, 2, 0], [3, 0, 0], [0.5, 1, 1]])
    assert np.allclose(segment_distances(p0, p1, q0, q1), [1.0, 1.0, 1.0])


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(moves, st.floats(0.002, 0.1))
def test_no_run_of_the_planner_is_shorter_than_the_corner_bound(moves, tol):
    # the planner's path is one of the paths the bound covers: within P, inside every axis limit
    prof = limited_profile(tol=0.05)
    blocks, _ = build(moves, tol)
    run_s = count_samples(prof, blocks, START) * prof.period_s
    assert corner_bound_s(prof, blocks, START) <= run_s

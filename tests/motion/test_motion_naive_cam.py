"""G64 Q (naive-CAM merge): nearly collinear short lines run as one move, within Q of their points."""

from __future__ import annotations

import numpy as np

from blend_helpers import axis_acceleration, limited_profile, limits_of, mode_block, path_deviation, record
from console.gcode.canon import Block, Kind, blocks_to_array
from console.motion import Planner, estimate_time_s
from console.motion.estimate import count_samples
from console.motion.naive_cam import extends

START = (20.0, 20.0, -10.0)


def noisy_line(n=120, step=0.2, noise=0.01, feed=3000.0, seed=5):
    """n short segments along X whose ends wander +-noise in Y and Z (CAM output of a straight cut)."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(1, n + 1):
        out.append(Block(Kind.LINE, k + 1, end=(START[0] + k * step, START[1] + rng.uniform(-noise, noise),
                                                START[2] + rng.uniform(-noise, noise)), feed=feed))
    return out


def run(p, q):
    prof = limited_profile(tol=p)
    blocks = blocks_to_array([mode_block(1, 64.0, p=p, q=q)] + noisy_line())
    planner = Planner(prof, blocks, START)
    path, _, idx = record(planner)
    return prof, blocks, planner, path, idx


def test_merged_run_is_faster_and_stays_within_p_plus_q():
    _, _, plain, _, _ = run(0.005, 0.0)
    prof, blocks, merged, path, idx = run(0.005, 0.03)
    assert merged.samples < 0.8 * plain.samples          # the wandering ends no longer slow it down
    assert path_deviation(blocks, START, idx, path) <= 0.005 + 0.03 + 1e-9
    assert np.all(axis_acceleration(path, prof.sample_hz, START) <= limits_of(prof)[1] * (1 + 1e-6))
    assert tuple(path[-1]) == tuple(blocks[-1]["end"])
    assert sorted(set(idx)) == list(range(1, len(blocks)))  # every programmed block is shown as it passes


def test_estimate_merges_the_same_chains():
    prof, blocks, merged, _, _ = run(0.005, 0.03)
    assert merged.samples == count_samples(prof, blocks, START)
    est = estimate_time_s(prof, blocks, START) * prof.sample_hz
    assert abs(est - merged.samples) <= 0.025 * merged.samples


def test_extends_refuses_a_point_beyond_q_or_outside_the_line():
    assert extends((0, 0, 0), [(1.0, 0.01, 0)], (2.0, 0, 0), 0.02)
    assert not extends((0, 0, 0), [(1.0, 0.03, 0)], (2.0, 0, 0), 0.02)
    assert not extends((0, 0, 0), [(2.5, 0.0, 0)], (2.0, 0, 0), 0.02)     # a step back is a corner, not noise

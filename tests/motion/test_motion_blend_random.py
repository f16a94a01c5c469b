"""Random short lines and arcs in G64 P: within P of the path, inside every axis limit, exactly at the end."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from blend_helpers import (axis_acceleration, axis_velocity, limited_profile, limits_of, mode_block,
                           path_deviation, record)
from console.gcode.canon import Block, Kind, Plane, blocks_to_array
from console.motion import Planner
from console.motion.estimate import count_samples
from console.motion.trapezoid import MIN_DELTA_BLU

START = (100.0, 80.0, -20.0)
coord = st.floats(-2.0, 2.0, allow_nan=False)
line_move = st.tuples(st.just("line"), coord, coord, st.floats(-0.5, 0.5), st.floats(200.0, 4000.0))
arc_move = st.tuples(st.just("arc"), st.floats(0.2, 3.0), st.floats(-math.pi, math.pi),
                     st.floats(0.2, 4.0), st.sampled_from([-1, 1]), st.floats(-0.3, 0.3),
                     st.floats(200.0, 3000.0))
moves = st.lists(st.one_of(line_move, line_move, arc_move), min_size=2, max_size=7)


def build(moves, tol):
    blocks = [mode_block(1, 64.0, p=tol)]
    here = np.array(START)
    for n, m in enumerate(moves, start=2):
        if m[0] == "line":
            _, dx, dy, dz, f = m
            here = here + (dx, dy, dz)
            blocks.append(Block(Kind.LINE, n, end=tuple(here), feed=f))
        else:
            _, r, ang, sweep, direction, dz, f = m
            centre = here + r * np.array((math.cos(ang), math.sin(ang), 0.0))
            a0 = math.atan2(here[1] - centre[1], here[0] - centre[0])
            a1 = a0 + direction * sweep
            end = (centre[0] + r * math.cos(a1), centre[1] + r * math.sin(a1), here[2] + dz)
            blocks.append(Block(Kind.ARC, n, end=end, center=tuple(centre), feed=f, direction=direction,
                                plane=Plane.XY, turns=1))
            here = np.array(end)
    blocks.append(Block(Kind.END, len(blocks) + 1, end=tuple(here)))
    return blocks_to_array(blocks), tuple(here)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(moves, st.floats(0.002, 0.1))
def test_random_g64_program_stays_within_p_and_every_axis_limit(moves, tol):
    check_run(moves, tol)


def _moved_to(blocks, blu: float) -> tuple:
    """Where the moves take the tool: the last block's end, unless the last lines are shorter than MIN_DELTA_BLU (1e-9 BLU,
    1e-12 mm here), which the planner takes as no move (stream.py); hypothesis found a program of only such a line.
    """
    pos = tuple(START)
    for b in blocks:
        kind = int(b["kind"])
        if kind == int(Kind.ARC) or (kind == int(Kind.LINE) and math.dist(b["end"], pos) / blu >= MIN_DELTA_BLU):
            pos = tuple(b["end"])
    return pos


def check_run(moves, tol) -> tuple:
    """Run `moves` in G64 P tol: the end point exactly, within P, inside every axis limit, counted; (prof, blocks, n)."""
    prof = limited_profile(tol=0.05)
    blocks, _end = build(moves, tol)
    planner = Planner(prof, blocks, START)
    path, _, idx = record(planner)
    assert tuple(path[-1] if len(path) else START) == _moved_to(blocks, prof.blu)
    feed, acc = limits_of(prof)
    assert path_deviation(blocks, START, idx, path) <= tol * (1 + 1e-9) + 1e-9
    assert np.all(axis_velocity(path, prof.sample_hz) <= feed * (1 + 1e-9))
    assert np.all(axis_acceleration(path, prof.sample_hz, START) <= acc * (1 + 1e-6))
    assert planner.samples == count_samples(prof, blocks, START)
    return prof, blocks, planner.samples


def test_a_sub_micron_line_in_a_corner_keeps_the_limits_and_the_path():
    """Found by hypothesis in CI: CAM round-off lines (1.2e-7 and 6.5e-14 mm) between two lines at right angles.

    The first broke the y acceleration limit by 10% (a blend arc of radius ~0 that one sample jumped across
    with no jump budget); the second read as 0.21 mm off the path (the reference measured the samples after
    it against the round-off line instead of the line before it, which the planner blends from).
    """
    for moves in ([("line", -1.0, 0.0, 0.0, 200.0), ("line", -1.192092896e-07, 0.0, 0.0, 200.0),
                   ("line", 0.0, 1.0, 0.0, 200.0)],
                  [("line", 0.0, 1.0, 0.0, 200.0), ("line", 0.0, 6.515233353297223e-14, 0.0, 200.0),
                   ("line", 1.0, 0.0, 0.0, 200.0)]):
        check_run(moves, 0.0625)

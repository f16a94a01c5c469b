"""The blended time's breakdown (motion/breakdown.py): hand cases for the optimum, and its order on random programs."""

from __future__ import annotations

import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from blend_helpers import limited_profile
from console.gcode.canon import Block, Kind, Plane, blocks_to_array
from console.motion import estimate_time_s
from console.motion.breakdown import breakdown
from test_motion_blend_random import START, build, moves


def test_one_line_from_rest_to_rest_takes_the_triangle_time():
    prof = limited_profile()
    L = 2.0                                                       # mm along x: x limits 500 mm/s^2, 3000 mm/min
    blocks = blocks_to_array([Block(Kind.LINE, 1, end=(START[0] + L, START[1], START[2]), feed=3000.0)])
    a, v = prof.axes["x"].max_accel, 3000.0 / 60.0
    expect = 2.0 * math.sqrt(L / a) if L * a < v * v else L / v + v / a
    got = breakdown(prof, blocks, START)
    assert math.isclose(got["optimal_s"], expect, rel_tol=2e-3), (got["optimal_s"], expect)
    assert math.isclose(got["at_caps_s"], L / v, rel_tol=1e-9)


def test_a_full_circle_at_its_centripetal_limit_runs_at_sqrt_a_r():
    # r = 1 mm in XY: v^2 / r <= 400 mm/s^2 (y, the smaller) caps 20 mm/s, far under F; the ramps at both
    # ends use the friction circle, so the optimum is a little above the circle at the cap
    prof = limited_profile()
    r = 1.0
    c = (START[0] + r, START[1], START[2])
    blocks = blocks_to_array([Block(Kind.ARC, 1, end=START, center=c, plane=Plane.XY, direction=1, turns=1,
                                    feed=3000.0)])
    v = math.sqrt(prof.axes["y"].max_accel * r)
    got = breakdown(prof, blocks, START)
    at_cap = 2 * math.pi * r / v
    assert at_cap < got["optimal_s"] < at_cap + 2 * math.pi * r / v       # the ramps cost less than one more lap
    assert got["optimal_s"] < got["planned_s"]


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(moves=moves, tol=st.floats(0.002, 0.1))
def test_the_optimum_lies_between_the_caps_and_the_planner(moves, tol):
    prof = limited_profile(tol=tol)
    blocks, _ = build(moves, tol)
    got = breakdown(prof, blocks, START)
    if got is None:
        return
    assert got["at_caps_s"] <= got["optimal_s"] * (1 + 1e-9)
    assert got["optimal_s"] <= got["no_margins_s"] * (1 + 1e-3) + 2e-3
    assert got["no_margins_s"] <= got["planned_s"] * (1 + 1e-9)
    assert math.isclose(got["planned_s"] + got["other_s"], estimate_time_s(prof, blocks, START),
                        abs_tol=prof.period_s)
    assert math.isclose(sum(got["caps_s"].values()), got["at_caps_s"], rel_tol=1e-9)

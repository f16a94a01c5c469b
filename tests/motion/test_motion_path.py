"""Path geometry: direction cosines, plane conventions for G2/G3, helices, contour distance, chord bound."""

import math

import pytest

from motion_helpers import arc, line
from console.gcode.canon import Plane
from console.motion.chord import chord_bound, chord_error, segment_length, tangent_step_error
from console.motion.path import ArcPath, LinePath, distance_to_path


def test_line_direction_cosines_eqs_3_10_3_11():
    p = LinePath((0, 0, 0), (3, 4, 12))
    assert p.length == 13.0                                     # eq. 3.10
    assert p.dcos == (3 / 13, 4 / 13, 12 / 13)                  # eq. 3.11
    assert p.point(0.5) == (1.5, 2.0, 6.0) and p.point(1.0) == (3.0, 4.0, 12.0)


@pytest.mark.parametrize("plane, start, end, mid_ccw", [
    (Plane.XY, (1, 0, 0), (0, 1, 0), (1, 1, 0)),       # G17: X -> Y is CCW seen from +Z
    (Plane.XZ, (0, 0, 1), (1, 0, 0), (1, 0, 1)),       # G18: Z -> X is CCW seen from +Y
    (Plane.YZ, (0, 1, 0), (0, 0, 1), (0, 1, 1)),       # G19: Y -> Z is CCW seen from +X
])
def test_plane_conventions_quarter_and_three_quarters(plane, start, end, mid_ccw):
    ccw = ArcPath(start, end, (0, 0, 0), plane, +1, 1)
    assert ccw.sweep == pytest.approx(math.pi / 2)
    assert ccw.length == pytest.approx(math.pi / 2)
    m = ccw.point(0.5)
    assert m == pytest.approx(tuple(c / math.sqrt(2) for c in mid_ccw))
    cw = ArcPath(start, end, (0, 0, 0), plane, -1, 1)
    assert cw.sweep == pytest.approx(-3 * math.pi / 2)
    assert cw.point(0.5) == pytest.approx(tuple(-c / math.sqrt(2) for c in mid_ccw))
    assert cw.point(1.0) == tuple(float(c) for c in end)


def test_full_circle_turns_and_helix():
    c = ArcPath((1, 0, 0), (1, 0, 0.3), (0, 0, 0), Plane.XY, -1, 2)
    assert c.sweep == pytest.approx(-4 * math.pi)
    assert c.length == pytest.approx(math.hypot(4 * math.pi, 0.3))
    assert c.point(0.5) == pytest.approx((1.0, 0.0, 0.15), abs=1e-12)      # one turn, half the rise
    assert c.point(0.25) == pytest.approx((-1.0, 0.0, 0.075), abs=1e-12)
    t = c.tangent(0.0)                                       # eq. 3.13-3.14: at right angles to the radius
    assert t[0] == pytest.approx(0.0, abs=1e-12) and t[1] < 0 and t[2] > 0


def test_quadrant_splits():
    c = ArcPath((0, 0, 0), (0, 0, 0), (0.25, 0, 0), Plane.XY, -1, 1)
    us = c.quadrant_splits()
    assert us == pytest.approx([0.25, 0.5, 0.75])


def test_distance_to_path_line_and_arc():
    assert distance_to_path((0.5, 0.1, 0), line(1, (1, 0, 0), 10), (0, 0, 0)) == pytest.approx(0.1)
    assert distance_to_path((2, 0, 0), line(1, (1, 0, 0), 10), (0, 0, 0)) == pytest.approx(1.0)
    b = arc(1, (0, 1, 0), (0, 0, 0), 10, direction=1)
    r = 1.0002
    assert distance_to_path((r / math.sqrt(2), r / math.sqrt(2), 0), b, (1, 0, 0)) == pytest.approx(2e-4)
    # a point on the circle but outside the swept quarter is as far as the nearer end
    assert distance_to_path((-1, 0, 0), b, (1, 0, 0)) == pytest.approx(math.sqrt(2))


def test_seed_chord_figures():
    seg = segment_length(24, 150)
    assert seg == pytest.approx(0.00267, abs=5e-6)                      # §3.3.4
    assert tangent_step_error(0.040, seg) < 1e-4                        # the seed: < 1 BLU above r = 0.040
    assert tangent_step_error(0.030, seg) > 1e-4
    b = chord_bound(24, 150, 1e-4)
    assert b.min_radius_seed == pytest.approx(0.0355, abs=1e-4) and b.min_radius_seed < 0.040
    assert chord_error(b.min_radius_chord, seg) == pytest.approx(1e-4, rel=1e-6)
    assert tangent_step_error(b.min_radius_seed, seg) == pytest.approx(1e-4, rel=1e-6)

"""Contour error (seed §2.4, §4.3): perpendicular for lines, radial for arcs; checked against motion.path."""

import numpy as np
import pytest

from console.gcode.canon import Block, Kind, Plane, blocks_to_array
from console.motion.path import distance_to_path
from console.offline.contour import contour_errors, radial_error, segment_distance, signed_line_error


def test_line_distance_matches_motion_path():
    rng = np.random.default_rng(1)
    a, b = np.array([1.0, 2.0, -1.0]), np.array([1.5, 2.2, -0.9])
    block = blocks_to_array([Block(Kind.LINE, 1, end=tuple(b), feed=10)])[0]
    pts = a + rng.uniform(-0.2, 1.2, (50, 1)) * (b - a) + rng.normal(0, 1e-3, (50, 3))
    ours = segment_distance(pts, a, b)
    theirs = [distance_to_path(p, block, a) for p in pts]
    assert ours == pytest.approx(theirs, abs=1e-12)


@pytest.mark.parametrize("plane,pair", [(Plane.XY, (0, 1)), (Plane.XZ, (0, 2)), (Plane.YZ, (1, 2))])
def test_radial_error_is_signed_and_matches_motion_path(plane, pair):
    center = np.array([3.0, 2.0, -1.0])
    start = center.copy()
    start[pair[0]] += 0.5
    block = blocks_to_array([Block(Kind.ARC, 1, end=tuple(start), center=tuple(center), plane=plane,
                                   direction=1, turns=1, feed=10)])[0]
    th = np.linspace(0, 2 * np.pi, 40)
    r = 0.5 + np.linspace(-3e-4, 3e-4, 40)
    pts = np.tile(center, (40, 1))
    pts[:, pair[0]] += r * np.cos(th)
    pts[:, pair[1]] += r * np.sin(th)
    ours = radial_error(pts, block, start)
    assert ours == pytest.approx(r - 0.5, abs=1e-12)
    assert np.abs(ours) == pytest.approx([distance_to_path(p, block, start) for p in pts], abs=1e-9)


def test_signed_line_error_left_is_positive():
    pts = np.array([[0.5, 0.1, 0.0], [0.5, -0.1, 0.0]])
    assert signed_line_error(pts, (0, 0, 0), (1, 0, 0), (0, 1)).tolist() == pytest.approx([0.1, -0.1])


def test_a_sample_still_finishing_the_previous_move_is_on_the_path():
    blocks = blocks_to_array([Block(Kind.LINE, 1, end=(1.0, 0.0, 0.0), feed=10),
                              Block(Kind.LINE, 2, end=(1.0, 1.0, 0.0), feed=10),
                              Block(Kind.DWELL, 3, p=1.0)])
    pts = np.array([[0.999, 0.0, 0.0],      # block 1 started, axes still finishing block 0
                    [1.0, 0.5, 0.0002],
                    [1.0, 1.0, 0.0003]])
    err = contour_errors(blocks, (0, 0, 0), np.array([1, 1, 2]), pts)
    assert err == pytest.approx([0.0, 0.0002, 0.0003])
    feed = contour_errors(blocks, (0, 0, 0), np.array([1, 1, 2]), pts, feed_only=True)
    assert np.isnan(feed[2]) and feed[1] == pytest.approx(0.0002)

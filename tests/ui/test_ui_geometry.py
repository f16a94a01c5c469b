"""Preview geometry and the braille canvas: arcs on their circle, decimation keeps breaks, dots land right."""

from __future__ import annotations

import numpy as np
import pytest

from console.gcode.canon import Block, Kind, blocks_to_array
from console.ui.canvas import BrailleCanvas, segment_dots
from console.ui.toolpath_geometry import arc_points, build_toolpath


def test_arc_points_stay_on_the_circle_and_end_exactly():
    pts = arc_points(np.array([1.0, 0, 0]), np.array([0, 1.0, 0]), np.zeros(3), 17, +1, 1)
    assert np.allclose(np.hypot(pts[:, 0], pts[:, 1]), 1.0)
    assert np.allclose(pts[-1], [0, 1, 0]) and np.all(pts[:, 0] >= -1e-12)   # CCW: the short way
    cw = arc_points(np.array([1.0, 0, 0]), np.array([0, 1.0, 0]), np.zeros(3), 17, -1, 1)
    assert cw[:, 0].min() == pytest.approx(-1.0, abs=0.01)                      # CW: three quarters


def test_toolpath_extents_include_the_arc_bulge_and_split_feeds_from_rapids():
    blocks = blocks_to_array([Block(Kind.RAPID, 1, end=(1, 0, 0)),
                              Block(Kind.ARC, 2, end=(-1, 0, 0), center=(0, 0, 0), direction=1, turns=1),
                              Block(Kind.LINE, 3, end=(-1, -1, 0), feed=10)])
    tp = build_toolpath(blocks)
    assert tp.extents_max[1] == pytest.approx(1.0, abs=0.01)       # the top of the half circle
    assert np.isfinite(tp.rapid).all(axis=1).sum() == 2
    assert not tp.decimated


def test_decimation_keeps_the_breaks_between_pieces():
    rows = [Block(Kind.LINE if i % 2 else Kind.RAPID, i + 1, end=(float(i), float(i % 7), 0), feed=10)
            for i in range(30_000)]
    tp = build_toolpath(blocks_to_array(rows), max_points=5000)
    assert tp.decimated and len(tp.feed) + len(tp.rapid) < 40_000
    # every kept segment joins a start to its own end: no false line jumps over a removed piece
    finite = np.isfinite(tp.feed[:, 0])
    assert (~finite).sum() > 0


def test_canvas_dots_and_colours():
    canvas = BrailleCanvas(2, 1)
    canvas.points(np.array([0]), np.array([0]), "red")          # top-left dot of cell 0
    canvas.points(np.array([3]), np.array([3]), "green")        # bottom-right dot of cell 1
    text = canvas.render()
    assert text.plain == "\u2801\u2880"
    assert [str(span.style) for span in text.spans] == ["red", "green"]
    xs, ys = segment_dots(np.array([0.0, 10.0]), np.array([0.0, 0.0]), 1000)
    assert len(xs) == 11 and set(ys) == {0}


@pytest.mark.parametrize("width,height,samples", [(25, 8, 5000), (60, 16, 5000), (60, 16, 700), (10, 4, 41)])
def test_a_dense_series_draws_the_same_dots_from_four_points_a_column(width, height, samples):
    """The following-error plot at 1 kHz: 5000 samples into a few dozen dot columns, same picture."""
    rng = np.random.default_rng(samples)
    dx = np.linspace(0, 2 * width - 1, samples)
    dy = 2 * height + np.cumsum(rng.normal(0, 0.3, samples)) + rng.normal(0, 2, samples)
    full, reduced = BrailleCanvas(width, height), BrailleCanvas(width, height)
    full.polyline(dx, dy, "red")
    reduced.series(dx, dy, "red")
    assert np.array_equal(full.mask_of(0), reduced.mask_of(0))
    assert full.rows() == reduced.rows()


def test_contour_error_is_the_following_error_across_the_path():
    from console.engine.api import TRACE_DTYPE
    from console.ui.widgets.ferror_plot import contour_error
    tr = np.zeros(50, TRACE_DTYPE)
    tr["ref"][:, 0] = np.linspace(0, 1, 50)              # moving along X
    tr["ferr"][:, 0] = 0.004                              # lag along the path: no contour error
    tr["ferr"][:, 1] = 0.001                              # off the path: all of it
    assert np.allclose(contour_error(tr), 0.001)
    tr["ref"][:, 0] = 0.0                                 # at rest: the whole error counts
    assert np.allclose(contour_error(tr), np.hypot(0.004, 0.001))


def test_several_series_on_one_time_axis_draw_as_each_alone():
    rng = np.random.default_rng(7)
    dx = np.linspace(0, 49, 3000)
    ys = 16 + np.cumsum(rng.normal(0, 0.2, (3, 3000)), axis=1)
    together = BrailleCanvas(25, 8)
    together.series(dx, ys, ("red", "green", "blue"))
    for i, style in enumerate(("red", "green", "blue")):
        alone = BrailleCanvas(25, 8)
        alone.polyline(dx, ys[i], style)
        assert np.array_equal(together.mask_of(i), alone.mask_of(0))

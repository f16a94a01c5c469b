"""Path geometry of canonical blocks, vectorised: per-move bounding boxes (arcs by their true extent), lengths."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from console.gcode.arcs import PLANE_AXES
from console.gcode.canon import Kind

TWO_PI = 2.0 * np.pi


@dataclass
class Geometry:
    lo: np.ndarray          # (n, 3) per motion block: lowest point of the move (start included)
    hi: np.ndarray          # (n, 3)
    length: np.ndarray      # (n,) path length of each move, machine units
    kind: np.ndarray        # (n,) Kind of each move
    line: np.ndarray        # (n,) source line


def geometry(blocks: np.ndarray, start=(0.0, 0.0, 0.0)) -> Geometry:
    kind = blocks["kind"]
    idx = np.flatnonzero(kind <= Kind.ARC)          # RAPID, LINE, ARC are 0, 1, 2
    n = len(idx)
    end = blocks["end"][idx]
    move_kind = kind[idx]
    begin = np.empty_like(end)
    begin[:1] = np.asarray(start, dtype=np.float64)
    begin[1:] = end[:-1]
    lo = np.minimum(begin, end)
    hi = np.maximum(begin, end)
    d = end - begin
    dx, dy, dz = d[:, 0], d[:, 1], d[:, 2]
    length = np.sqrt(dx * dx + dy * dy + dz * dz)   # np.linalg.norm(d, axis=1)'s operations, a third of its time
    arc_rows = np.flatnonzero(move_kind == Kind.ARC)
    if len(arc_rows):
        rows = idx[arc_rows]            # field by field: indexing the whole records copies every field
        plane = blocks["plane"][rows]
        for plane10, axes in PLANE_AXES.items():
            in_plane = plane == plane10 // 10         # records store 17/18/19
            if in_plane.any():
                sel = arc_rows[in_plane]
                arcs = {name: blocks[name][rows[in_plane]] for name in ("center", "direction", "turns")}
                _arcs(arcs, begin[sel], end[sel], sel, axes, lo, hi, length)
    return Geometry(lo, hi, length, move_kind, blocks["line"][idx])


def _arcs(arcs, begin, end, sel, axes, lo, hi, length) -> None:
    """Widen each arc's box to the quadrant points (0, 90, 180, 270 degrees) its sweep passes."""
    i1, i2, k = axes
    c1, c2 = arcs["center"][:, i1], arcs["center"][:, i2]
    s1, s2 = begin[:, i1] - c1, begin[:, i2] - c2
    e1, e2 = end[:, i1] - c1, end[:, i2] - c2
    radius = np.hypot(s1, s2)
    a0, a1 = np.arctan2(s2, s1), np.arctan2(e2, e1)
    cw = arcs["direction"] < 0
    sweep = np.mod(np.where(cw, a0 - a1, a1 - a0), TWO_PI)
    sweep = np.where(sweep <= 1e-12, TWO_PI, sweep)
    turns = np.maximum(arcs["turns"], 1)
    total = sweep + TWO_PI * (turns - 1)
    # seen counter-clockwise, the arc runs from `first` through `total` radians
    first = np.where(cw, a1, a0)
    delta = np.mod(-first, TWO_PI)              # from `first` ccw to the 0-degree point
    whole = (turns > 1) | (sweep >= TWO_PI)
    for q, (axis, sign, centre) in enumerate(((i1, 1.0, c1), (i2, 1.0, c2), (i1, -1.0, c1), (i2, -1.0, c2))):
        d = delta + q * (np.pi / 2.0)
        d = np.where(d >= TWO_PI, d - TWO_PI, d)
        crossed = (d <= total) | whole
        extreme = centre + sign * radius
        if sign > 0:
            hi[sel, axis] = np.where(crossed, np.maximum(hi[sel, axis], extreme), hi[sel, axis])
        else:
            lo[sel, axis] = np.where(crossed, np.minimum(lo[sel, axis], extreme), lo[sel, axis])
    rise = end[:, k] - begin[:, k]
    length[sel] = np.hypot(radius * total, rise)

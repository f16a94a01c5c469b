"""G5.2 ... G5.3 NURBS in the XY plane, as LinuxCNC reads them, written out as short straight feeds.

LinuxCNC (its preview's curve matched to 1e-14, and rs274's errors, probed): the first control point is where the
tool stands; a G5.2 line with X and Y adds a point (weight P) after it, one without gives the standing point its
weight P (default 1); every later line gives X, Y and P > 0; L is the order (default 3); the knots are clamped
and uniform (0 x L, 1, 2, ..., n - L + 1 x L), the curve rational. G5.3 draws it and leaves no motion mode.
Stricter than rs274, which silently drops an unclosed curve when another motion code or M2 comes: that is E070.
"""

from __future__ import annotations

import math

import numpy as np

from console.gcode.canon import Kind
from console.gcode.errors import BlockError
from console.gcode.records import rec as _rec

OPEN, CLOSE = 52, 53                     # G5.2, G5.3 (x10)
DEFAULT_ORDER = 3
CHORD_TOL_INCH = 0.0005                  # largest distance of a written segment from the curve
MAX_SEGMENTS_PER_SPAN = 4096


def guard(st, block) -> None:
    """While a curve is open, only G5.2 points and G5.3 may come (no other motion code, no end)."""
    if st.nurbs is None:
        return
    code = block.gcode(1)
    if code is not None and code not in (OPEN, CLOSE):
        raise BlockError("E070", block.g[1][1], "a motion code inside G5.2 ... G5.3: close the NURBS with G5.3 "
                                                "first (rs274 would drop the curve without a word)")
    if code == OPEN:
        raise BlockError("E070", block.g[1][1], "G5.2 inside an open G5.2 ... G5.3: close the first with G5.3")
    if 4 in block.m and block.m[4][0] in (2, 30):
        raise BlockError("E070", block.m[4][1], "the program ends inside G5.2 ... G5.3: the curve is never closed")


def step(interp, st, block, motion: int, sc: float, line: int, out: list) -> bool:
    """One block in NURBS mode: open, add a point, or close and draw. True when it drew."""
    if block.gcode(1) == CLOSE:
        return _close(interp, st, block, line, out)
    if st.nurbs is None and block.gcode(1) != OPEN:
        return False
    _check_words(interp, st, block)
    w = block.w
    if block.gcode(1) == OPEN:
        order = w["L"].value if "L" in w else DEFAULT_ORDER
        if order != int(order) or order < 2:
            raise BlockError("E070", w["L"].col, f"G5.2 L is the curve's order, a whole number from 2 (L{order:g})")
        weight = _weight(block, required="X" in w or "Y" in w)
        first = (st.pos[0], st.pos[1], 1.0 if "X" in w else weight)
        st.nurbs = (int(order), (first,))
        if "X" not in w:
            return False
    elif "X" not in w and "Y" not in w:
        return False                      # F, S ... alone: no control point
    end = interp.target(st, block, sc)
    order, points = st.nurbs
    st.nurbs = (order, points + ((end[0], end[1], _weight(block, required=True)),))
    return False


def _check_words(interp, st, block) -> None:
    w = block.w
    col = block.g[1][1] if 1 in block.g else block.first_col
    if st.plane != 170:
        raise BlockError("E070", col, "G5.2 NURBS lie in the XY plane (G17), as LinuxCNC")
    if not st.absolute or block.gcode(3) == 910:
        raise BlockError("E070", col, "G5.2 control points in G91 are not supported here: G90 first")
    if st.comp is not None:
        raise BlockError("E066", col, "G5.2 with cutter radius compensation on: G40 first")
    if "Z" in w:
        raise BlockError("E070", w["Z"].col, "Z in a G5.2 control point: the curve lies in XY at the current Z")
    if ("X" in w) != ("Y" in w):
        raise BlockError("E070", (w.get("X") or w.get("Y")).col, "a NURBS control point needs both X and Y "
                                                                "(as LinuxCNC)")


def _weight(block, required: bool) -> float:
    p = block.w.get("P")
    if p is None:
        if required:
            raise BlockError("E070", block.first_col, "a NURBS control point needs its weight P (more than 0)")
        return 1.0
    if p.value <= 0:
        raise BlockError("E070", p.col, f"a NURBS weight P must be more than 0 (P{p.value:g})")
    return p.value


def _close(interp, st, block, line: int, out: list) -> bool:
    col = block.g[1][1]
    if st.nurbs is None:
        raise BlockError("E070", col, "G5.3 with no G5.2 curve open")
    order, points = st.nurbs
    if len(points) < order:
        raise BlockError("E070", col, f"{len(points)} control points for a curve of order L={order}: it needs at "
                                      "least as many points as its order (as LinuxCNC)")
    interp.need_feed(st, block, 10)
    if st.feed_mode == 930:
        raise BlockError("E070", col, "G5.2 curves in inverse time (G93) are not supported here: G94 first")
    tol = CHORD_TOL_INCH * (25.4 if interp.machine_metric else 1.0)
    xy = polyline(np.array(points), order, tol)
    z = st.pos[2]
    for x, y in xy[1:]:
        out.append(_rec(Kind.LINE, st, line, end=(float(x), float(y), z), feed=st.feed_per_min))
    st.pos = (float(xy[-1][0]), float(xy[-1][1]), z)
    st.nurbs = None
    st.motion = 800                       # LinuxCNC: after G5.3 axis words need a motion code again
    return True


def knots(n: int, order: int) -> np.ndarray:
    return np.array([0.0] * order + list(range(1, n - order + 1)) + [float(n - order + 1)] * order)


def curve_points(points: np.ndarray, order: int, u: np.ndarray) -> np.ndarray:
    """The rational B-spline at parameters u (knot units, 0 .. n - order + 1): Cox-de Boor, all u at once."""
    n = len(points)
    t = knots(n, order)
    top = t[-1]
    basis = np.zeros((len(u), len(t) - 1))
    for i in range(len(t) - 1):
        inside = (t[i] <= u) & (u < t[i + 1])
        if t[i + 1] == top and t[i] < top:
            inside |= u == top
        basis[:, i] = inside
    for k in range(2, order + 1):
        nxt = np.zeros((len(u), len(t) - k))
        for i in range(len(t) - k):
            left = t[i + k - 1] - t[i]
            right = t[i + k] - t[i + 1]
            a = (u - t[i]) / left * basis[:, i] if left else 0.0
            b = (t[i + k] - u) / right * basis[:, i + 1] if right else 0.0
            nxt[:, i] = a + b
        basis = nxt
    weighted = basis[:, :n] * points[:, 2]
    return (weighted @ points[:, :2]) / weighted.sum(axis=1)[:, None]


def polyline(points: np.ndarray, order: int, tol: float) -> np.ndarray:
    """Points on the curve, evenly in u, dense enough that every chord is within tol of the curve."""
    spans = len(points) - order + 1
    per_span = 8
    while True:
        u = np.linspace(0.0, spans, spans * per_span + 1)
        xy = curve_points(points, order, u)
        mid = curve_points(points, order, (u[:-1] + u[1:]) / 2.0)
        chord_mid = (xy[:-1] + xy[1:]) / 2.0
        if per_span >= MAX_SEGMENTS_PER_SPAN or math.sqrt(float(((mid - chord_mid) ** 2).sum(axis=1).max())) <= tol:
            return xy
        per_span *= 2

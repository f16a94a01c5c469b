"""G5 cubic and G5.1 quadratic splines in the XY plane: LinuxCNC turns them into Bezier NURBS, and so do we.

G5 X Y [I J] P Q: I J is the first control point's offset from the start, P Q the second's from the end; with I J
left out the first control point mirrors the previous G5's second one about the start (only straight after a G5).
G5.1 X Y I J: one control point at I J from the start. Written out as short feeds by console/gcode/nurbs.py's
sampler; the curve was matched to LinuxCNC's preview module (tests/gcode/golden/splines_g5_g5_1).
"""

from __future__ import annotations

import numpy as np

from console.gcode.canon import Kind
from console.gcode.errors import BlockError
from console.gcode.nurbs import CHORD_TOL_INCH, polyline
from console.gcode.records import rec as _rec
from console.gcode.state import rotate_xy

CUBIC, QUADRATIC = 50, 51


def move(interp, st, block, motion: int, sc: float, line: int, out: list) -> None:
    w = block.w
    col = block.motion_col()
    name = "G5" if motion == CUBIC else "G5.1"
    if st.plane != 170:
        raise BlockError("E071", col, f"{name} splines lie in the XY plane (G17), as LinuxCNC")
    if st.comp is not None:
        raise BlockError("E066", col, f"{name} with cutter radius compensation on: G40 first")
    if "Z" in w:
        raise BlockError("E071", w["Z"].col, f"Z in a {name} spline: it lies in XY at the current Z")
    interp.need_feed(st, block, 10)
    if st.feed_mode == 930:
        raise BlockError("E071", col, f"{name} in inverse time (G93) is not supported here: G94 first")
    start = st.pos
    end = interp.target(st, block, sc)
    rotation = st.rotation_deg()

    def offset(a: str, b: str) -> tuple[float, float]:
        return rotate_xy(w[a].value * sc, w[b].value * sc, rotation)

    if motion == QUADRATIC:
        if "I" not in w or "J" not in w:
            raise BlockError("E071", col, "G5.1 needs I and J: the control point's offset from the start")
        ox, oy = offset("I", "J")
        points = [start[:2], (start[0] + ox, start[1] + oy), end[:2]]
        st.spline_c2 = None
    else:
        if "P" not in w or "Q" not in w:
            raise BlockError("E071", col, "G5 needs P and Q: the second control point's offset from the end")
        if ("I" in w) != ("J" in w):
            raise BlockError("E071", col, "G5 needs both I and J, or neither (after a G5: mirror its last point)")
        if "I" in w:
            ox, oy = offset("I", "J")
            c1 = (start[0] + ox, start[1] + oy)
        elif st.spline_c2 is not None:
            c1 = (2 * start[0] - st.spline_c2[0], 2 * start[1] - st.spline_c2[1])
        else:
            raise BlockError("E071", col, "G5 without I and J must follow another G5 (it mirrors that one's last "
                                          "control point)")
        px, py = offset("P", "Q")
        c2 = (end[0] + px, end[1] + py)
        points = [start[:2], c1, c2, end[:2]]
        st.spline_c2 = c2
    tol = CHORD_TOL_INCH * (25.4 if interp.machine_metric else 1.0)
    xy = polyline(np.array([(x, y, 1.0) for x, y in points]), len(points), tol)
    xy[-1] = end[:2]
    for x, y in xy[1:]:
        out.append(_rec(Kind.LINE, st, line, end=(float(x), float(y), start[2]), feed=st.feed_per_min))
    st.pos = (end[0], end[1], start[2])

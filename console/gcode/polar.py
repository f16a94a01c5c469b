"""Polar coordinates (@ distance, ^ angle in degrees): a block's X and Y as LinuxCNC reads them, about the origin."""

from __future__ import annotations

import math
from dataclasses import replace

from console.gcode import cutter_comp
from console.gcode.errors import BlockError
from console.gcode.lexer import Word


def resolve(interp, st, block, sc: float):
    """The block with @/^ turned into X/Y words (program units), or the block itself when it has none.

    G90: the point at distance @ and angle ^ from the program origin; a missing one keeps the current point's.
    G91: @ and ^ are added to the current point's own distance and angle (rs274, probed), then written as steps.
    """
    w = block.w
    given = [w[k] for k in ("@", "^") if k in w]
    if not given:
        return block
    col = given[0].col
    if interp.dialect == "rs274d":
        raise BlockError("E012", col, "polar coordinates (@, ^) are LinuxCNC (ngc) words, not rs274d")
    for letter in ("X", "Y"):
        if letter in w:
            raise BlockError("E068", w[letter].col, f"{letter} with polar coordinates (@, ^) in one block: "
                                                    "give either X/Y or @/^ (as LinuxCNC)")
    if st.diameter_mode:
        raise BlockError("E068", col, "polar coordinates (@, ^) in G7 diameter mode: G8 first")
    absolute = block.gcode(3) == 900 if block.gcode(3) is not None else st.absolute   # G90/G91 of this block
    here = st.to_program(cutter_comp.base(st))
    cx, cy = here[0] / sc, here[1] / sc
    r0, a0 = math.hypot(cx, cy), math.degrees(math.atan2(cy, cx))
    dist = w["@"].value if "@" in w else None
    angle = w["^"].value if "^" in w else None
    if absolute:
        r, a = (r0 if dist is None else dist), (a0 if angle is None else angle)
    else:
        r, a = r0 + (dist or 0.0), a0 + (angle or 0.0)
    x, y = r * math.cos(math.radians(a)), r * math.sin(math.radians(a))
    if not absolute:
        x, y = x - cx, y - cy
    words = {k: v for k, v in w.items() if k not in ("@", "^")}
    words["X"], words["Y"] = Word("X", x, col), Word("Y", y, col)
    return replace(block, w=words)

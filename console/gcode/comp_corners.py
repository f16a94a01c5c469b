"""Where the offset paths of two moves meet at a concave corner under cutter compensation (after LinuxCNC).

Each solver takes the move that waits in the queue (`prev`, a records.rec tuple) and the next one, and
returns the point where the tool, offset by r on `side`, leaves the one for the other; a corner the tool
cannot fit in without gouging is a BlockError on the block's column.
"""

from __future__ import annotations

import math

from console.gcode.errors import BlockError
from console.gcode.records import CENTER as _CENTER, DIRECTION as _DIR, END as _END

LEFT, RIGHT = 1, 2
HALF_PI = math.pi / 2


def turns_inside(side: int, turn: int) -> bool:
    """The tool is on the inside of an arc turning this way (G41 left of a ccw arc, G42 right of a cw one)."""
    return (side == LEFT and turn > 0) or (side == RIGHT and turn < 0)


def arc_to_line(prev, side, r, opx, opy, px, py, col) -> tuple:
    """Where the offset arc that waits meets the offset line (LinuxCNC's arc -> line concave case)."""
    c1, c2 = prev[_CENTER][0], prev[_CENTER][1]
    e1, e2 = prev[_END][0], prev[_END][1]
    turn = prev[_DIR]
    oldrad = math.hypot(c2 - e2, c1 - e1)
    base_dir = math.atan2(py - opy, px - opx)
    theta = base_dir + HALF_PI if turn > 0 else base_dir - HALF_PI
    phi = math.atan2(c2 - opy, c1 - opx)
    within = turns_inside(side, turn)
    uncomp = oldrad + r if within else oldrad - r
    d = uncomp * math.cos(theta - phi)
    lval = (d - r if within else d + r) / oldrad
    if not -1.0 <= lval <= 1.0:
        raise BlockError("E065", col, "arc to straight motion makes a corner the compensated tool cannot fit "
                                      "in without gouging")
    sign = 1.0 if (turn > 0) != within else -1.0
    angle = sign * math.acos(lval) + theta + math.pi
    return c1 + oldrad * math.cos(angle), c2 + oldrad * math.sin(angle)


def line_to_arc(beta, theta, arc_radius, r, inside, turn, ccx, ccy, col) -> tuple:
    """Where the offset line that waits meets the offset arc (the line -> arc concave case)."""
    cyv = arc_radius * math.sin(beta - HALF_PI)
    if inside:
        dist = arc_radius - r
        lval = (cyv + r) / dist
    else:
        dist = arc_radius + r
        lval = (cyv - r) / dist
    if not -1.0 <= lval <= 1.0:
        raise BlockError("E065", col, "arc move in a concave corner cannot be reached by the tool without gouging")
    if inside:
        angle = theta + math.asin(lval) if turn > 0 else theta - math.asin(lval)
    else:
        angle = theta + math.pi - math.asin(lval) if turn > 0 else theta + math.pi + math.asin(lval)
    return ccx + dist * math.cos(angle), ccy + dist * math.sin(angle)


def arc_to_arc(prev, side, r, arc_radius, inside, turn, ccx, ccy, col) -> tuple:
    """Where the offset arc that waits meets the next offset arc (the arc -> arc concave case)."""
    p1, p2 = prev[_CENTER][0], prev[_CENTER][1]
    oldrad = math.hypot(p2 - prev[_END][1], p1 - prev[_END][0])
    newrad = arc_radius - r if inside else arc_radius + r
    arc_cc = math.hypot(p2 - ccy, p1 - ccx)
    if oldrad == 0 or arc_cc == 0:
        raise BlockError("E065", col, "arc to arc motion is invalid because the arcs have the same centre")
    a = (oldrad ** 2 + arc_cc ** 2 - newrad ** 2) / (2 * oldrad * arc_cc)
    if not -1.0 <= a <= 1.0:
        raise BlockError("E065", col, "arc to arc motion makes a corner the compensated tool cannot fit in "
                                      "without gouging")
    pullback = math.acos(a)
    cc_dir = math.atan2(ccy - p2, ccx - p1)
    if turns_inside(side, prev[_DIR]):
        direction = cc_dir + pullback if turn > 0 else cc_dir - pullback
    else:
        direction = cc_dir - pullback if turn > 0 else cc_dir + pullback
    return p1 + oldrad * math.cos(direction), p2 + oldrad * math.sin(direction)

"""Cutter radius compensation G40/G41/G42/G41.1/G42.1 in the XY plane, following LinuxCNC's rules.

The tool path is offset by the tool radius to the left (G41) or right (G42) of the programmed path. As in
LinuxCNC, the move just made waits in a queue until the next one shows the corner: a convex corner gets an
arc around the programmed corner point, a concave one moves the waiting move's end point back to where the
two offset paths meet. If that would make a waiting move run backwards (the corner is tighter than the
tool), the program is refused: the tool would gouge. The first move after G41/G42 is LinuxCNC's entry move
(tangent from the start point to the tool circle at the programmed end); the move after G40 goes straight
from the compensated point to the programmed one and may not be an arc.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from console.gcode.canon import Kind
from console.gcode.comp_corners import HALF_PI, LEFT, RIGHT, arc_to_arc, arc_to_line, line_to_arc, turns_inside
from console.gcode.errors import BlockError
from console.gcode.records import CENTER as _CENTER, DIRECTION as _DIR, END as _END, KIND as _KIND, TURNS as _TURNS
from console.gcode.records import rec as _rec

SMALL = 0.05                  # LinuxCNC TOLERANCE_CONCAVE_CORNER, radians
TOLERANCE_EQUAL = 0.0001


@dataclass(frozen=True)
class Comp:
    """Compensation in effect. Immutable: a failing block leaves the committed one untouched."""

    side: int                                   # LEFT (G41) or RIGHT (G42)
    radius: float                               # machine units
    first: bool = True                          # the next move is the entry move
    prog: tuple = (0.0, 0.0, 0.0)               # programmed (uncompensated) point, machine coordinates
    queue: tuple = ()                           # (record, (dx, dy) | None, programmed sweep | None)
    endpoint: tuple | None = None               # XY start of the queued move(s)
    sweep_tol: float = 0.001                    # how much longer a moved arc may get (0.001 in / 0.0254 mm)


def base(st) -> tuple:
    """The point omitted axis words and G91 refer to: the programmed point while compensating."""
    if st.comp is not None:
        return st.comp.prog
    return st.comp_exit if st.comp_exit is not None else st.pos


def start(interp, st, block, code: int, sc: float) -> None:
    """G41/G42 (D: a tool of the table, default the one in the spindle) or G41.1/G42.1 (D: a diameter)."""
    col = block.g[7][1]
    if st.comp is not None:
        raise BlockError("E066", col, "cutter radius compensation is already on: G40 first (as LinuxCNC)")
    if st.plane != 170:
        raise BlockError("E066", col, "cutter radius compensation works here only in the XY plane (G17)")
    d = block.w.get("D")
    if code in (411, 421):
        if d is None:
            raise BlockError("E066", col, f"G{code / 10:g} needs D: the tool diameter")
        diameter = d.value * sc
    else:
        from console.gcode.tool_words import find_tool
        if d is not None and (d.value != int(d.value) or d.value < 0):
            raise BlockError("E027", d.col, f"D must be a whole tool number (D{d.value:g})")
        number = st.tool_in_spindle if d is None or d.value == 0 else d.value
        diameter = find_tool(st, number, d.col if d else col, "D").diameter
    if diameter < 0:
        raise BlockError("E026", d.col if d else col, "a tool diameter cannot be negative")
    st.comp = Comp(LEFT if code in (410, 411) else RIGHT, diameter / 2.0, prog=base(st),
                   sweep_tol=0.0254 if interp.machine_metric else 0.001)
    st.comp_exit = None


def stop(st, out) -> None:
    """G40: the waiting moves go out as they are; the next move leaves from the compensated point."""
    comp = st.comp
    if comp is None:
        return
    _flush(comp.queue, out)
    st.comp = None
    st.comp_exit = comp.prog


def finish(st, out) -> None:
    """End of the program (or of an MDI line): nothing may stay in the queue."""
    if st.comp is not None and st.comp.queue:
        _flush(st.comp.queue, out)
        st.comp = replace(st.comp, queue=())


class QueueSink:
    """Where a block's records go: behind the waiting moves while compensation holds some, else straight out."""

    def __init__(self, st, out: list):
        self.st = st
        self.real = out

    def append(self, record) -> None:
        comp = self.st.comp
        if comp is not None and comp.queue:
            if record[_KIND] == Kind.END:
                _flush(comp.queue, self.real)
                self.st.comp = replace(comp, queue=())
                self.real.append(record)
                return
            self.st.comp = replace(comp, queue=comp.queue + ((record, None, None),))
        else:
            self.real.append(record)

    def extend(self, records) -> None:
        for r in records:
            self.append(r)


def _flush(queue, out) -> None:
    out.extend(item[0] for item in queue)


def _enqueue(st, record, direction=None, sweep=None) -> None:
    st.comp = replace(st.comp, queue=st.comp.queue + ((record, direction, sweep),))


def _dequeue(st, out) -> None:
    _flush(st.comp.queue, out)
    st.comp = replace(st.comp, queue=())


def _set_endpoint(st, x: float, y: float) -> None:
    st.comp = replace(st.comp, endpoint=(x, y))


def _move_endpoint_and_flush(st, x: float, y: float, col: int, out: list) -> None:
    """Every waiting move now ends at (x, y); one that would run backwards means the tool gouges."""
    comp = st.comp
    ep = comp.endpoint
    items = []
    for record, direction, sweep in comp.queue:
        kind = record[_KIND]
        if kind == Kind.ARC:
            if sweep and ep is not None:
                cx, cy = record[_CENTER][0], record[_CENTER][1]
                new = sweep_angle(ep[0], ep[1], cx, cy, record[_DIR] * record[_TURNS], x, y)
                if abs(new) > abs(sweep) + comp.sweep_tol:
                    raise BlockError("E065", col, "arc move in a concave corner cannot be reached by the tool "
                                                  "without gouging (the corner is tighter than the tool)")
        elif kind in (Kind.LINE, Kind.RAPID) and direction is not None and ep is not None:
            if direction[0] * (x - ep[0]) + direction[1] * (y - ep[1]) < 0:
                what = "straight feed" if kind == Kind.LINE else "straight traverse"
                raise BlockError("E065", col, f"{what} in a concave corner cannot be reached by the tool without "
                                              "gouging (the corner is tighter than the tool)")
        if kind in (Kind.LINE, Kind.RAPID, Kind.ARC):
            end = record[_END]
            record = record[:_END] + ((x, y, end[2]),) + record[_END + 1:]
        items.append((record, direction, sweep))
    _flush(items, out)
    st.comp = replace(comp, queue=(), endpoint=(x, y))


def sweep_angle(x1, y1, cx, cy, turn: int, x2, y2) -> float:
    """Signed angle swept from (x1, y1) to (x2, y2) about (cx, cy); turn > 0 ccw, |turn| - 1 extra turns."""
    if turn == 0:
        return 0.0
    a1 = math.atan2(y1 - cy, x1 - cx)
    a2 = math.atan2(y2 - cy, x2 - cx)
    if turn > 0:
        if a2 <= a1:
            a2 += 2 * math.pi
        return a2 - a1 + 2 * math.pi * (turn - 1)
    if a2 >= a1:
        a2 -= 2 * math.pi
    return a2 - a1 - 2 * math.pi * (-turn - 1)


def _front_motion(comp):
    for record, _, _ in comp.queue:
        if record[_KIND] in (Kind.LINE, Kind.RAPID, Kind.ARC):
            return record
    return None


def straight(interp, st, motion: int, end: tuple, feed: float, line: int, col: int, out: list) -> None:
    """A G0/G1 to the programmed `end` (machine coordinates) with compensation on."""
    comp = st.comp
    kind = Kind.RAPID if motion == 0 else Kind.LINE
    if comp.radius == 0.0:                       # a zero radius compensates nothing (as LinuxCNC)
        QueueSink(st, out).append(_rec(kind, st, line, end=end, feed=feed))
        st.pos = end
    elif comp.first:
        _entry(st, kind, end, feed, line, col)
    else:
        _corner_then_line(st, kind, end, feed, line, col, out)
    st.comp = replace(st.comp, prog=end)


def _entry(st, kind, end, feed, line, col) -> None:
    comp = st.comp
    cx, cy = st.pos[0], st.pos[1]
    px, py = end[0], end[1]
    if math.hypot(px - cx, py - cy) < comp.radius:          # equal is fine: rs274 accepts it (probed)
        raise BlockError("E064", col, "the entry move after G41/G42 must be at least the tool radius long "
                                      f"({comp.radius:.4f}): start farther from the part (as LinuxCNC)")
    alpha = math.atan2(py - cy, px - cx) + (HALF_PI if comp.side == LEFT else -HALF_PI)
    tool_end = (px + comp.radius * math.cos(alpha), py + comp.radius * math.sin(alpha), end[2])
    _set_endpoint(st, cx, cy)
    _enqueue(st, _rec(kind, st, line, end=tool_end, feed=feed), (math.cos(alpha), math.sin(alpha)))
    st.comp = replace(st.comp, first=False)
    st.pos = tool_end


def _corner_then_line(st, kind, end, feed, line, col, out) -> None:
    comp = st.comp
    r, side = comp.radius, comp.side
    cx, cy, cz = st.pos
    opx, opy = comp.prog[0], comp.prog[1]
    px, py, pz = end
    if px == opx and py == opy:                  # no XY motion: the tool keeps its XY point
        tool_end = (cx, cy, pz)
        _enqueue(st, _rec(kind, st, line, end=tool_end, feed=feed), (0.0, 0.0))
        st.pos = tool_end
        return
    theta = math.atan2(cy - opy, cx - opx)
    alpha = math.atan2(py - opy, px - opx)
    if side == LEFT:
        if theta < alpha:
            theta += 2 * math.pi
        beta, gamma = theta - alpha - HALF_PI, HALF_PI
    else:
        if alpha < theta:
            alpha += 2 * math.pi
        beta, gamma = alpha - theta - HALF_PI, -HALF_PI
    ex, ey = px + r * math.cos(alpha + gamma), py + r * math.sin(alpha + gamma)
    mx, my = opx + r * math.cos(alpha + gamma), opy + r * math.sin(alpha + gamma)
    front = _front_motion(comp)
    concave = beta < -SMALL or beta > math.pi + SMALL or (
        beta > math.pi - SMALL and front is not None and front[_KIND] == Kind.ARC
        and ((side == RIGHT and front[_DIR] > 0) or (side == LEFT and front[_DIR] < 0)))
    if not concave and beta > SMALL:             # convex: an arc around the programmed corner
        _move_endpoint_and_flush(st, cx, cy, col, out)
        if kind == Kind.LINE:
            arc = _rec(Kind.ARC, st, line, end=(mx, my, cz), center=(opx, opy, cz), feed=feed,
                       direction=-1 if side == LEFT else 1, turns=1)
        else:                                    # no arc traverse: a rapid parallel to the programmed one
            arc = _rec(Kind.RAPID, st, line, end=(mx, my, cz), feed=feed)
        out.append(arc)
        _set_endpoint(st, mx, my)
    elif concave:
        if front is None or front[_KIND] != Kind.ARC:
            half = (beta + math.pi) / 2.0
            if half == 0.0:
                raise BlockError("E065", col, "a zero-degree inside corner cannot be cut with compensation")
            retreat = r / math.tan(half)
            mx, my = cx + retreat * math.cos(theta + gamma), cy + retreat * math.sin(theta + gamma)
        else:
            mx, my = arc_to_line(front, side, r, opx, opy, px, py, col)
        _move_endpoint_and_flush(st, mx, my, col, out)
    else:                                        # straight on (or tangent arc -> line)
        _dequeue(st, out)
        _set_endpoint(st, cx, cy)
    tool_end = (ex, ey, pz)
    _enqueue(st, _rec(kind, st, line, end=tool_end, feed=feed), (px - opx, py - opy))
    st.pos = tool_end


def arc(interp, st, end, centre, cw: bool, turns: int, feed: float, line: int, col: int, out: list) -> None:
    """A G2/G3 with compensation on: `end` and `centre` as programmed (machine coordinates)."""
    comp = st.comp
    if comp.radius == 0.0:
        QueueSink(st, out).append(_rec(Kind.ARC, st, line, end=end, center=tuple(centre), feed=feed,
                                       direction=-1 if cw else 1, turns=turns))
        st.comp = replace(st.comp, prog=end)
        st.pos = end
        return
    if comp.first:
        return _entry_arc(st, end, centre, cw, turns, feed, line, col)
    r, side = comp.radius, comp.side
    cx, cy, cz = st.pos
    opx, opy = comp.prog[0], comp.prog[1]
    ex, ey = end[0], end[1]
    ccx, ccy = centre[0], centre[1]
    turn = -turns if cw else turns
    arc_radius = math.hypot(ccx - ex, ccy - ey)
    theta = math.atan2(cy - opy, cx - opx)
    theta = theta - HALF_PI if side == LEFT else theta + HALF_PI
    delta = math.atan2(ccy - opy, ccx - opx)
    alpha = delta + HALF_PI if cw else delta - HALF_PI
    beta = theta - alpha if side == LEFT else alpha - theta
    if beta > 1.5 * math.pi:
        beta -= 2 * math.pi
    elif beta < -HALF_PI:
        beta += 2 * math.pi
    inside = turns_inside(side, turn)
    if inside:
        gamma = math.atan2(ccy - ey, ccx - ex)
        if arc_radius <= r:
            raise BlockError("E065", col, f"the tool radius {r:.4f} is not less than the arc radius "
                                          f"{arc_radius:.4f}: the tool cannot cut inside this arc")
    else:
        gamma = math.atan2(ey - ccy, ex - ccx)
        delta += math.pi
    new_end = (ex + r * math.cos(gamma), ey + r * math.sin(gamma), end[2])
    sweep = sweep_angle(opx, opy, ccx, ccy, turn, ex, ey)
    main = _rec(Kind.ARC, st, line, end=new_end, center=(ccx, ccy, cz), feed=feed,
                direction=-1 if cw else 1, turns=turns)
    front = _front_motion(comp)
    if beta < -SMALL or beta > math.pi + SMALL or (abs(beta - math.pi) < SMALL and not inside):
        if front is None or front[_KIND] != Kind.ARC:
            mx, my = line_to_arc(beta, theta, arc_radius, r, inside, turn, ccx, ccy, col)
        else:
            mx, my = arc_to_arc(front, side, r, arc_radius, inside, turn, ccx, ccy, col)
        _move_endpoint_and_flush(st, mx, my, col, out)
    elif beta > SMALL:                           # convex: an arc around the corner first
        mx, my = opx + r * math.cos(delta), opy + r * math.sin(delta)
        _dequeue(st, out)
        out.append(_rec(Kind.ARC, st, line, end=(mx, my, cz), center=(opx, opy, cz), feed=feed,
                        direction=-1 if side == LEFT else 1, turns=1))
        _set_endpoint(st, mx, my)
    else:
        _dequeue(st, out)
        _set_endpoint(st, cx, cy)
    _enqueue(st, main, None, sweep)
    st.comp = replace(st.comp, prog=end)
    st.pos = new_end


def _entry_arc(st, end, centre, cw: bool, turns: int, feed: float, line: int, col: int) -> None:
    """LinuxCNC's arc entry: an arc from the tool's point, tangent to the tool at the programmed end."""
    comp = st.comp
    r, side = comp.radius, comp.side
    cx, cy, cz = st.pos
    ex, ey = end[0], end[1]
    if math.hypot(ex - cx, ey - cy) <= r:   # rs274 takes equal too, but makes a degenerate full circle of it
        raise BlockError("E064", col, "the entry arc after G41/G42 must end farther than the tool radius "
                                      f"({r:.4f}) from its start (as LinuxCNC)")
    turn = -turns if cw else turns
    ccx, ccy = centre[0], centre[1]
    if turns_inside(side, turn):
        if math.hypot(ccx - cx, ccy - cy) <= r:
            raise BlockError("E065", col, "the tool radius is not less than the arc radius: the tool cannot "
                                          "cut inside this arc")
        gamma = math.atan2(ccy - ey, ccx - ex)
    else:
        gamma = math.atan2(ey - ccy, ex - ccx)
    ex, ey = ex + r * math.cos(gamma), ey + r * math.sin(gamma)
    half = math.hypot(cy - ey, cx - ex) / 2.0
    ab = math.atan2(ccy - ey, ccx - ex)
    a_ang = math.atan2(cy - ey, cx - ex) - ab
    if abs(math.cos(a_ang)) < TOLERANCE_EQUAL:
        raise BlockError("E065", col, "the tool radius is not less than the arc radius with compensation")
    c_len = half / math.cos(a_ang)
    ncx, ncy = ex + c_len * math.cos(ab), ey + c_len * math.sin(ab)
    new_end = (ex, ey, end[2])
    _set_endpoint(st, cx, cy)
    _enqueue(st, _rec(Kind.ARC, st, line, end=new_end, center=(ncx, ncy, cz), feed=feed,
                      direction=-1 if cw else 1, turns=turns), None, sweep_angle(cx, cy, ncx, ncy, turn, ex, ey))
    st.comp = replace(st.comp, first=False, prog=end)
    st.pos = new_end

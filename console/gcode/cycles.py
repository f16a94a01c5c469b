"""Canned cycles G73, G81, G82, G83, G85, G89 (XY plane, G98/G99, L repeats) expanded into canonical moves."""

from __future__ import annotations

from console.gcode.canon import Kind
from console.gcode.errors import BlockError
from console.gcode.state import axis_scale, rotate_xy
from console.gcode.records import rec as _rec

PECK_CLEARANCE_INCH = 0.010     # LinuxCNC G83_RAPID_DELTA: rapid back down to this far above the last peck
CHIP_BREAK_INCH = 0.010         # LinuxCNC G73_RAPID_DELTA: G73 backs off this far between pecks
MAX_REPEATS = 10000
MAX_PECKS = 10000


def run_cycle(interp, st, block, motion: int, sc: float, line: int, out: list, first: bool = False) -> None:
    """Expand one canned-cycle block at the programmed X/Y (LinuxCNC convert_cycle_xy's order of moves).

    first: the block starts this cycle (the motion mode was another one), so R and Z must be given again.
    """
    w = block.w
    col = block.motion_col()
    if st.plane != 170:
        raise BlockError("E032", col, "canned cycles work only in the XY plane: select G17 first")
    if st.comp is not None:
        raise BlockError("E066", col, "canned cycle with cutter radius compensation on: G40 first (as LinuxCNC)")
    if first:
        for letter, what in (("R", "the R plane"), ("Z", "the bottom Z")):
            if letter not in w:
                raise BlockError("E031", col, f"the first block of a canned cycle (after G80 or another motion "
                                              f"mode) must give {letter}: {what} (as LinuxCNC)")
    _sticky(st, block, motion, sc, col)
    repeats = int(w["L"].value) if "L" in w else 1
    if repeats > MAX_REPEATS:
        raise BlockError("E026", w["L"].col, f"L{repeats} repeats is more than {MAX_REPEATS}")
    interp.need_feed(st, block, motion)
    if st.feed_mode == 930:
        raise BlockError("E031", col, "canned cycles cannot run in inverse time (G93), as LinuxCNC: G94 first")
    off = st.offset()
    x, y, current = st.pos
    if st.cycle_il is None:              # LinuxCNC's initial level: where this run of cycle blocks began
        st.cycle_il = current
    old_z = st.cycle_il
    if st.absolute:
        r = st.cycle_r + off[2]
        bottom = st.cycle_z + off[2]
    else:
        r = old_z + st.cycle_r
        bottom = r + st.cycle_z
    if bottom > r:
        raise BlockError("E031", block.col_of("Z", col), "canned cycle: the bottom Z is above the R plane")
    rapid = interp.rapid_feed(st)
    feed = st.feed_per_min

    def move(kind, end):
        out.append(_rec(kind, st, line, end=end, feed=rapid if kind == Kind.RAPID else feed))

    if old_z < r:
        move(Kind.RAPID, (x, y, r))
        old_z = current = r
    clear = r if st.retract_r else old_z
    for k in range(repeats):
        x, y = _hole_xy(st, block, sc, off, x, y)
        # LinuxCNC's CYCLE_MACRO: the first hole is reached at the current height when that is above R,
        # every other one at the clear height; then down to R
        level = current if k == 0 and current > r else clear
        move(Kind.RAPID, (x, y, level))
        if level > r:
            move(Kind.RAPID, (x, y, r))
        if motion in (730, 830):
            _pecks(interp, st, motion, x, y, r, bottom, move, col)
        move(Kind.LINE, (x, y, bottom))
        if motion in (820, 890) and st.cycle_p > 0:
            out.append(_rec(Kind.DWELL, st, line, end=(x, y, bottom), p=st.cycle_p))
        if motion == 850:
            move(Kind.LINE, (x, y, r))              # bore out at the feed, then the usual rapid
        if motion == 890:
            move(Kind.LINE, (x, y, clear))          # G89 feeds all the way out
        else:
            move(Kind.RAPID, (x, y, clear))
    st.pos = (x, y, clear)


def _sticky(st, block, motion: int, sc: float, col: int) -> None:
    """R, Z, P, Q stay in effect while the cycle repeats on later blocks."""
    w = block.w
    if "R" in w:
        st.cycle_r = w["R"].value * sc
    elif st.cycle_r is None:
        raise BlockError("E031", col, "canned cycle needs an R word: the height to feed from and retract to")
    if "Z" in w:
        st.cycle_z = w["Z"].value * sc
    elif st.cycle_z is None:
        raise BlockError("E031", col, "canned cycle needs a Z word: the bottom of the hole")
    if "P" in w:
        st.cycle_p = w["P"].value
    if motion in (730, 830):
        name = "G73" if motion == 730 else "G83"
        if "Q" in w:
            if w["Q"].value <= 0:
                raise BlockError("E031", w["Q"].col, f"{name} peck depth Q must be more than zero")
            st.cycle_q = w["Q"].value * sc
        elif st.cycle_q is None:
            raise BlockError("E031", col, f"{name} needs a Q word: the depth of each peck")


def _hole_xy(st, block, sc: float, off, x: float, y: float) -> tuple[float, float]:
    w = block.w
    sx = axis_scale(st, "X", sc)                 # G7: X is a diameter
    rotation = st.rotation_deg()
    if rotation:                                 # G10 L2 R: X and Y (and G91's steps) in the turned frame
        dx = w["X"].value * sx if "X" in w else None
        dy = w["Y"].value * sc if "Y" in w else None
        if st.absolute:
            px, py, pz = st.to_program((x, y, st.pos[2]))
            end = st.to_machine((px if dx is None else dx, py if dy is None else dy, pz))
            return end[0], end[1]
        ux, uy = rotate_xy(dx or 0.0, dy or 0.0, rotation)
        return x + ux, y + uy
    if st.absolute:
        hx = w["X"].value * sx + off[0] if "X" in w else x
        hy = w["Y"].value * sc + off[1] if "Y" in w else y
        return hx, hy
    return (x + w["X"].value * sx if "X" in w else x), (y + w["Y"].value * sc if "Y" in w else y)


def _pecks(interp, st, motion, x, y, r, bottom, move, col) -> None:
    """G83 retracts to R after each peck and comes back near the depth; G73 only backs off to break the chip."""
    q = st.cycle_q
    if (r - bottom) / q > MAX_PECKS:
        raise BlockError("E031", col, f"G{motion // 10} would need more than {MAX_PECKS} pecks: make Q larger")
    unit = 25.4 if interp.machine_metric else 1.0
    depth = r - q
    while depth > bottom:
        move(Kind.LINE, (x, y, depth))
        if motion == 830:
            move(Kind.RAPID, (x, y, r))
            move(Kind.RAPID, (x, y, depth + PECK_CLEARANCE_INCH * unit))
        else:
            move(Kind.RAPID, (x, y, depth + CHIP_BREAK_INCH * unit))
        depth -= q

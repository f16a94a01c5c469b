"""Coordinate systems and stored positions: G54-G59.3, G10 L2/L20, G92/G92.1/G92.2/G92.3, G28/G30 (+ .1)."""

from __future__ import annotations

from dataclasses import replace

from console.gcode.canon import Kind
from console.gcode.errors import BlockError
from console.gcode.records import rec as _rec
from console.gcode.state import COORD_SYSTEMS, rotate_xy

COORD_CODES = (540, 550, 560, 570, 580, 590, 591, 592, 593)     # index 0..8
AXIS_NONMODAL = (100, 280, 300, 920)                             # non-modal codes that use the axis words


def coord_name(index: int) -> str:
    code = COORD_CODES[index]
    return f"G{code // 10}" if code % 10 == 0 else f"G{code // 10}.{code % 10}"


def offsets_p(index: int) -> float:
    """The OFFSETS block's p: 54..59, 59.1, 59.2, 59.3."""
    return COORD_CODES[index] / 10.0


def _no_comp(st, col: int, what: str) -> None:
    if st.comp is not None:
        raise BlockError("E066", col, f"{what} with cutter radius compensation on: G40 first (as LinuxCNC)")


def select_system(st, code: int, col: int, line: int, out: list) -> None:
    _no_comp(st, col, "changing the coordinate system")
    st.coord_index = COORD_CODES.index(code)
    out.append(_rec(Kind.OFFSETS, st, line, center=st.work_offset(), p=offsets_p(st.coord_index)))


def g10_coord(st, block, level: int, sc: float, line: int, out: list) -> None:
    """G10 L2 P.. (offset as given) / L20 P.. (offset that makes the current position read as given); R turns
    the system about its origin (degrees, counter-clockwise about Z, as LinuxCNC)."""
    w = block.w
    p = w["P"].value
    if p != int(p) or not 0 <= p <= COORD_SYSTEMS:
        raise BlockError("E062", w["P"].col, f"G10 L{level} P chooses the coordinate system: 0 (the current "
                                             f"one), 1 (G54) .. 9 (G59.3), not P{p:g}")
    index = st.coord_index if p == 0 else int(p) - 1
    rotations = list(st.coord_rotations)
    if "R" in w and level == 20:
        raise BlockError("E062", w["R"].col, "R is not allowed in G10 L20 (as LinuxCNC): turn a system with G10 L2 R")
    if "R" in w:
        rotations[index] = float(w["R"].value)
    offset = list(st.coord_offsets[index])
    if level == 2:
        for i, a in enumerate("XYZ"):
            if a in w:
                offset[i] = w[a].value * sc
    else:
        offset = _l20_origin(st, block, index, rotations[index], sc)
    systems = list(st.coord_offsets)
    systems[index] = tuple(offset)
    st.coord_offsets = tuple(systems)
    st.coord_rotations = tuple(rotations)
    if index == st.coord_index:
        out.append(_rec(Kind.OFFSETS, st, line, center=st.work_offset(), p=offsets_p(index)))


def _l20_origin(st, block, index: int, rotation: float, sc: float) -> list:
    """G10 L20: the origin that makes the current position read as the axis words (in the system's rotation)."""
    w = block.w
    trial = replace(st, coord_index=index, coord_rotations=(rotation,) * COORD_SYSTEMS)
    prog = list(trial.to_program(st.pos))
    for i, a in enumerate("XYZ"):
        if a in w:
            prog[i] = w[a].value * sc
    x, y = rotate_xy(prog[0] + st.g92[0], prog[1] + st.g92[1], rotation)
    return [st.pos[0] - st.tlo[0] - x, st.pos[1] - st.tlo[1] - y, st.pos[2] - st.tlo[2] - st.g92[2] - prog[2]]


def g92_family(st, block, code: int, sc: float, line: int, out: list) -> None:
    _no_comp(st, block.g[0][1], f"G{code / 10:g}")
    if code == 920:
        g92 = list(st.g92)
        here = replace(st, g92=(0.0, 0.0, 0.0)).to_program(st.pos)     # G92 is in the rotated frame (LinuxCNC)
        for i, a in enumerate("XYZ"):
            if a in block.w:
                g92[i] = here[i] - block.w[a].value * sc
        st.g92 = st.g92_saved = tuple(g92)
    elif code == 921:
        st.g92 = st.g92_saved = (0.0, 0.0, 0.0)
    elif code == 922:
        st.g92 = (0.0, 0.0, 0.0)
    else:
        st.g92 = st.g92_saved
    out.append(_rec(Kind.OFFSETS, st, line, center=st.work_offset(), p=92.0))


def go_home(interp, st, block, code: int, sc: float, line: int, out: list) -> None:
    """G28/G30: rapid to the intermediate point (the axis words), then the given axes (all if none) home."""
    col = block.g[0][1]
    _no_comp(st, col, f"G{code // 10}")
    home = st.home28 if code == 280 else st.home30
    rapid = interp.rapid_feed(st)
    given = [a in block.w for a in "XYZ"]
    if any(given):
        middle = interp.target(st, block, sc)
        if middle != st.pos:
            out.append(_rec(Kind.RAPID, st, line, end=middle, feed=rapid))
            st.pos = middle
    else:
        given = [True, True, True]
    end = tuple(home[i] if given[i] else st.pos[i] for i in range(3))
    if end != st.pos:
        out.append(_rec(Kind.RAPID, st, line, end=end, feed=rapid))
        st.pos = end


def store_home(st, block, code: int) -> None:
    """G28.1 / G30.1: the current machine position becomes the stored one (#5161-3 / #5181-3)."""
    if block.has_axes():
        first = min(block.w[a].col for a in "XYZ" if a in block.w)
        raise BlockError("E063", first, f"G{code // 10}.1 stores the current position: it takes no axis words")
    if code == 281:
        st.home28 = st.pos
    else:
        st.home30 = st.pos

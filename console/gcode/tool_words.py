"""Tool words: T (select), M6 (manual change), M61 (set the tool number), G43/G43.1/G43.2/G49, G10 L1/L10."""

from __future__ import annotations

from dataclasses import replace

from console.gcode.canon import Kind
from console.gcode.errors import BlockError
from console.gcode.records import rec as _rec
from console.gcode.tools import SAMPLE_COMMENT, Tool

TOOL_GROUP = 8          # G43, G43.1, G43.2, G49
MAX_TOOL = 99999        # LinuxCNC's sample table holds T99999


def find_tool(st, number: float, col: int, letter: str = "T") -> Tool:
    """The table's tool `number`; not in the table is an error, as LinuxCNC's 'Requested tool not found'."""
    n = int(number)
    tool = st.tools.get(n)
    if tool is None:
        raise BlockError("E060", col, f"{letter}{n}: tool {n} is not in the tool table ({st.tools.source})")
    if st.tools.sample and tool.comment == SAMPLE_COMMENT and n not in {u[0] for u in st.sample_used}:
        st.sample_used = st.sample_used + ((n, col, letter),)       # the interpreter warns once per tool
    return tool


def sample_warning(tool: Tool, letter: str, metric: bool) -> str:
    """W012's text: the program's tool is rs274's stand-in, not the user's (whose lengths we cannot know)."""
    unit = "mm" if metric else "in"
    return (f"{letter}{tool.number}: no tool table, so tool {tool.number} is LinuxCNC rs274's standalone sample "
            f"(length Z {tool.offset[2]:.4g} {unit}, diameter {tool.diameter:.4g} {unit}), as rs274 reads it "
            "without one; give --tool-table or [gcode] tool_table for the real tools")


def select_and_change(st, block, line: int, out: list) -> None:
    """T, M6 and M61 in LinuxCNC's order: select, change, set number."""
    w = block.w
    if "T" in w:
        st.tool_selected = find_tool(st, w["T"].value, w["T"].col).number
    if 6 not in block.m:
        return
    number, col = block.m[6]
    if number == 6:
        if st.comp is not None:
            raise BlockError("E066", col, "M6 tool change with cutter radius compensation on: G40 first")
        if st.spindle_dir:               # LinuxCNC stops the spindle for a tool change
            st.spindle_dir = 0
            out.append(_rec(Kind.SPINDLE, st, line, p=0.0, direction=0))
        st.tool_in_spindle = st.tool_selected
        out.append(_rec(Kind.TOOL_CHANGE, st, line, p=float(st.tool_in_spindle)))
        return
    if "Q" not in w:                     # M61
        raise BlockError("E061", col, "M61 needs a Q word: the number of the tool now in the spindle")
    q = w["Q"].value
    if q != int(q) or q < 0:
        raise BlockError("E027", w["Q"].col, f"M61 Q must be a whole tool number, 0 or more (Q{q:g})")
    st.tool_in_spindle = find_tool(st, q, w["Q"].col, "Q").number


def length_offset(interp, st, block, sc: float, line: int, out: list) -> None:
    """G43 [H], G43.1 axes, G43.2 H or axes, G49: the offset added to every later position (Z mostly)."""
    entry = block.g.get(TOOL_GROUP)
    if entry is None:
        return
    code, col = entry
    w = block.w
    if code == 490:
        tlo, tool = (0.0, 0.0, 0.0), 0
    elif code == 430:
        tool = _h_tool(st, block, col)
        tlo = tool.offset
        tool = tool.number
    elif code == 431:
        if "H" in w:
            raise BlockError("E061", w["H"].col, "G43.1 takes the offset from its axis words, not from H")
        tlo = tuple(w[a].value * sc if a in w else 0.0 for a in "XYZ")
        tool = st.tool_in_spindle
    else:                                # G43.2: add a tool's offset or the axis words to the one in effect
        add = _h_tool(st, block, col).offset if "H" in w else tuple(w[a].value * sc if a in w else 0.0 for a in "XYZ")
        if "H" not in w and not block.has_axes():
            raise BlockError("E061", col, "G43.2 needs an H word (a tool) or axis words (the offset to add)")
        tlo = tuple(a + b for a, b in zip(st.tlo, add))
        tool = st.tool_in_spindle
    st.tlo = tuple(float(v) for v in tlo)
    out.append(_rec(Kind.TOOL_OFFSET, st, line, center=st.tlo, p=float(tool)))


def _h_tool(st, block, col: int) -> Tool:
    """H names a tool of the table; no H (or H0) is the tool in the spindle, as LinuxCNC."""
    h = block.w.get("H")
    if h is None or h.value == 0:
        return find_tool(st, st.tool_in_spindle, col, "T")
    if h.value != int(h.value) or h.value < 0:
        raise BlockError("E027", h.col, f"H must be a whole tool number (H{h.value:g})")
    return find_tool(st, h.value, h.col, "H")


def set_tool_entry(interp, st, block, level: int, sc: float) -> None:
    """G10 L1 (values as given), G10 L10 (values that make the current position read as given) and G10 L11
    (the same, as if G59.3 were the system in effect and G92 off: rs274 probed)."""
    w = block.w
    p = w["P"].value
    if p != int(p) or p < 1 or p > MAX_TOOL:
        raise BlockError("E062", w["P"].col, f"G10 L{level} P is the tool number, a whole number from 1 (P{p:g})")
    tool = find_tool(st, p, w["P"].col, "P")
    offset = list(tool.offset)
    work = st.coord_offsets[8] if level == 11 else st.work_offset()
    for i, a in enumerate("XYZ"):
        if a in w:
            v = w[a].value * sc
            offset[i] = v if level == 1 else st.pos[i] - work[i] - v
    diameter = tool.diameter
    if "R" in w:
        if w["R"].value < 0:
            raise BlockError("E062", w["R"].col, "G10 L1 R is the tool radius: it cannot be negative")
        diameter = 2.0 * w["R"].value * sc
    st.tools = st.tools.with_tool(replace(tool, offset=tuple(offset), diameter=diameter))

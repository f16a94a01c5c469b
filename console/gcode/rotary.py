"""A, B, C words on an X-Y-Z machine: read and tracked as LinuxCNC reads them, never moved, and never silently.

The blocks this decoder writes have X, Y and Z only. A rotary word is decoded (G90/G91, degrees, expressions) and
its position kept (#5423-#5425, G92 A.. included), but the axis does not exist here: the first line that would turn each axis away
from where it stands gets W005, the soft-limit warning (an axis the machine lacks has no travel at all), so a
verify reads the XYZ path and reports it, and everything that gates a run on the soft limits refuses it.
"""

from __future__ import annotations

from console.gcode.errors import BlockError, GcodeError
from console.gcode.state import ZERO

ROTARY = ("A", "B", "C")


def track(interp, st, block, motion: int, line: int, warns: list) -> None:
    """Check and record a block's A/B/C words (degrees: G20/G21 do not scale them); G92 and its family too."""
    w = block.w
    nonmodal = block.gcode(0)
    if nonmodal in (921, 922, 923):      # G92.1 / G92.2 / G92.3: as for X, Y, Z
        st.rotary_g92 = st.rotary_g92_saved if nonmodal == 923 else ZERO
        if nonmodal == 921:
            st.rotary_g92_saved = ZERO
    given = [k for k in ROTARY if k in w]
    if not given:
        return
    col = w[given[0]].col
    if interp.dialect == "rs274d":
        raise BlockError("E012", col, f"{given[0]} words are not part of the rs274d dialect this file is read in")
    if nonmodal == 920:
        _g92(st, w, given)
        return
    if block.axes_taken():
        raise BlockError("E012", col, f"{given[0]} in an offset or home block (G10, G28, G30, G43.1): this machine "
                                      "has X, Y and Z only, so there is no such offset or home to use")
    if motion == 800:
        raise BlockError("E024", col, f"{given[0]} words need a motion code (G0-G3); G80 or no motion mode is active")
    absolute = block.gcode(3) == 900 if block.gcode(3) is not None else st.absolute
    machine = list(st.rotary_deg)
    for i, k in enumerate(ROTARY):
        if k not in w:
            continue
        target = w[k].value + st.rotary_g92[i] if absolute else machine[i] + w[k].value
        if target != machine[i] and k not in st.rotary_warned:
            st.rotary_warned = st.rotary_warned + (k,)
            warns.append(GcodeError(line, w[k].col, "W005", f"{k} turns to {target - st.rotary_g92[i]:g} degrees: "
                                    f"this machine has X, Y and Z only, so every {k} move is outside its travel; "
                                    f"the X-Y-Z path is verified without the {k} moves and the program cannot run "
                                    "here"))
        machine[i] = target
    st.rotary_deg = tuple(machine)


def _g92(st, w, given: list[str]) -> None:
    """G92 A..: the current A reads as given, nothing turns (3D-printer posts reset an extruder axis this way)."""
    g92 = list(st.rotary_g92)
    for i, k in enumerate(ROTARY):
        if k in given:
            g92[i] = st.rotary_deg[i] - w[k].value
    st.rotary_g92 = st.rotary_g92_saved = tuple(g92)


def program_deg(st, index: int) -> float:
    """#5423-#5425: A, B or C in program coordinates (G92 removed)."""
    return st.rotary_deg[index] - st.rotary_g92[index]

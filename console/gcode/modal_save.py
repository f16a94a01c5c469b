"""M70-M73: save, invalidate and restore the modal state, per call level, as LinuxCNC documents them.

What is kept (LinuxCNC's list, less what this controller has no mode for): units, plane, distance and arc-distance
modes, feed mode (G93/G94/G95), coordinate system, tool length offset, retract mode, G7/G8, path control, F and S, spindle direction,
coolant. The motion mode is not restored (LinuxCNC says so). Cutter compensation is LinuxCNC's too, but turning
it on or off from a saved state has no entry move: a restore that would change it is refused (E069).
"""

from __future__ import annotations

from console.gcode.canon import Kind
from console.gcode.errors import BlockError
from console.gcode.offsets import offsets_p
from console.gcode.records import rec as _rec

GROUP = 10                              # M_GROUPS: M70-M73 share one group of their own
FIELDS = ("metric", "plane", "absolute", "ijk_absolute", "coord_index", "tlo", "retract_r", "diameter_mode",
          "exact_stop", "feed_mode", "feed_per_rev", "feed_per_min", "speed_rpm", "spindle_dir", "coolant")


class Saved:
    """One call level's saved state; `auto` (M73) restores it when the sub returns."""

    def __init__(self, st, auto: bool):
        self.values = {name: getattr(st, name) for name in FIELDS}
        self.comp_on = st.comp is not None
        self.auto = auto


def run(interp, st, block, line: int, out: list) -> None:
    """The block's M70/M71/M72/M73 (after its other words, so M70 saves what the block set)."""
    entry = block.m.get(GROUP)
    if entry is None:
        return
    number, col = entry
    saves = interp.params.modal_saves
    if number in (70, 73):
        if number == 73 and interp.params.call_level == 0:
            saves[-1] = Saved(st, auto=False)   # M73 in the main program: M2 does not restore (LinuxCNC)
        else:
            saves[-1] = Saved(st, auto=number == 73)
    elif number == 71:
        saves[-1] = None
    else:
        if saves[-1] is None:
            raise BlockError("E069", col, "M72 with no state saved by M70 (or M73) at this call level")
        restore(st, saves[-1], line, out, col)


def restore(st, saved: Saved, line: int, out: list, col: int) -> None:
    """Put the saved modes back, with the records a change of each one writes."""
    if saved.comp_on != (st.comp is not None):
        raise BlockError("E069", col, "restoring the modal state would turn cutter compensation "
                                      f"{'on' if saved.comp_on else 'off'}: give G40/G41/G42 yourself")
    before = {name: getattr(st, name) for name in FIELDS}
    for name, value in saved.values.items():
        setattr(st, name, value)
    changed = {name for name in FIELDS if before[name] != saved.values[name]}
    if "coord_index" in changed:
        out.append(_rec(Kind.OFFSETS, st, line, center=st.work_offset(), p=offsets_p(st.coord_index)))
    if "tlo" in changed:
        out.append(_rec(Kind.TOOL_OFFSET, st, line, center=st.tlo, p=float(st.tool_in_spindle)))
    if "exact_stop" in changed:
        out.append(_rec(Kind.PATH_MODE, st, line, center=(-1.0, -1.0, 0.0), p=61.0 if st.exact_stop else 64.0))
    if changed & {"spindle_dir", "speed_rpm"} and (st.spindle_dir or before["spindle_dir"]):
        out.append(_rec(Kind.SPINDLE, st, line, p=st.speed_rpm if st.spindle_dir else 0.0, direction=st.spindle_dir))
    if "coolant" in changed:
        out.append(_rec(Kind.COOLANT, st, line, p=float({0: 0, 1: 1, 2: 2, 3: 1}[st.coolant])))

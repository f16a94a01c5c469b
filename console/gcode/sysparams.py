"""LinuxCNC's read-only system parameters (#5220, #5400, #5420-#5428, #<_x>, #<_metric> ...) from the modal state.

Values come from the interpreter's committed state (the state before the line being read). Positions are in
program units and program coordinates (as LinuxCNC documents #5420-#5428 and #<_x>); stored offsets
(#5211-#5389) are in machine units. A system parameter whose value this controller does not keep is an error
when read, never a made-up 0. Later features add a reader here (one line each).
"""

from __future__ import annotations

from console.gcode.errors import BlockError
from console.gcode.rotary import program_deg

AXES9 = "XYZABCUVW"
COORD_BASE = 5221               # G54 X; each coordinate system takes 20 numbers (G59.3 ends at 5389)
COORD_STEP = 20

READ_ONLY_NUMBERED: dict[int, str] = {}
for _n in range(5161, 5170):
    READ_ONLY_NUMBERED[_n] = "the G28 position is set by G28.1"
for _n in range(5181, 5190):
    READ_ONLY_NUMBERED[_n] = "the G30 position is set by G30.1"
for _n in range(5210, 5220):
    READ_ONLY_NUMBERED[_n] = "the G92 offset is set by G92"
for _n in range(5220, 5390):
    READ_ONLY_NUMBERED[_n] = "work offsets are set by G10 L2/L20 and chosen by G54-G59.3"
for _n in range(5400, 5414):
    READ_ONLY_NUMBERED[_n] = "tool data comes from T, M6 and the tool table"
for _n in range(5420, 5429):
    READ_ONLY_NUMBERED[_n] = "the current position"


def _to_program(interp, v: float) -> float:
    return v / interp.scale(interp.state.metric)


def _program_position(interp, axis: int) -> float:
    st = interp.state                    # G5x, G92, tool length offset and the G10 L2 R rotation removed
    return _to_program(interp, st.to_program(st.pos)[axis])


def _coord_offset(interp, n: int) -> float | None:
    system, axis = divmod(n - COORD_BASE, COORD_STEP)
    offsets = interp.state.coord_offsets
    if axis == len(AXES9) and system < len(offsets):
        return interp.state.coord_rotations[system]       # #5230, #5250, ...: the system's R (degrees)
    if axis >= len(AXES9) or system >= len(offsets):
        return None
    return offsets[system][axis] if axis < 3 else 0.0


def numbered_system(n: int, interp, col: int) -> float | None:
    """The value of a system parameter, None for an ordinary (stored) one."""
    if n not in READ_ONLY_NUMBERED:
        return None
    st = interp.state
    if 5420 <= n <= 5428:
        return _program_position(interp, n - 5420) if n < 5423 else (program_deg(st, n - 5423) if n < 5426 else 0.0)
    if n == 5220:
        return float(st.coord_index + 1)
    if 5210 <= n <= 5219:
        if n == 5210:
            return float(any(st.g92))
        return getattr(st, "g92_saved", st.g92)[n - 5211] if n < 5214 else 0.0
    if 5161 <= n <= 5169 or 5181 <= n <= 5189:
        home = getattr(st, "home28" if n < 5170 else "home30", None)
        if home is not None:
            return home[(n - 5161) % 20] if (n - 5161) % 20 < 3 else 0.0
    if COORD_BASE <= n <= 5389:
        value = _coord_offset(interp, n)
        if value is not None:
            return value
    if n == 5400:
        return float(getattr(st, "tool_in_spindle", 0))
    if 5401 <= n <= 5413:
        return _tool_data(st, n, col)
    raise BlockError("E014", col, f"#{n} ({READ_ONLY_NUMBERED[n]}) is not known to this controller")


def _tool_data(st, n: int, col: int) -> float:
    """#5401-#5409 the spindle tool's offsets (machine units), #5410 its diameter; T0 or lathe data read 0."""
    tools = getattr(st, "tools", None)
    number = getattr(st, "tool_in_spindle", 0)
    tool = tools.get(number) if tools is not None else None
    if tool is None:
        if number == 0:
            return 0.0
        raise BlockError("E014", col, f"#{n}: tool {number} in the spindle is not in the tool table")
    if n <= 5403:
        return float(tool.offset[n - 5401])
    return float(tool.diameter) if n == 5410 else 0.0


def _named_table() -> dict:
    def bit(f):
        return lambda interp: float(bool(f(interp.state)))

    table = {
        "_motion_mode": lambda i: float(i.state.motion),
        "_plane": lambda i: float(i.state.plane),
        "_metric": bit(lambda s: s.metric),
        "_imperial": bit(lambda s: not s.metric),
        "_absolute": bit(lambda s: s.absolute),
        "_incremental": bit(lambda s: not s.absolute),
        "_ijk_absolute_mode": bit(lambda s: s.ijk_absolute),
        "_inverse_time": lambda i: float(i.state.feed_mode == 930),
        "_units_per_minute": lambda i: float(i.state.feed_mode == 940),
        "_units_per_rev": lambda i: float(i.state.feed_mode == 950),
        "_coord_system": lambda i: float(540 + 10 * i.state.coord_index if i.state.coord_index < 6
                                         else 590 + i.state.coord_index - 5),   # G59.1 = 591
        "_retract_r_plane": bit(lambda s: s.retract_r),
        "_retract_old_z": bit(lambda s: not s.retract_r),
        "_spindle_rpm_mode": lambda i: 1.0,
        "_spindle_css_mode": lambda i: 0.0,
        "_lathe_diameter_mode": lambda i: 0.0,
        "_lathe_radius_mode": lambda i: 0.0,
        "_spindle_on": bit(lambda s: s.spindle_dir != 0),
        "_spindle_cw": bit(lambda s: s.spindle_dir > 0),
        "_feed": lambda i: _to_program(i, i.state.feed_per_min),
        "_rpm": lambda i: i.state.speed_rpm,
        "_selected_tool": lambda i: float(i.state.tool_selected),
        "_current_tool": lambda i: float(getattr(i.state, "tool_in_spindle", 0)),
        "_tool_offset": bit(lambda s: any(getattr(s, "tlo", (0.0,)))),
        "_flood": bit(lambda s: getattr(s, "coolant", 0) & 1),
        "_mist": bit(lambda s: getattr(s, "coolant", 0) & 2),
        "_call_level": lambda i: float(i.params.call_level),
        "_remap_level": lambda i: 0.0,
        "_value": lambda i: i.params.globals.get("_value", 0.0),       # set by return / endsub only
        "_value_returned": lambda i: i.params.globals.get("_value_returned", 0.0),
        "_task": lambda i: 1.0,          # what we decode is what runs (LinuxCNC's preview reads 0)
    }
    for k, axis in enumerate("xyz"):
        table[f"_{axis}"] = (lambda k: lambda i: _program_position(i, k))(k)
        table[f"_abs_{axis}"] = (lambda k: lambda i: _to_program(i, i.state.pos[k]))(k)
    for axis in "abcuvw":
        table[f"_{axis}"] = lambda i: 0.0
        table[f"_abs_{axis}"] = lambda i: 0.0
    return table


NAMED = _named_table()


def named_system(name: str, interp, col: int) -> float | None:
    """Value of a predefined #<_name>, None when the name is not one (an ordinary global)."""
    reader = NAMED.get(name.lower())
    return None if reader is None else reader(interp)

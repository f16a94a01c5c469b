"""Modal state of the interpreter: everything a block can leave behind for the next one."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

Vec3 = tuple[float, float, float]
ZERO: Vec3 = (0.0, 0.0, 0.0)
COORD_SYSTEMS = 9                    # G54 .. G59, G59.1, G59.2, G59.3


@dataclass
class ModalState:
    """Immutable-valued fields only (tuples), so a shallow copy is a full scratch copy."""

    motion: int = 800                # group 1, G code x10 (800 = G80, no motion mode)
    plane: int = 170                 # 170 G17, 180 G18, 190 G19
    absolute: bool = True            # G90 (True) / G91
    ijk_absolute: bool = False       # G90.1 (True) / G91.1 (default)
    metric: bool = False             # program units: G21 (True) / G20
    coord_index: int = 0             # 0..8 for G54..G59, G59.1, G59.2, G59.3
    retract_r: bool = False          # G99 (True: back to R) / G98 (back to the start height)
    diameter_mode: bool = False      # G7 (True: X words are diameters, halved) / G8 (radius, the default)
    exact_stop: bool = False         # G61 or G61.1 (True) / G64
    feed_per_min: float = 0.0        # machine units per minute (G95: per rev x S; G93: unused, see inverse_f)
    feed_mode: int = 940             # group 5: 930 G93 inverse time, 940 G94, 950 G95 (console/gcode/feed_modes.py)
    feed_per_rev: float = 0.0        # G95's F, machine units per revolution
    inverse_f: float | None = None   # G93: this block's F (1/minutes), None when the block has none
    speed_rpm: float = 0.0
    tool_selected: int = 0
    spindle_dir: int = 0             # +1 M3, -1 M4, 0 off
    coolant: int = 0                 # bits: 1 flood (M8), 2 mist (M7)
    tool_in_spindle: int = 0         # after M6 / M61
    tools: object = None             # ToolTable (console/gcode/tools.py); G10 L1/L10 replace it, never mutate
    sample_used: tuple = ()          # (tool, col, letter) of rs274 sample tools used so far (W012 once each)
    tlo: Vec3 = ZERO                 # tool length offset in effect (G43...), machine units
    pos: Vec3 = ZERO                 # machine coordinates, machine units
    rotary_deg: Vec3 = ZERO          # A, B, C (degrees, G92 included): tracked, never moved (console/gcode/rotary.py)
    rotary_g92: Vec3 = ZERO          # G92 A B C offsets in effect, and what G92.3 restores
    rotary_g92_saved: Vec3 = ZERO
    rotary_warned: tuple = ()        # the rotary letters that got their W005
    coord_offsets: tuple[Vec3, ...] = field(default_factory=lambda: (ZERO,) * COORD_SYSTEMS)
    coord_rotations: tuple[float, ...] = (0.0,) * COORD_SYSTEMS    # G10 L2 R: degrees about Z, per system
    g92: Vec3 = ZERO                 # G92 offset in effect
    g92_saved: Vec3 = ZERO           # #5211-#5213: what G92.3 restores (G92.2 zeroes g92 only)
    home28: Vec3 = ZERO              # #5161-#5163, machine coordinates (G28 / G28.1)
    home30: Vec3 = ZERO              # #5181-#5183 (G30 / G30.1)
    comp: object = None              # cutter compensation state (console/gcode/cutter_comp.py), None = G40
    comp_exit: Vec3 | None = None    # after G40, until the next move: the programmed point moves refer to
    spline_c2: tuple | None = None   # the last G5's second control point (a G5 without I J mirrors it)
    nurbs: tuple | None = None       # G5.2 open: (order, ((x, y, weight), ...)) machine XY (console/gcode/nurbs.py)
    cycle_r: float | None = None     # last canned-cycle R (program value x units scale, no offset)
    cycle_z: float | None = None
    cycle_p: float = 0.0
    cycle_q: float | None = None
    cycle_il: float | None = None    # Z where this run of canned-cycle blocks began (LinuxCNC's initial level)
    ended: bool = False

    def copy(self) -> "ModalState":
        return replace(self)

    def offset(self) -> Vec3:
        """Total offset (active G54..G59.3 plus G92 plus tool length): machine = program + offset."""
        c = self.coord_offsets[self.coord_index]
        g = self.g92
        t = self.tlo
        return (c[0] + g[0] + t[0], c[1] + g[1] + t[1], c[2] + g[2] + t[2])

    def plain_frame(self) -> bool:
        """What the fast path assumes: no G10 L2 R turn, radius mode (G8), feed per minute (G94)."""
        return not self.rotation_deg() and not self.diameter_mode and self.feed_mode == 940 and self.nurbs is None

    def rotation_deg(self) -> float:
        """The active system's XY rotation (G10 L2 R), degrees counter-clockwise about its origin."""
        return self.coord_rotations[self.coord_index]

    def to_machine(self, prog) -> Vec3:
        """Program -> machine, LinuxCNC's order: G5x origin + rotation(program + G92) + tool length offset."""
        c, g, t = self.coord_offsets[self.coord_index], self.g92, self.tlo
        x, y = rotate_xy(prog[0] + g[0], prog[1] + g[1], self.rotation_deg())
        return (c[0] + x + t[0], c[1] + y + t[1], c[2] + prog[2] + g[2] + t[2])

    def to_program(self, machine) -> Vec3:
        """Machine -> program coordinates of the active system (the inverse of to_machine)."""
        c, g, t = self.coord_offsets[self.coord_index], self.g92, self.tlo
        x, y = rotate_xy(machine[0] - c[0] - t[0], machine[1] - c[1] - t[1], -self.rotation_deg())
        return (x - g[0], y - g[1], machine[2] - c[2] - t[2] - g[2])

    def work_offset(self) -> Vec3:
        """G5x plus G92, without the tool length offset (what the OFFSETS block reports)."""
        c = self.coord_offsets[self.coord_index]
        g = self.g92
        return (c[0] + g[0], c[1] + g[1], c[2] + g[2])


def axis_scale(st: ModalState, letter: str, sc: float) -> float:
    """Program units -> machine units for an axis word: in G7 an X word is a diameter (I stays a radius)."""
    return sc * 0.5 if letter == "X" and st.diameter_mode else sc


def rotate_xy(x: float, y: float, degrees: float) -> tuple[float, float]:
    """(x, y) turned counter-clockwise by `degrees` (a coordinate system's G10 L2 R)."""
    if not degrees:
        return x, y
    a = math.radians(degrees)
    c, s = math.cos(a), math.sin(a)
    return c * x - s * y, s * x + c * y


def initial_state(profile, start=ZERO, work_offsets=None) -> ModalState:
    """Power-on state: G80 G17 G90 G91.1 G94 G54 G64 G98 G40 G49, units as the profile's machine units."""
    offsets = tuple(tuple(float(v) for v in o) for o in work_offsets) if work_offsets else (ZERO,) * COORD_SYSTEMS
    if len(offsets) < COORD_SYSTEMS:
        offsets = offsets + (ZERO,) * (COORD_SYSTEMS - len(offsets))
    return ModalState(metric=(profile.units == "mm"), pos=tuple(float(v) for v in start),
                      coord_offsets=offsets[:COORD_SYSTEMS])

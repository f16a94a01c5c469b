"""LinuxCNC's `rs274 -g` canonical calls (stored as rs274.txt in a golden folder) as moves in machine coordinates.

rs274 prints positions in program coordinates of the active system; the machine position adds the active
G5x origin (SET_G5X_OFFSET), the G92 offset turned by the rotation (SET_XY_ROTATION, G10 L2 R) and the tool
length offset (USE_TOOL_LENGTH_OFFSET), all in the
length units of the moment (USE_LENGTH_UNITS). Reading this text needs no LinuxCNC: the suite never runs it.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

_CALL = re.compile(r"^\s*\d+\s+N\S*\s+([A-Z_0-9]+)\((.*)\)\s*$")     # N..... or the block\'s N word
_NUM = re.compile(r"-?\d+(?:\.\d+)?")
PLANES = {"XY": (0, 1, 2), "XZ": (2, 0, 1), "YZ": (1, 2, 0)}


@dataclass
class Reference:
    moves: list = field(default_factory=list)   # ("L", end) or ("A", end, (c1, c2), signed turns)
    planes: list = field(default_factory=list)  # the plane of each move ("XY", "XZ", "YZ")
    feeds: list = field(default_factory=list)   # True for a feed move (STRAIGHT_FEED, ARC_FEED), False for a rapid
    lengths: list = field(default_factory=list) # each move's path length (machine units), as the machine travels it
    error: str | None = None                    # LinuxCNC's message, when it refused a block
    error_block: str | None = None              # the text of the refused block


def read_rs274(text: str, machine_mm: bool = False) -> Reference:
    ref = Reference()
    scale_of = {"INCHES": 25.4 if machine_mm else 1.0, "MM": 1.0 if machine_mm else 1 / 25.4}
    sc = scale_of["MM"]
    frame = _Frame()
    plane = "XY"
    pos = (0.0, 0.0, 0.0)                       # machine coordinates
    lines = text.split("\n")
    for k, line in enumerate(lines):
        m = _CALL.match(line)
        if m is None:
            if line.strip() and not line.startswith(" ") and ref.error is None and "executing" not in line:
                ref.error, ref.error_block = line.strip(), (lines[k + 1].strip() if k + 1 < len(lines) else "")
            continue
        name, args = m.groups()
        nums = [float(v) for v in _NUM.findall(args)]
        if name == "USE_LENGTH_UNITS":
            sc = scale_of["MM" if "MM" in args else "INCHES"]
        elif name == "SELECT_PLANE":
            plane = args.split("_")[-1]
        elif name == "SET_G5X_OFFSET":
            frame.g5x = tuple(v * sc for v in nums[1:4])
        elif name == "SET_G92_OFFSET":
            frame.g92 = tuple(v * sc for v in nums[0:3])
        elif name == "USE_TOOL_LENGTH_OFFSET":
            frame.tlo = tuple(v * sc for v in nums[0:3])
        elif name == "SET_XY_ROTATION":
            frame.rotation_deg = nums[0]
        elif name in ("STRAIGHT_TRAVERSE", "STRAIGHT_FEED", "ARC_FEED"):
            if name == "ARC_FEED":
                i1, i2, n = PLANES[plane]
                prog = [0.0, 0.0, 0.0]
                prog[i1], prog[i2], prog[n] = nums[0] * sc, nums[1] * sc, nums[5] * sc
                start = frame.to_program(pos)
                end = frame.to_machine(prog)
                centre_prog = list(start)
                centre_prog[i1], centre_prog[i2] = nums[2] * sc, nums[3] * sc
                centre_m = frame.to_machine(centre_prog)
                turns = int(nums[4])
                ref.moves.append(("A", end, (centre_m[i1], centre_m[i2]), turns))
                # the length in the program frame: a rotation keeps lengths, and a G18/G19 arc stays circular
                ref.lengths.append(arc_length(start, prog, (nums[2] * sc, nums[3] * sc), turns, (i1, i2, n)))
            else:
                end = frame.to_machine([v * sc for v in nums[:3]])
                ref.moves.append(("L", end))
                ref.lengths.append(math.dist(pos, end))
            ref.planes.append(plane)
            ref.feeds.append(name != "STRAIGHT_TRAVERSE")
            pos = end
    return ref


@dataclass
class _Frame:
    """rs274's program frame: machine = G5x + rotation(program + G92) + tool offset (G92 turns with the frame)."""

    g5x: tuple = (0.0, 0.0, 0.0)
    g92: tuple = (0.0, 0.0, 0.0)
    tlo: tuple = (0.0, 0.0, 0.0)
    rotation_deg: float = 0.0

    def to_machine(self, p) -> tuple:
        x, y, z = (a + b for a, b in zip(p, self.g92))
        c, s = math.cos(math.radians(self.rotation_deg)), math.sin(math.radians(self.rotation_deg))
        if self.rotation_deg:
            x, y = c * x - s * y, s * x + c * y
        return (self.g5x[0] + x + self.tlo[0], self.g5x[1] + y + self.tlo[1], self.g5x[2] + z + self.tlo[2])

    def to_program(self, m) -> tuple:
        x, y, z = (a - b - c for a, b, c in zip(m, self.g5x, self.tlo))
        if self.rotation_deg:
            c, s = math.cos(math.radians(self.rotation_deg)), math.sin(math.radians(self.rotation_deg))
            x, y = c * x + s * y, -s * x + c * y
        return (x - self.g92[0], y - self.g92[1], z - self.g92[2])


def arc_length(start, end, centre, rotation: int, axes) -> float:
    """A helix's length, hypot(r * sweep, rise), from LinuxCNC's ARC_FEED numbers (centre in plane axes)."""
    i1, i2, n = axes
    r = math.hypot(start[i1] - centre[0], start[i2] - centre[1])
    a0 = math.atan2(start[i2] - centre[1], start[i1] - centre[0])
    a1 = math.atan2(end[i2] - centre[1], end[i1] - centre[0])
    sweep = (a1 - a0) if rotation > 0 else (a0 - a1)
    sweep %= 2 * math.pi
    if sweep < 1e-12:
        sweep = 2 * math.pi
    sweep += 2 * math.pi * (abs(rotation) - 1)
    return math.hypot(r * sweep, end[n] - start[n])


def our_moves(blocks) -> list:
    out = []
    for r in blocks:
        kind = int(r["kind"])
        if kind in (0, 1):
            out.append(("L", tuple(float(v) for v in r["end"])))
        elif kind == 2:
            i1, i2, _ = PLANES[{17: "XY", 18: "XZ", 19: "YZ"}[int(r["plane"])]]
            out.append(("A", tuple(float(v) for v in r["end"]), (float(r["center"][i1]), float(r["center"][i2])),
                        int(r["direction"]) * int(r["turns"])))
    return out


def without_zero_moves(moves, start=(0.0, 0.0, 0.0), tol: float = 1e-6) -> list:
    """Zero-length straight moves dropped (LinuxCNC prints some that we never emit)."""
    res, prev = [], start
    for mv in moves:
        if mv[0] == "L" and max(abs(a - b) for a, b in zip(mv[1], prev)) < tol:
            continue
        res.append(mv)
        prev = mv[1]
    return res


def differences(ref: list, ours: list, tol: float) -> str | None:
    """None when the two move lists agree within tol; else the first difference, readable."""
    if len(ref) != len(ours):
        return f"{len(ref)} LinuxCNC moves, {len(ours)} ours"
    for i, (a, b) in enumerate(zip(ref, ours)):
        bad = a[0] != b[0] or max(abs(x - y) for x, y in zip(a[1], b[1])) > tol
        if a[0] == "A" and not bad:
            bad = max(abs(x - y) for x, y in zip(a[2], b[2])) > tol or a[3] != b[3]
        if bad:
            return f"move {i}: LinuxCNC {a}, ours {b}"
    return None

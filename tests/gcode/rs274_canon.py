"""LinuxCNC's `rs274 -g` canonical calls (stored as rs274.txt in a golden folder) as moves in machine coordinates.

rs274 prints positions in program coordinates of the active system; the machine position adds the active
G5x origin (SET_G5X_OFFSET), the G92 offset and the tool length offset (USE_TOOL_LENGTH_OFFSET), all in the
length units of the moment (USE_LENGTH_UNITS). Reading this text needs no LinuxCNC: the suite never runs it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

_CALL = re.compile(r"^\s*\d+\s+N\.+\s+([A-Z_0-9]+)\((.*)\)\s*$")
_NUM = re.compile(r"-?\d+(?:\.\d+)?")
PLANES = {"XY": (0, 1, 2), "XZ": (2, 0, 1), "YZ": (1, 2, 0)}


@dataclass
class Reference:
    moves: list = field(default_factory=list)   # ("L", end) or ("A", end, (c1, c2), signed turns)
    error: str | None = None                    # LinuxCNC's message, when it refused a block
    error_block: str | None = None              # the text of the refused block


def read_rs274(text: str, machine_mm: bool = False) -> Reference:
    ref = Reference()
    scale_of = {"INCHES": 25.4 if machine_mm else 1.0, "MM": 1.0 if machine_mm else 1 / 25.4}
    sc = scale_of["MM"]
    g5x = g92 = tlo = (0.0, 0.0, 0.0)
    plane = "XY"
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
            g5x = tuple(v * sc for v in nums[1:4])
        elif name == "SET_G92_OFFSET":
            g92 = tuple(v * sc for v in nums[0:3])
        elif name == "USE_TOOL_LENGTH_OFFSET":
            tlo = tuple(v * sc for v in nums[0:3])
        elif name in ("STRAIGHT_TRAVERSE", "STRAIGHT_FEED", "ARC_FEED"):
            off = tuple(a + b + c for a, b, c in zip(g5x, g92, tlo))
            if name == "ARC_FEED":
                i1, i2, n = PLANES[plane]
                end = [0.0, 0.0, 0.0]
                end[i1], end[i2], end[n] = nums[0] * sc, nums[1] * sc, nums[5] * sc
                end = tuple(e + o for e, o in zip(end, off))
                centre = (nums[2] * sc + off[i1], nums[3] * sc + off[i2])
                ref.moves.append(("A", end, centre, int(nums[4])))
            else:
                ref.moves.append(("L", tuple(v * sc + o for v, o in zip(nums[:3], off))))
    return ref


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

"""Canonical blocks: the narrow, compact output of the interpreter (LinuxCNC's canonical calls).

A program is a numpy structured array of BLOCK_DTYPE (about 100 bytes a block,
so a million blocks is ~100 MB) plus the source text's line count. Every
position is absolute, in machine coordinates (work offsets already applied),
in machine units (inch or mm as the profile says). Each block knows the file
line (1-based, not the N word) that produced it.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np


class Kind(IntEnum):
    RAPID = 0        # straight traverse to end (feed field: rapid rate actually used, units/min)
    LINE = 1         # straight feed to end at feed (units/min)
    ARC = 2          # arc feed: end, centre (in-plane; the normal-axis field unused), plane, direction, turns
    DWELL = 3        # p = seconds
    SPINDLE = 4      # p = rpm (0 = off), direction: +1 M3, -1 M4, 0 M5
    COOLANT = 5      # p: 0 off (M9), 1 flood (M8), 2 mist (M7)
    TOOL_CHANGE = 6  # p = tool number (M6 with the T word in effect)
    STOP = 7         # M0 program stop
    OPTIONAL_STOP = 8  # M1
    END = 9          # M2 / M30
    OFFSETS = 10     # work offset changed: center field holds the new offset (x, y, z); p = 54..59.3 or 92
    TOOL_OFFSET = 11  # tool length offset changed (G43/G43.1/G43.2/G49): center holds it (x, y, z); p = tool
    PATH_MODE = 12   # G61.1 / G61 / G64: p = 61.1, 61 or 64; center = (P, Q, 0) in machine units, -1 where not given


class Plane(IntEnum):
    XY = 17
    XZ = 18
    YZ = 19


BLOCK_DTYPE = np.dtype([
    ("kind", np.uint8),
    ("plane", np.uint8),     # Plane value for arcs (17/18/19), else the active plane
    ("direction", np.int8),  # arcs: -1 clockwise (G2), +1 counter-clockwise (G3); spindle: see Kind
    ("turns", np.int32),     # arcs: 1 = up to one full revolution; P word on G2/G3 adds turns
    ("line", np.int32),      # source file line, 1-based
    ("end", np.float64, 3),  # x, y, z (absolute machine coordinates)
    ("center", np.float64, 3),  # arc centre x, y, z (the component normal to the plane is ignored)
    ("feed", np.float64),    # units/min for RAPID/LINE/ARC
    ("p", np.float64),       # dwell seconds, spindle rpm, coolant code, tool number, offset code
    # modal machine state in effect after this block, carried by every block (the display follows it)
    ("spindle_rpm", np.float64),  # S in effect (rpm, >= 0), also while the spindle is off
    ("spindle_dir", np.int8),     # +1 M3, -1 M4, 0 stopped
    ("coolant", np.uint8),        # bits: 1 flood (M8), 2 mist (M7); 0 off (M9)
])


@dataclass(frozen=True)
class Block:
    """One canonical block as a plain Python object (for tests and readable output)."""

    kind: Kind
    line: int
    end: tuple[float, float, float] = (0.0, 0.0, 0.0)
    center: tuple[float, float, float] = (0.0, 0.0, 0.0)
    plane: Plane = Plane.XY
    direction: int = 0
    turns: int = 0
    feed: float = 0.0
    p: float = 0.0
    spindle_rpm: float = 0.0
    spindle_dir: int = 0
    coolant: int = 0

    @classmethod
    def from_record(cls, rec) -> "Block":
        return cls(kind=Kind(int(rec["kind"])), line=int(rec["line"]), end=tuple(float(v) for v in rec["end"]),
                   center=tuple(float(v) for v in rec["center"]), plane=Plane(int(rec["plane"])),
                   direction=int(rec["direction"]), turns=int(rec["turns"]), feed=float(rec["feed"]),
                   p=float(rec["p"]), spindle_rpm=float(rec["spindle_rpm"]),
                   spindle_dir=int(rec["spindle_dir"]), coolant=int(rec["coolant"]))

    def to_tuple(self) -> tuple:
        """The record layout of BLOCK_DTYPE, for building arrays."""
        return (int(self.kind), int(self.plane), self.direction, self.turns, self.line, self.end,
                self.center, self.feed, self.p, self.spindle_rpm, self.spindle_dir, self.coolant)


def blocks_to_array(blocks: list[Block]) -> np.ndarray:
    return np.array([b.to_tuple() for b in blocks], dtype=BLOCK_DTYPE)


MOTION_KINDS = (Kind.RAPID, Kind.LINE, Kind.ARC)

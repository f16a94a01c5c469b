"""The planner's work items: one or more ops per canonical block (moves, takeups, dwells, events)."""

from __future__ import annotations

from console.motion import trapezoid

# op kinds
MOVE = 0            # a path move (rapid, line, arc or a piece of an arc)
TAKEUP = 1          # a backlash takeup move: the motor moves, the path stands still (§3.4.3)
DWELL = 2           # stand still for n samples
EVENT = 3           # instantaneous: spindle, coolant, tool, dwell notice
STOP = 4            # M0 (optional=False) / M1 (optional=True)
END = 5             # M2 / M30


class Op:
    """One item of work. Move-like ops (MOVE, TAKEUP) carry a geometry and a rate."""

    __slots__ = ("kind", "line", "block_index", "path", "length_blu", "rate_blu", "is_rapid",
                 "block_end", "rest_after", "comp_from", "comp_to", "samples", "event",
                 "optional", "mode", "tol", "q", "marks", "_trap")

    def __init__(self, kind: int, line: int, block_index: int):
        self.kind = kind
        self.line = line
        self.block_index = block_index
        self.path = None            # LinePath / ArcPath / SubPath (TAKEUP: a LinePath in offset space)
        self.length_blu = 0.0
        self.rate_blu = 0.0         # programmed RATE (before overrides), BLU/sample
        self.is_rapid = False
        self.block_end = False      # last op of its block (single block stops here)
        self.rest_after = 0.0       # units of path still to go in this block after this op
        self.comp_from = None       # TAKEUP: backlash offset before and after (units, per axis)
        self.comp_to = None
        self.samples = 0            # DWELL length
        self.event = None           # EVENT: (kind, line, p)
        self.optional = False       # STOP: M1
        self.mode = 0               # MOVE: path control, 0 G61.1 exact stop, 1 G61 exact path, 2 G64 blend
        self.tol = 0.0              # MOVE in G64: path tolerance P, machine units
        self.q = 0.0                # MOVE in G64: naive-CAM merge tolerance Q, machine units (0: no merging)
        self.marks = None           # a merged move (naive_cam.py): (distances along it in BLU, the ops merged)
        self._trap = None

    def trap(self, acl_blu: float, dcl_blu: float, scale: float = 1.0):
        """The §3.3.2 trapezoid of this move at RATE*scale (cached for scale 1)."""
        if scale == 1.0:
            if self._trap is None:
                self._trap = trapezoid.plan(self.length_blu, self.rate_blu, acl_blu, dcl_blu)
            return self._trap
        return trapezoid.plan(self.length_blu, self.rate_blu * scale, acl_blu, dcl_blu)

    def __repr__(self) -> str:
        return f"Op(kind={self.kind}, line={self.line}, block={self.block_index}, len={self.length_blu:.1f})"


class SubPath:
    """The part u0..u1 of a parent path (an arc split where an axis reverses)."""

    __slots__ = ("parent", "u0", "du", "length", "end", "start")

    def __init__(self, parent, u0: float, u1: float):
        self.parent = parent
        self.u0 = u0
        self.du = u1 - u0
        self.length = parent.length * self.du
        self.start = parent.point(u0) if u0 > 0 else parent.start
        self.end = parent.point(u1) if u1 < 1 else parent.end

    def point(self, u: float):
        if u >= 1.0:
            return self.end
        return self.parent.point(self.u0 + self.du * u)

    def tangent(self, u: float):
        return self.parent.tangent(self.u0 + self.du * u)

    def axis_dirs(self, u0: float = 0.0, u1: float = 1.0):
        return self.parent.axis_dirs(self.u0 + self.du * u0, self.u0 + self.du * u1)

"""G64 Q, LinuxCNC's naive-CAM detector: a run of short feed lines nearly on one line becomes one move.

A chain of G1 lines (same feed, same path mode, P and Q) is replaced by the
straight line from its first start to its last end while every point between
lies within Q of that line and projects inside it. The look-ahead (lookahead.py)
and the blended estimate (estimate_blend.py) both call `extends`, so they merge
the same chains. Machine units.
"""

from __future__ import annotations

from console.motion import ops as O
from console.motion.path import LinePath
from console.motion.stream import PATH_MODES

_G64 = PATH_MODES["G64"]

MAX_CHAIN = 50              # points merged into one move at most (the check is O(chain) per line)


def extends(start, points, end, q: float) -> bool:
    """May a chain from `start` through `points` (the ends before) go on to `end` as one line?"""
    if len(points) >= MAX_CHAIN:
        return False
    dx, dy, dz = end[0] - start[0], end[1] - start[1], end[2] - start[2]
    dd = dx * dx + dy * dy + dz * dz
    if dd <= 0.0:
        return False
    q2 = q * q
    for p in points:
        wx, wy, wz = p[0] - start[0], p[1] - start[1], p[2] - start[2]
        t = (wx * dx + wy * dy + wz * dz) / dd
        if t <= 0.0 or t >= 1.0:
            return False
        ex, ey, ez = wx - t * dx, wy - t * dy, wz - t * dz
        if ex * ex + ey * ey + ez * ez > q2:
            return False
    return True


def projections(start, points, end):
    """Distance along the merged line (machine units) where each point between projects."""
    dx, dy, dz = end[0] - start[0], end[1] - start[1], end[2] - start[2]
    length = (dx * dx + dy * dy + dz * dz) ** 0.5
    return [((p[0] - start[0]) * dx + (p[1] - start[1]) * dy + (p[2] - start[2]) * dz) / length for p in points]


class Chain:
    """Feed lines waiting to be merged: `offer` each op of a run; what it returns is ready to queue."""

    def __init__(self, blu: float):
        self.blu = blu
        self.ops: list = []

    def offer(self, op) -> list:
        if not _candidate(op):
            return self.flush() + [op]
        ops = self.ops
        if ops and op.rate_blu == ops[0].rate_blu and extends(
                ops[0].path.start, [o.path.end for o in ops], op.path.end, op.q):
            ops.append(op)
            return []
        out = self.flush()
        self.ops = [op]
        return out

    def flush(self) -> list:
        """The chain so far as one move (or the single line it holds)."""
        ops, self.ops = self.ops, []
        if len(ops) <= 1:
            return ops
        return [_merged(ops, self.blu)]


def _candidate(op) -> bool:
    return op.mode == _G64 and op.q > 0.0 and not op.is_rapid and isinstance(op.path, LinePath)


def _merged(ops, blu: float):
    """One move from the first start to the last end; it reports the merged blocks as it passes them."""
    last = ops[-1]
    op = O.Op(O.MOVE, last.line, last.block_index)
    op.path = LinePath(ops[0].path.start, last.path.end)
    op.length_blu = op.path.length / blu
    op.rate_blu, op.is_rapid, op.block_end = last.rate_blu, False, True
    op.mode, op.tol, op.q = last.mode, last.tol, last.q
    ends = projections(op.path.start, [o.path.end for o in ops[:-1]], op.path.end)
    op.marks = ([e / blu for e in ends], ops[:-1])
    return op

"""The planner's side of a blended run (G61 / G64): one sample of it, the ops it takes, single block mid-run.

A mixin of Planner (planner.py): it reads and writes the planner's position,
queue and state; the run itself (lookahead.Run) knows nothing of them.
"""

from __future__ import annotations

from console.motion import ops as O
from console.motion.controls import PlannerState


def _merged_block(op, s_blu: float):
    """The programmed block a merged move (G64 Q) is passing: the first whose end lies ahead."""
    ends, ops = op.marks
    for k, end in enumerate(ends):
        if s_blu < end:
            return ops[k]
    return op


def _along(op, point, blu: float) -> float:
    """BLU along a merged move's line where `point` projects (negative before its start)."""
    p0, u = op.path.start, op.path.dcos
    return ((point[0] - p0[0]) * u[0] + (point[1] - p0[1]) * u[1] + (point[2] - p0[2]) * u[2]) / blu


def _shown(pc, s_blu: float, point, blu: float):
    """The programmed block a piece of a merged move is on.

    A line piece of a merged move is the merged line itself, so its distance
    along it tells. A blend's first half is within P of the line before the
    corner, its second half of the line after it (a line-arc fillet: split where
    its distances to the two are equal, BlendArc.split); each half shows the block
    where the point projects on its line (that line is within Q of the block
    found there or the one before it, so the two hold the point within P + Q;
    arc length would run ahead of the projection and show a block too late).
    The first half of a blend after a plain move shows the first block of the
    merged move after it: the block before that one is the plain move's.
    """
    if len(pc.ops) == 2:                                          # a corner blend: (move before, move after)
        before, op = pc.ops
        if s_blu < pc.path.split * pc.L:                          # half of it; a fillet: where it nears the arc
            if before.marks is not None:
                return _merged_block(before, _along(before, point, blu))
            return op.marks[1][0]
        return op if op.marks is None else _merged_block(op, _along(op, point, blu))
    return _merged_block(pc.op, s_blu + pc.s0)


class RunHookup:
    """Planner methods for the blended run in `self._run`."""

    def _run_sample(self) -> None:
        """One sample of a blended run: the look-ahead's speed, the piece's geometry."""
        run = self._run
        done = run.advance(self._hold or self._abort)
        pc = run.pieces[run.i]
        op = pc.op
        s = run.s
        x, y, z = pc.path.point(s / pc.L) if pc.L > 0.0 else pc.path.end
        dx, dy, dz = x - self._px, y - self._py, z - self._pz
        self._px, self._py, self._pz = x, y, z
        if self._ramp is not None:
            self._ramp.update(dx, dy, dz)
            self._cx, self._cy, self._cz = self._ramp.offset
        shown = op if (op.marks is None and pc.ops[0].marks is None) else _shown(pc, s, (x, y, z), self.params.blu)
        self.line, self.block_index = shown.line, shown.block_index
        self._op = op
        self.distance_to_go = (pc.L - s) * self.params.blu + pc.rest_op
        v = run.v
        self._v = self._vs = v
        self._takeup_sample = False
        self._output()
        self.feed_per_min = v * self._to_per_min
        if done:
            self._run = None
            self._v = 0.0
            self._op_done(op)
        elif v == 0.0 and self.state is PlannerState.HOLDING:
            self.feed_per_min = 0.0
            self._rest_now()

    def _joinable(self, last):
        """The next op if it continues the run after `last` (a move in the same path mode), else None."""
        if last.block_end and self._single:
            return None
        while self._qi >= len(self._queue):
            if not self._extend_queue():
                return None
        op = self._queue[self._qi]
        if op.kind != O.MOVE or op.mode != last.mode or op.tol != last.tol or op.q != last.q:
            return None
        self._qi += 1
        return op

    def _end_run_at_block_end(self) -> None:
        """Single block set during a run: it ends at the first block end it can still stop at.

        The ops the run had queued beyond that point go back to the front of the
        planner's queue, so the next run starts with them after the step.
        """
        back = self._run.end_at_block_end()
        if back:
            self._queue = back + self._queue[self._qi:]
            self._qi = 0

"""The motion planner (the DPU's back half): one reference sample per tick() from canonical blocks.

Each move runs the seed's §3.3.2 trapezoid ("nominal") unless the operator
intervenes mid-move (override change, hold, abort); then the rest of that move
follows speed.py sample by sample. In G61.1 every move ends at rest exactly on
its end point (the seed's behaviour); moves in G61/G64 run as look-ahead runs
(lookahead.py, sampled through run_hookup.py). Distances are BLU, speeds
BLU/sample; outputs are machine units. Pure: no clocks, no I/O.
"""

from __future__ import annotations

import numpy as np

from console.motion import ops as O
from console.motion.backlash import OffsetRamp
from console.motion.blend import Limits
from console.motion.lookahead import Run, horizon_blu
from console.motion.run_hookup import RunHookup
from console.motion.controls import _SETTLE, PlannerControls, PlannerState
from console.motion.speed import next_speed_blu
from console.motion.stream import MotionParams, OpStream
from console.motion.trapezoid import MIN_RATE_BLU

__all__ = ["Planner", "PlannerState"]


class Planner(RunHookup, PlannerControls):
    """Per-sample reference generator; see docs/INTERFACES.md (motion/)."""

    def __init__(self, profile, blocks: np.ndarray, start=(0.0, 0.0, 0.0), *, dialect=None):
        self.params = p = MotionParams(profile, dialect)
        self._stream = OpStream(p, blocks, start)
        self._queue: list = []
        self._qi = 0
        self._hz = 1.0 / p.period_s                        # ref differences -> per second
        self._to_per_min = p.blu * 60.0 / p.period_s
        self._acl, self._dcl = p.acl_blu, p.dcl_blu
        self._max_rate = p.rate_blu(profile.max_feed)
        x, y, z = (float(v) for v in start)
        self._px, self._py, self._pz = x, y, z            # path_ref
        self._cx = self._cy = self._cz = 0.0              # backlash offset (motor - path)
        self._rx, self._ry, self._rz = x, y, z            # ref
        self._vx = self._vy = self._vz = 0.0
        self._ax = self._ay = self._az = 0.0
        self._ramp = None
        self._run = None                                  # the blended run (G61/G64) being sampled
        self._limits = Limits(p)
        self._horizon = horizon_blu(p, self._limits)
        if p.offset_ramps:
            self._ramp = OffsetRamp(p.backlash, p.ramp_samples(), 1e-6 * p.blu)
        self._op = None
        self._s = self._v = self._vs = self._len = 0.0
        self._takeup_sample = False
        self._k = self._n1 = self._n12 = self._ntot = 0
        self._rate = self._dlast = 0.0
        self._nominal = True
        self._dwell_left = 0
        self._end_line = 0
        self._hold = self._abort = False
        self._single = False
        self._optional_stop = True
        self._fo = 1.0
        self._ro = 1.0
        self._events: list = []
        self.state = PlannerState.RUNNING
        self.line = 0
        self.block_index = -1
        self.feed_per_min = 0.0
        self.distance_to_go = 0.0
        self.samples = 0            # samples produced while running (what estimate_time_s counts)

    # ---- outputs (fresh arrays: callers may keep them) ----
    @property
    def ref(self) -> np.ndarray:
        return np.array((self._rx, self._ry, self._rz))

    @property
    def path_ref(self) -> np.ndarray:
        return np.array((self._px, self._py, self._pz))

    @property
    def vel(self) -> np.ndarray:
        return np.array((self._vx, self._vy, self._vz))

    @property
    def acc(self) -> np.ndarray:
        return np.array((self._ax, self._ay, self._az))

    @property
    def ref_tuple(self) -> tuple[float, float, float]:
        """ref as plain floats (cheaper than the array for the servo loop)."""
        return (self._rx, self._ry, self._rz)

    @property
    def path_ref_tuple(self) -> tuple[float, float, float]:
        """path_ref as plain floats."""
        return (self._px, self._py, self._pz)

    @property
    def vel_tuple(self) -> tuple[float, float, float]:
        """vel as plain floats (the engine's per-sample path: no array per sample)."""
        return (self._vx, self._vy, self._vz)

    @property
    def acc_tuple(self) -> tuple[float, float, float]:
        """acc as plain floats."""
        return (self._ax, self._ay, self._az)

    @property
    def in_takeup(self) -> bool:
        """True while a backlash takeup move runs (the motor moves, the path stands still)."""
        return self._takeup_sample

    @property
    def speed_blu(self) -> float:
        """Speed of the last sample along its op, BLU/sample (0 when standing still)."""
        return self._vs

    # ---- the sample ----
    def tick(self) -> bool:
        """Advance one sample; False once DONE."""
        st = self.state
        if st is PlannerState.DONE:
            return False
        if st is PlannerState.STEP_WAIT or st is PlannerState.STOPPED or st is PlannerState.HELD:
            self._still()
            return True
        if self._op is None:
            self._start_next()
            if self._op is None:                    # stopped, waiting or done before any sample
                if self.state is PlannerState.DONE:
                    return False
                self._still()
                return True
        op = self._op
        self.samples += 1
        kind = op.kind
        if self._run is not None:
            self._run_sample()
        elif kind == O.MOVE or kind == O.TAKEUP:
            self._move_sample(op)
        elif kind == O.DWELL:
            self.line, self.block_index = op.line, op.block_index
            self._dwell_left -= 1
            self._still()
            if self._dwell_left <= 0:
                self._op_done(op)
        else:                                       # _SETTLE: offset ramps finishing
            self._still()
            if self._ramp.active == 0:
                self._op = None
                self._finish() if self._abort else self._after_queue()
        return True

    def _move_sample(self, op) -> None:
        L = self._len
        done = False
        if self._nominal:
            k = self._k + 1
            self._k = k
            if k <= self._n1:
                v = (k - 1) * self._acl
            elif k <= self._n12:
                v = self._rate
            else:
                v = self._rate - (k - self._n12) * self._dlast
                if v < 0.0:
                    v = 0.0
            if k >= self._ntot:
                s, done = L, True
            else:
                s = self._s + v
        else:
            if self._hold or self._abort:
                target = 0.0
            else:
                target = self._target(op)
            v = next_speed_blu(self._v, L - self._s, target, self._acl, self._dcl)
            s = self._s + v
            if s >= L - 1e-9:
                s, done = L, True
        self._s, self._v, self._vs = s, v, v
        self.line, self.block_index = op.line, op.block_index
        self._takeup_sample = op.kind == O.TAKEUP
        u = s / L
        if op.kind == O.MOVE:
            x, y, z = op.path.point(u)
            dx, dy, dz = x - self._px, y - self._py, z - self._pz
            self._px, self._py, self._pz = x, y, z
            if self._ramp is not None:
                self._ramp.update(dx, dy, dz)
                self._cx, self._cy, self._cz = self._ramp.offset
            self.distance_to_go = (L - s) * self.params.blu + op.rest_after
        else:                                       # takeup: the motor moves, the path waits
            self._cx, self._cy, self._cz = op.path.point(u)
            self.distance_to_go = op.rest_after
        self._output()
        self.feed_per_min = v * self._to_per_min
        if done:
            self._v = 0.0
            self._op_done(op)
        elif self._nominal and (self._k == 2 or self._k == 3):
            self._prefetch(self._k - 1)
        elif v == 0.0 and self.state is PlannerState.HOLDING:
            self.feed_per_min = 0.0
            self._rest_now()

    def _target(self, op) -> float:
        if op.kind == O.TAKEUP:
            return op.rate_blu
        if op.is_rapid:
            return op.rate_blu * self._ro
        t = op.rate_blu * self._fo
        return t if t < self._max_rate else self._max_rate

    def _still(self) -> None:
        if self._ramp is not None and self._ramp.active:
            self._ramp.update(0.0, 0.0, 0.0)
            self._cx, self._cy, self._cz = self._ramp.offset
        self.feed_per_min = 0.0
        self._vs = 0.0
        self._takeup_sample = False
        self._output()

    def _output(self) -> None:
        rx, ry, rz = self._px + self._cx, self._py + self._cy, self._pz + self._cz
        hz = self._hz
        vx, vy, vz = (rx - self._rx) * hz, (ry - self._ry) * hz, (rz - self._rz) * hz
        self._ax, self._ay, self._az = (vx - self._vx) * hz, (vy - self._vy) * hz, (vz - self._vz) * hz
        self._vx, self._vy, self._vz = vx, vy, vz
        self._rx, self._ry, self._rz = rx, ry, rz

    # ---- op sequencing ----
    def _op_done(self, op) -> None:
        self._op = None
        if op.kind == O.MOVE:
            self._px, self._py, self._pz = op.path.end     # exactly the end point
            self._output_fix()
        self.distance_to_go = op.rest_after if op.kind == O.TAKEUP else 0.0
        if self._abort:
            self._finish()
            return
        if self._hold:
            self.state = PlannerState.HELD
            return
        if op.block_end and self._single and self._more_to_run():
            self.state = PlannerState.STEP_WAIT
            return
        self._start_next()

    def _output_fix(self) -> None:
        """The last sample of a move is the end point itself (no rounding left in ref)."""
        self._rx, self._ry, self._rz = self._px + self._cx, self._py + self._cy, self._pz + self._cz

    def _extend_queue(self) -> bool:
        """Append the next block's ops to the queue (dropping the ones already run)."""
        ops = self._stream.next_ops()
        if ops is None:
            return False
        self._queue = self._queue[self._qi:] + ops
        self._qi = 0
        return True

    def _next_op(self):
        while self._qi >= len(self._queue):
            if not self._extend_queue():
                return None
        op = self._queue[self._qi]
        self._qi += 1
        return op

    def _prefetch(self, step: int) -> None:
        """Spread the next block's preparation over the samples of this move.

        Step 1 reads the next block into ops, step 2 plans their trapezoids, so
        the sample that ends this move only has to start the next one.
        """
        if step == 1:
            if self._qi >= len(self._queue):
                self._extend_queue()
        else:
            for op in self._queue[self._qi:]:
                if op.kind == O.MOVE or op.kind == O.TAKEUP:
                    op.trap(self._acl, self._dcl)

    def _more_to_run(self) -> bool:
        """Does anything that takes samples or waits come after this? (single block at the end)."""
        i = self._qi
        while True:
            while i >= len(self._queue):
                before = self._qi
                if not self._extend_queue():
                    return False
                i -= before
            op = self._queue[i]
            if op.kind in (O.MOVE, O.TAKEUP, O.STOP) or (op.kind == O.DWELL and op.samples > 0):
                return True
            if op.kind == O.END:
                return False
            i += 1

    def _start_next(self) -> None:
        """Run instantaneous ops until one that takes samples starts (or we wait or end)."""
        while True:
            op = self._next_op()
            if op is None or op.kind == O.END:
                self._after_queue(op.line if op is not None else None)
                return
            kind = op.kind
            if kind == O.EVENT:
                self._events.append(op.event)
            elif kind == O.STOP:
                if op.optional and not self._optional_stop:
                    continue
                self._events.append(op.event)
                self.line, self.block_index = op.line, op.block_index
                self.state = PlannerState.STOPPED
                return
            elif kind == O.DWELL:
                self._events.append(op.event)
                if op.samples > 0:
                    self._op, self._dwell_left = op, op.samples
                    return
                if self._single:
                    self.state = PlannerState.STEP_WAIT
                    return
            elif op.kind == O.MOVE and op.mode:
                self._op = op
                self._run = Run(self._limits, op, self._joinable, self._fo, self._ro, self._horizon)
                return
            elif self._begin_move(op):
                return

    def _begin_move(self, op) -> bool:
        """Plan a move's trapezoid; False if it is too short to take a sample."""
        if op.kind == O.TAKEUP:
            scale = 1.0
        else:
            scale = self._ro if op.is_rapid else self._fo
            if not op.is_rapid and op.rate_blu * scale > self._max_rate:
                scale = self._max_rate / op.rate_blu
        self._op = op
        self._len = op.length_blu
        self._s = self._v = 0.0
        self._k = 0
        if op.rate_blu * scale < MIN_RATE_BLU:          # override ~0: stand, follow it online
            self._nominal = False
            return True
        trap = op.trap(self._acl, self._dcl, scale)
        if trap is None:
            self._op = None
            if op.kind == O.MOVE:
                self._px, self._py, self._pz = op.path.end
            else:
                self._cx, self._cy, self._cz = op.comp_to
            self._output_fix()
            if op.block_end and self._single:
                self.state = PlannerState.STEP_WAIT
                return True
            return False
        self._nominal = True
        self._n1 = trap.n1
        self._n12 = trap.n1 + trap.n2
        self._ntot = trap.samples
        self._rate = trap.rate_blu
        self._dlast = trap.dcl_last
        return True

    def _after_queue(self, end_line=None) -> None:
        """No more moves: let offset ramps finish, then DONE."""
        if end_line is not None:
            self._end_line = end_line
        if self._ramp is not None and self._ramp.active:
            self._op = O.Op(_SETTLE, self.line, self.block_index)
            return
        self.state = PlannerState.DONE
        self.feed_per_min = 0.0
        self._events.append(("end", self._end_line or self.line, 0.0))

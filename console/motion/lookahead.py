"""Look-ahead over a run of blended moves (G61 / G64): the pieces, the backward pass, the speed per sample.

A run is the moves between two points where the machine must stop (program
end, M0/M1, dwell, single block, events, takeups, a path-mode change). Its
pieces (blend.py) are queued as far ahead as the machine needs to stop from its
highest speed (and at least MIN_AHEAD pieces); lines within G64 Q are merged
first (naive_cam.py); the backward pass gives each piece's end speed (`vend`), so the
end of the queue can always be stopped at. Per sample the speed moves toward
the piece's target by at most its acceleration and under the curve that
reaches `vend` at the piece's end: one sqrt, no look-ahead work in the loop.
Distances are BLU, speeds BLU/sample.
"""

from __future__ import annotations

import math

from console.motion.blend import (CURVED_JUMP_SHARE, JUMP_SHARE, REVERSAL_RAD, TANGENT_RAD, BlendArc, blend_distance,
                                  end_tangent, start_tangent, turn_angle)
from console.motion.fillet import cut_end, line_arc, planar
from console.motion.naive_cam import Chain
from console.motion.path import ArcPath, LinePath
from console.motion.speed import stop_speed_blu

PLAN_SHARE = 0.9            # the plan decelerates at 90% of the limit: the sample steps round up to it
MAX_AHEAD = 4000            # pieces queued ahead at most (memory; a horizon this fine is never reached)
# a corner whose blend arc would be shorter than this (BLU) is kept sharp, its speed held to the jump limit:
# after a sub-micron line (CAM round-off) the arc had a radius near 0 and a sample jumped across it unbudgeted
MIN_BLEND_BLU = 1e-3
MIN_AHEAD = 3               # pieces queued from the current one at least: a corner is known before its blend
                            # starts, however long the line before it (else a line longer than the horizon
                            # learnt of its corner too late to cut it, and crawled through it)
G61, G64 = 1, 2             # op.mode of blended moves (0 = G61.1 exact stop, the seed's trapezoids)


def horizon_blu(params, limits) -> float:
    """How far ahead the queue reaches: the stop from the fastest speed at the gentlest planned decel."""
    v = max(limits.max_rate, params.rate_blu(params.profile.rapid_feed))
    a = PLAN_SHARE * 0.5 * min(limits.dcl, *limits.axis_acc)
    return v * v / (2.0 * a) + 4.0 * v + 1.0


class Run:
    """The queued pieces of one run and the position and speed along them."""

    def __init__(self, limits, first_op, source, fo: float, ro: float, horizon_blu: float):
        self.lim = limits
        self.src = source                  # source.take(last_op) -> next joinable op or None
        self.mode, self.tol = first_op.mode, first_op.tol
        self.fo, self.ro = fo, ro
        self.horizon = horizon_blu
        self.pieces: list = []
        self.i = 0
        self.s = self.v = 0.0
        # acceleration budget of the last sample: none for the first, which stands (as the seed's
        # trapezoids start), so a move that ended decelerating and this one's start never add up
        self._up = self._down = 0.0
        self.queued = 0.0                  # BLU from the start of pieces[i] to the end of the queue
        self.more = True
        self._last_op = None
        self._taken: list = []             # the ops whose pieces are queued, in order (single block gives some back)
        self._chain = Chain(limits.blu)    # G64 Q: lines waiting to be merged into one move
        self._src_last = first_op          # the last op taken from the source
        for op in self._chain.offer(first_op):
            self._append(op)
        if self.pieces:
            self._plan(0, full=True)
        self._fill()

    # ---- building the queue ----
    def _fill(self) -> None:
        n0 = len(self.pieces)
        added = False
        while self.more and (self.queued - self.s < self.horizon or len(self.pieces) - self.i < MIN_AHEAD) \
                and len(self.pieces) - self.i < MAX_AHEAD:
            op = self.src(self._src_last)
            if op is None:
                self.more = False
                ready = self._chain.flush()
            else:
                self._src_last = op
                ready = self._chain.offer(op)
            for ready_op in ready:
                self._append(ready_op)
                added = True
        if added:
            self._plan(min(n0, len(self.pieces)))

    def _append(self, op) -> None:
        lim = self.lim
        path = op.path
        pieces = self.pieces
        prev = pieces[-1] if pieces else None
        first = None
        if prev is not None:
            u1, u2 = end_tangent(prev.path), start_tangent(path)
            theta = turn_angle(u1, u2)
            if theta > TANGENT_RAD:
                first = self._corner(prev, op, u1, u2, theta)
        if first is None:
            first = lim.piece(path, op)
        else:
            pieces.append(first[0])
            self.queued += first[0].L
            first = first[1]
        if first is not None and first.L > 0.0:
            pieces.append(first)
            self.queued += first.L
        pieces[-1].op_end = True
        self._last_op = op
        self._taken.append(op)

    def _corner(self, prev, op, u1, u2, theta):
        """(blend piece, rest of this op's line or None) for a G64 corner, else None with prev.jump set."""
        lim = self.lim
        prev_op = prev.op
        if (self.mode == G64 and self.tol > 0.0 and theta < REVERSAL_RAD and isinstance(prev.path, LinePath)
                and isinstance(prev_op.path, LinePath) and isinstance(op.path, LinePath)):
            corner = prev.path.end
            d = min(blend_distance(theta, self.tol, prev_op.path.length, op.path.length), prev.path.length)
            current = prev is self.pieces[self.i]
            keep_blu = prev.L - d / lim.blu
            # never cut a line back behind the position already reached on it
            if d > MIN_BLEND_BLU * lim.blu and (keep_blu > self.s + 1e-6 if current else keep_blu >= 0.0):
                arc = BlendArc(corner, u1, u2, d, theta)
                if arc.r > 0.0 and arc.length > 0.0:
                    self._shorten(prev, corner, u1, d)
                    blend = lim.blend(arc, op, (prev_op, op))
                    rest = LinePath(arc.end, op.path.end)
                    if rest.length <= 0.0:
                        return blend, None
                    piece = lim.line(rest, op)
                    piece.s0 = d / lim.blu
                    return blend, piece
        if self.mode == G64 and self.tol > 0.0 and theta < REVERSAL_RAD:
            got = self._fillet(prev, op, u1, u2)
            if got is not None:
                return got
        curved = not (isinstance(prev.path, LinePath) and isinstance(op.path, LinePath))
        prev.jump = lim.jump_limit(u1, u2, CURVED_JUMP_SHARE if curved else JUMP_SHARE)
        return None

    def _fillet(self, prev, op, u1, u2):
        """(fillet piece, rest of this op) for a G64 line-arc or arc-line corner (fillet.py), else None."""
        lim, prev_op, tol = self.lim, prev.op, self.tol
        current = prev is self.pieces[self.i]
        if isinstance(prev.path, LinePath) and isinstance(prev_op.path, LinePath) and isinstance(op.path, ArcPath):
            arc = op.path
            if not planar(arc, u1, tol):
                return None
            got = line_arc(u1, arc, tol, min(0.5 * prev_op.path.length, prev.path.length), leaving=True)
            if got is None or not self._may_cut(prev, prev.L - got[0] / lim.blu, current):
                return None
            d1, cut_len, _, fillet, rest = got
            self._shorten(prev, prev.path.end, u1, d1)
            blend = lim.blend(fillet, op, (prev_op, op))
            blend.jump = self._kink(fillet.end_tangent(), rest.tangent(0.0))
            rest = lim.arc(rest, op)
            rest.s0 = cut_len / lim.blu
            return blend, rest
        arc = prev_op.path
        if isinstance(arc, ArcPath) and isinstance(op.path, LinePath) and isinstance(prev.path, ArcPath) \
                and prev.op is prev_op and planar(arc, u2, tol):
            got = line_arc(tuple(-c for c in u2), arc, tol, 0.5 * op.path.length, leaving=False)
            if got is None:
                return None
            d1, _, alpha, fillet, _ = got
            cut = cut_end(prev.path, arc, alpha)
            if cut.sweep * prev.path.sweep <= 0.0 or not self._may_cut(prev, cut.length / lim.blu, current):
                return None
            old = prev.L
            prev.full_path = prev.full_path or prev.path
            prev.path, prev.L = cut, cut.length / lim.blu
            self.queued += prev.L - old
            prev.jump = self._kink(cut.tangent(1.0), fillet.u1)
            rest = lim.line(LinePath(fillet.end, op.path.end), op)
            rest.s0 = d1 / lim.blu
            return lim.blend(fillet, op, (prev_op, op)), rest
        return None

    def _kink(self, t1, t2) -> float:
        """The speed limit where a fillet meets a spiral (their tangents differ a little), 0 if tangent."""
        return self.lim.jump_limit(t1, t2, CURVED_JUMP_SHARE) if turn_angle(t1, t2) > TANGENT_RAD else 0.0

    def _may_cut(self, prev, keep_blu: float, current: bool) -> bool:
        """Never cut a piece back behind the position already reached on it."""
        return keep_blu > self.s + 1e-6 if current else keep_blu >= 0.0

    def _shorten(self, prev, corner, u1, d: float) -> None:
        """Cut the end of a line piece back by d (the blend arc takes it); drop it if nothing is left."""
        start = prev.path.start
        new_end = tuple(c - a * d for c, a in zip(corner, u1))
        old = prev.L
        prev.full_end = corner
        prev.path = LinePath(start, new_end)
        prev.L = prev.path.length / self.lim.blu
        self.queued += prev.L - old
        if prev.L <= 1e-9 and prev is self.pieces[-1] and len(self.pieces) - 1 > self.i:
            self.pieces.pop()
            self.queued -= prev.L

    # ---- the backward pass ----
    def _target(self, piece) -> float:
        t = piece.vgeo
        for op in piece.ops:
            if op.is_rapid:
                r = op.rate_blu * self.ro
            else:
                r = op.rate_blu * self.fo
                if r > self.lim.max_rate:
                    r = self.lim.max_rate
            if r < t:
                t = r
        return t

    def _plan(self, n_old: int, full: bool = False) -> None:
        """End speeds from the end of the queue backward (only as far as they change, unless full)."""
        pieces = self.pieces
        n = len(pieces)
        for k in range(max(self.i, n_old - 1 if not full else self.i), n):
            pieces[k].target = self._target(pieces[k])
        last = pieces[-1]
        last.vend = 0.0
        for j in range(n - 2, self.i - 1, -1):
            pc, nxt = pieces[j], pieces[j + 1]
            vj = min(pc.target, nxt.target, self._reach(pc, nxt, j + 1 == n - 1))
            if pc.jump and pc.jump < vj:
                vj = pc.jump
            if nxt.jump and nxt.jump < vj and nxt.L < vj:
                vj = nxt.jump            # nxt is shorter than this sample's step: the crossing may pass its corner
            if not full and j < n_old - 1 and vj == pc.vend:
                break
            pc.vend = vj

    @staticmethod
    def _reach(pc, nxt, terminal: bool) -> float:
        """Highest speed at the end of pc from which nxt's plan can be followed.

        The sample after the crossing may change speed only by the crossing's budget
        (the smaller of the two pieces', halved at a sharp corner), so the crossing's
        speed may be above the plan's first speed in nxt by that budget, no more; the
        crossing may land up to its own length into nxt (iterated once, conservatively).
        """
        a = PLAN_SHARE * nxt.dcl
        carry = min(pc.dcl, nxt.dcl) * ((1.0 - JUMP_SHARE) if pc.jump else 1.0)
        ve2 = nxt.vend * nxt.vend + a * a
        u = 0.0                          # first from the whole length (too high), then from what is left
        for _ in range(2):
            r = nxt.L - u if u < nxt.L else 0.0
            first = stop_speed_blu(r, a) if terminal else math.sqrt(ve2 + 2.0 * a * r) - a
            u = first + carry
        return u

    def set_overrides(self, fo: float, ro: float) -> None:
        self.fo, self.ro = fo, ro
        self._plan(0, full=True)

    # ---- the sample ----
    def advance(self, stopping: bool) -> bool:
        """One sample along the queue; True when the run's last piece has ended (at rest)."""
        pieces = self.pieces
        pc = pieces[self.i]
        v = self.v
        # a second difference spans two samples: the budget of the last one's pieces carries over
        up = pc.acl if pc.acl < self._up else self._up
        down = pc.dcl if pc.dcl < self._down else self._down
        target = 0.0 if stopping else pc.target
        if v < target:
            w = v + up
            if w > target:
                w = target
        else:
            w = v - down
            if w < target:
                w = target
        r = pc.L - self.s
        last = self.i == len(pieces) - 1
        if last:
            cap = stop_speed_blu(r, pc.dcl)
        elif pc.vend > r:                       # at vend this sample crosses: vend is the limit
            cap = pc.vend
        else:                                   # stay under the curve that reaches vend at the end
            a = PLAN_SHARE * pc.dcl
            cap = math.sqrt(a * a + pc.vend * pc.vend + 2.0 * a * r) - a
        if w > cap:
            # Below v - dcl only when the override was lowered: then brake at the full decel, which
            # keeps under the plan made before (it decelerates at PLAN_SHARE of it), so within geometry.
            w = cap if (cap >= v - pc.dcl or last) else v - pc.dcl
        if w > r and not last:
            up, down = self._crossing_budget(w - r, up, down)
            if w > v + up:
                w = v + up
            elif w < v - down and cap >= v - down:
                w = v - down
            self._up, self._down = up, down
        else:
            self._up, self._down = pc.acl, pc.dcl
        if w < 0.0:
            w = 0.0
        s = self.s + w
        self.v = w
        if last:
            if s >= pc.L - 1e-9:
                self.s = pc.L
                return not self._extend_at_end()
            self.s = s
        else:
            while s >= pc.L and self.i < len(pieces) - 1:
                s -= pc.L
                self.queued -= pc.L
                self.i += 1
                pc = pieces[self.i]
            self.s = s
            if self.i == len(pieces) - 1 and s >= pc.L - 1e-9:
                self.s = pc.L
                return not self._extend_at_end()
            if self.i > 512:
                del pieces[:self.i]
                self.i = 0
                self._drop_taken()
        if self.more and (self.queued - self.s < self.horizon or len(pieces) - self.i < MIN_AHEAD):
            self._fill()
        return False

    def _drop_taken(self) -> None:
        """Forget the ops before the current piece's (they cannot be given back any more)."""
        op, taken = self.pieces[0].op, self._taken
        k = 0
        while k < len(taken) and taken[k] is not op:
            k += 1
        if k < len(taken):
            del taken[:k]

    def end_at_block_end(self) -> list:
        """End the run at rest at the first block end it can still stop at; the ops after it, given back.

        Stopping there must need no harder braking than the plan's (PLAN_SHARE of the
        gentlest deceleration on the way), else the next block end is taken. A line
        cut short by the blend after it gets its corner back; the blend and everything
        after it leave the queue.
        """
        pieces, v = self.pieces, self.v
        a = math.inf
        dist = -self.s
        for j in range(self.i, len(pieces)):
            pc = pieces[j]
            a = min(a, PLAN_SHARE * pc.dcl)
            full = pc.L + self._restored(pc)
            if pc.op_end and pc.op.block_end and dist + full >= v * v / (2.0 * a) + 2.0 * v:
                return self._cut_after(j)
            dist += pc.L
        return []

    def _restored(self, pc) -> float:
        """BLU a shortened line or arc gets back when its corner is restored."""
        if pc.full_end is not None:
            return math.dist(pc.path.end, pc.full_end) / self.lim.blu
        if pc.full_path is not None:
            return (pc.full_path.length - pc.path.length) / self.lim.blu
        return 0.0

    def _cut_after(self, j: int) -> list:
        pieces = self.pieces
        pc = pieces[j]
        if j == len(pieces) - 1 and not self.more:
            return []                                   # it ends there already
        if pc.full_end is not None or pc.full_path is not None:
            old = pc.L
            pc.path = LinePath(pc.path.start, pc.full_end) if pc.full_end is not None else pc.full_path
            pc.L = pc.path.length / self.lim.blu
            pc.full_end = pc.full_path = None
            self.queued += pc.L - old
        pc.jump = 0.0
        for extra in pieces[j + 1:]:
            self.queued -= extra.L
        del pieces[j + 1:]
        k = len(self._taken) - 1
        while self._taken[k] is not pc.op:
            k -= 1
        back = self._taken[k + 1:] + self._chain.ops
        del self._taken[k + 1:]
        self._chain.ops = []
        self.more = False
        self._last_op = pc.op
        self._plan(0, full=True)
        return back

    def _crossing_budget(self, beyond: float, up: float, down: float):
        """Acceleration budget of a sample that runs `beyond` BLU past this piece: every piece it touches."""
        pieces, k = self.pieces, self.i
        last = len(pieces) - 1
        while True:
            if pieces[k].jump:
                up, down = (1.0 - JUMP_SHARE) * up, (1.0 - JUMP_SHARE) * down
            k += 1
            nxt = pieces[k]
            up, down = min(up, nxt.acl), min(down, nxt.dcl)
            if beyond <= nxt.L or k == last:
                return up, down
            beyond -= nxt.L

    def _extend_at_end(self) -> bool:
        """At the end of the queue: True if more pieces came (the run goes on from rest)."""
        if not self.more:
            return False
        self._fill()
        if self.i < len(self.pieces) - 1:
            self.queued -= self.pieces[self.i].L
            self.i += 1
            self.s = 0.0
            return True
        return False

    # ---- reading ----
    @property
    def piece(self):
        return self.pieces[self.i]

    def point(self):
        pc = self.pieces[self.i]
        return pc.path.point(self.s / pc.L) if pc.L > 0.0 else pc.path.end

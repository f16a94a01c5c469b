"""Turns canonical blocks into planner ops, one block at a time (takeups, arc splits, rates)."""

from __future__ import annotations

import math

import numpy as np

from console.gcode.canon import BLOCK_DTYPE, MOTION_KINDS, Kind, blocks_to_array
from console.motion import ops as O
from console.motion.backlash import TakeupTracker, ramp_samples
from console.motion.path import ArcPath, LinePath, path_of
from console.motion.trapezoid import MIN_DELTA_BLU, accel_blu_per_sample2, rate_blu_per_sample

_EVENT_NAMES = {Kind.SPINDLE: "spindle", Kind.COOLANT: "coolant"}   # block kind -> event (M6: a stop, below)
PATH_MODES = {"G61.1": 0, "G61": 1, "G64": 2}    # op.mode: exact stop (the seed's), exact path, blend
LOOKAHEAD_BLOCKS = 8        # Fig. 3.8's next move is looked for this many blocks ahead at most


class MotionParams:
    """The profile's numbers in the planner's units (BLU, samples)."""

    def __init__(self, profile, dialect=None):
        self.profile = profile
        self.dialect = dialect or profile.dialect
        self.period_s = profile.period_s
        self.sample_hz = profile.sample_hz
        self.blu = profile.blu
        self.acl_blu = accel_blu_per_sample2(profile.accel, self.period_s, self.blu)
        self.dcl_blu = accel_blu_per_sample2(profile.decel, self.period_s, self.blu)
        self.axis_max_feed = tuple(profile.axes[a].max_feed for a in ("x", "y", "z"))
        self.backlash = tuple(profile.axes[a].backlash for a in ("x", "y", "z"))
        self.axis_max_accel = tuple(getattr(profile.axes[a], "max_accel", 0.0) for a in ("x", "y", "z"))
        self.mode = profile.backlash_mode
        self.offset_ramps = self.mode == "offset" and any(b > 0 for b in self.backlash)
        self.path_mode = PATH_MODES[getattr(profile, "path_mode", "G61.1")]
        self.path_tolerance = getattr(profile, "path_tolerance", 0.0)
        self.naive_cam_tolerance = getattr(profile, "naive_cam_tolerance", 0.0)

    def accel_blu(self, accel_per_s2: float) -> float:
        return accel_blu_per_sample2(accel_per_s2, self.period_s, self.blu)

    def ramp_samples(self) -> tuple[int, ...]:
        """Samples of each axis's offset ramp (backlash_mode "offset"): takeup feed, gentler of accel/decel."""
        speed = self.profile.backlash_takeup_feed / 60.0
        accel = min(self.profile.accel, self.profile.decel)
        return tuple(ramp_samples(b, speed, accel, self.sample_hz) for b in self.backlash)

    def rate_blu(self, feed_per_min: float) -> float:
        return rate_blu_per_sample(feed_per_min, self.period_s, self.blu)

    def feed_for(self, kind: int, feed: float, path) -> float:
        """units/min a block runs at: programmed, rapid, clamped to machine and axis limits."""
        if kind == Kind.RAPID:
            # rs274d (or "auto", resolved per program): the decoder put the rate it used into the rapid's feed
            rate = feed if (self.dialect != "ngc" and feed > 0) else self.profile.rapid_feed
        else:
            rate = min(feed, self.profile.max_feed)
        for i, lim in enumerate(self.axis_max_feed):
            if lim <= 0:
                continue
            c = abs(path.dcos[i]) if hasattr(path, "dcos") else (1.0 if i in path.axes[:2] else 0.0)
            if c > 1e-12:
                rate = min(rate, lim / c)
        return rate


def as_block_array(blocks) -> np.ndarray:
    """BLOCK_DTYPE records as they are; a list of canon.Block objects converted."""
    if isinstance(blocks, np.ndarray):
        return blocks
    return blocks_to_array(list(blocks)) if len(blocks) else np.zeros(0, dtype=BLOCK_DTYPE)


class OpStream:
    """Yields the ops of each block in order; keeps the position and the takeup state."""

    def __init__(self, params: MotionParams, blocks, start):
        self.p = params
        self.blocks = blocks = as_block_array(blocks)
        self.n = len(blocks)
        self.i = 0
        self.pos = tuple(float(v) for v in start)
        self.takeup = TakeupTracker(params.backlash) if params.mode == "takeup" else None
        self._next_path = None          # (index, path) cache for the look-ahead
        self.path_mode = params.path_mode
        self.tol = params.path_tolerance
        self.q = params.naive_cam_tolerance

    def _path(self, j: int, start):
        if self._next_path is not None and self._next_path[0] == j:
            return self._next_path[1]
        b = self.blocks[j]
        end = tuple(float(v) for v in b["end"])
        path = path_of(int(b["kind"]), start, end, b["center"], int(b["plane"]),
                       int(b["direction"]), int(b["turns"]))
        self._next_path = (j, path)
        return path

    def _lookahead_dirs(self, j: int, start):
        """First axis directions of the next motion block after j (None if none moves)."""
        for k in range(j + 1, min(self.n, j + 1 + LOOKAHEAD_BLOCKS)):
            kind = int(self.blocks[k]["kind"])
            if kind in MOTION_KINDS:
                path = self._path(k, start)
                if path.length / self.p.blu < MIN_DELTA_BLU:
                    continue
                return path.axis_dirs()[0]
            if kind in (Kind.END, Kind.STOP):
                return None
        return None

    def next_ops(self):
        """The ops of the next block, or None when the blocks are used up."""
        if self.i >= self.n:
            return None
        j = self.i
        self.i += 1
        b = self.blocks[j]
        kind = int(b["kind"])
        line = int(b["line"])
        if kind in MOTION_KINDS:
            return self._motion_ops(j, b, kind, line)
        if kind == Kind.DWELL:
            op = O.Op(O.DWELL, line, j)
            op.samples = max(0, math.ceil(float(b["p"]) * self.p.sample_hz - 1e-9))
            op.event = ("dwell", line, float(b["p"]))
            op.block_end = True
            return [op]
        if kind in (Kind.STOP, Kind.OPTIONAL_STOP, Kind.TOOL_CHANGE):
            op = O.Op(O.STOP, line, j)       # M6 is a manual tool change: a stop until Cycle Start
            op.optional = kind == Kind.OPTIONAL_STOP
            op.event = ("tool", line, float(b["p"])) if kind == Kind.TOOL_CHANGE else \
                ("optional_stop" if op.optional else "stop", line, 0.0)
            return [op]
        if kind == Kind.END:
            op = O.Op(O.END, line, j)
            op.event = ("end", line, 0.0)
            self.i = self.n                  # M2/M30 ends the program
            return [op]
        if kind == Kind.PATH_MODE:
            self._set_path_mode(b)
            return []
        name = _EVENT_NAMES.get(kind)
        if name is None:
            return []                        # OFFSETS: positions are already absolute
        p = float(b["p"])
        if kind == Kind.SPINDLE:
            p = p * int(b["direction"])      # signed rpm: + M3, - M4, 0 off
        op = O.Op(O.EVENT, line, j)
        op.event = (name, line, p)
        return [op]

    def _set_path_mode(self, b) -> None:
        """G61.1 / G61 / G64 [P [Q]]: the mode of the moves that follow.

        G64 without P or Q: the profile's P and Q (LinuxCNC takes Q = P when only P is
        given; not here: merged moves left the corpus programs' P + Q, see docs/decisions.md).
        """
        code = round(float(b["p"]) * 10)
        self.path_mode = {611: 0, 610: 1, 640: 2}[code]
        self.tol, self.q = path_tolerances(self.p, code, float(b["center"][0]), float(b["center"][1]))

    def _motion_ops(self, j, b, kind, line):
        start = self.pos
        path = self._path(j, start)
        self._next_path = None
        if path.length / self.p.blu < MIN_DELTA_BLU:
            return []                        # no move: the next block starts from here
        self.pos = tuple(path.end)
        feed = self.p.feed_for(kind, float(b["feed"]), path)
        rate = self.p.rate_blu(feed)
        pieces = arc_pieces(path, self.p.backlash) if self.takeup is not None else [path]
        out = []
        after = None
        takeup = self.takeup
        if takeup is not None and any(bl > 0 for bl in self.p.backlash):
            after = self._lookahead_dirs(j, self.pos)
        rest = path.length
        for k, piece in enumerate(pieces):
            if takeup is not None:
                d0, d1 = piece.axis_dirs()
                t = takeup.before_move(d0, after if k == 0 else None)
                if t is not None:
                    out.append(takeup_op(self.p, line, j, t, rest))
                takeup.after_move(d1)
            op = O.Op(O.MOVE, line, j)
            op.path = piece
            op.length_blu = piece.length / self.p.blu
            op.rate_blu = rate
            op.is_rapid = kind == Kind.RAPID
            op.mode, op.tol, op.q = self.path_mode, self.tol, self.q
            rest -= piece.length
            op.rest_after = max(rest, 0.0) if k < len(pieces) - 1 else 0.0
            out.append(op)
        out[-1].block_end = True
        return out


def path_tolerances(params, code: int, p: float, q: float):
    """(P, Q) of a PATH_MODE block: given values, else the profile's."""
    if code != 640:
        return params.path_tolerance, params.naive_cam_tolerance
    return (p if p >= 0.0 else params.path_tolerance), (q if q >= 0.0 else params.naive_cam_tolerance)


def arc_pieces(path, backlash):
    """A path cut where an axis with backlash reverses inside it (arcs at quadrant points)."""
    if not isinstance(path, ArcPath):
        return [path]
    cuts = [u for u in path.quadrant_splits() if backlash[_reversing_axis(path, u)] > 0]
    if not cuts:
        return [path]
    us = [0.0] + cuts + [1.0]
    return [O.SubPath(path, us[k], us[k + 1]) for k in range(len(us) - 1)]


def _reversing_axis(path: ArcPath, u: float) -> int:
    """At angle k*pi/2 the in-plane axis whose tangent component vanishes: a at 0/pi, else b."""
    a, b, _ = path.axes
    k = round((path.theta0 + path.sweep * u) / (math.pi / 2))
    return a if k % 2 == 0 else b


def takeup_op(params, line, j, offsets, rest):
    """A takeup move from one backlash offset to another (the path stands still)."""
    frm, to = offsets
    op = O.Op(O.TAKEUP, line, j)
    op.path = LinePath(frm, to)
    op.comp_from, op.comp_to = frm, to
    op.length_blu = op.path.length / params.blu
    op.rate_blu = params.rate_blu(params.profile.backlash_takeup_feed)
    op.rest_after = rest                 # the block's whole path is still to go
    return op

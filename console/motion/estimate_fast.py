"""Vectorised sample count for whole programs: the same float operations as the planner, in numpy.

Lines, rapids and arcs (and the arcs' pieces where a takeup cuts them) are planned as
arrays (eqs 3.1-3.8 elementwise, in the same order of operations as trapezoid.plan,
so the counts are identical); arc geometry comes from arc_arrays (ArcPath's own
float operations on arrays) and takeups from TakeupTracker's rules as arrays.
Returns None when a program has a move shorter than trapezoid.MIN_DELTA_BLU but not
zero (the scalar path then handles where the next block starts) or arcs of so many
turns that their quadrant cuts do not fit in arrays.

Contract: not an entry point. `motion.estimate_time_s` is the only one; it
tries this and falls back to the scalar walk in estimate.py. Both must give
exactly the planner's sample count (tests/motion/test_motion_estimate.py
compares the three, tests/motion/test_motion_estimate_fast.py this and the
scalar walk on larger programs); change the planner first, then both counters."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from console.gcode.canon import Kind
from console.motion import trapezoid as T
from console.motion.arc_arrays import ArcArrays, signs
from console.motion.path import LinePath
from console.motion.stream import LOOKAHEAD_BLOCKS


def plan_counts(delta, rate, acl: float, dcl: float) -> np.ndarray:
    """trapezoid.plan(...).samples for arrays of DELTA and RATE (0 where there is no move).

    The 90% cuts repeat only on the moves that still need one (the same multiplications
    as the scalar loop, so the same RATE), not on the whole array.
    """
    delta = np.asarray(delta, dtype=np.float64)
    rate = np.array(rate, dtype=np.float64)
    ok = (delta >= T.MIN_DELTA_BLU) & (rate >= T.MIN_RATE_BLU)
    rate = np.where(ok, rate, 1.0)
    n1, s1, area2 = _phases(delta, rate, acl, dcl)
    act = np.flatnonzero(ok & (area2 < 0.0))
    reductions = 0
    while len(act) and reductions < T.MAX_REDUCTIONS:
        reductions += 1                  # every move still active has been cut this many times
        r = rate[act] * T.FEED_REDUCTION
        rate[act] = r
        n1a, s1a, a2a = _phases(delta[act], r, acl, dcl)
        n1[act], s1[act], area2[act] = n1a, s1a, a2a
        act = act[a2a < 0.0]
    area2 = np.maximum(area2, 0.0)
    pt2 = area2 / rate
    n2 = np.floor(pt2 + 1e-12)
    remaining = delta - s1 - n2 * rate
    area3m = remaining + 0.5 * rate
    dclmod = 0.5 * rate * rate / area3m
    with np.errstate(divide="ignore", invalid="ignore"):
        pt3mod = rate / dclmod
        n3 = np.maximum(np.floor(pt3mod + 1e-12), 1.0)
    total = n1 + n2 + n3
    return np.where(ok, total, 0.0).astype(np.int64)


def _phases(delta, rate, acl: float, dcl: float):
    """trapezoid._phases elementwise: (n1, s1, area2)."""
    pt1 = rate / acl
    pt3 = rate / dcl
    area3 = 0.5 * pt3 * rate
    n1 = np.maximum(np.ceil(pt1 - 1e-9), 1.0)
    s1 = acl * n1 * (n1 - 1) / 2.0
    return n1, s1, delta - s1 - area3 - 0.5 * rate


@dataclass(frozen=True)
class TakeupState:
    """TakeupTracker's state between windows of one program: last direction and last takeup's, per axis."""

    last: tuple = (1, 1, 1)
    took: tuple = (1, 1, 1)         # the offset is backlash.offset_for(took)


@dataclass(frozen=True)
class Window:
    samples: int                    # of the committed blocks (dwells included)
    info: tuple                     # motion_info of the committed blocks, indices into the window
    takeup: TakeupState             # after the committed blocks
    pos: tuple                      # where the next block starts
    ended: bool                     # an M2/M30 among the committed blocks


def fast_count(params, blocks, start):
    """(samples, motion_info) for an uninterrupted run, or None to use the scalar path.

    motion_info = (motion block indices, their start points, samples after each block,
    end directions per axis) for the offset-mode tail.
    """
    got = count_window(params, blocks, start)
    return None if got is None else (got.samples, got.info)


def count_window(params, blocks, start, takeup_state: TakeupState = TakeupState(), commit: int | None = None,
                 with_info: bool = True):
    """Window of the first `commit` blocks (all by default), or None to use the scalar path.

    The blocks after `commit` are read only as the takeup look-ahead of the committed ones, so a
    program fed window by window, each from the state and position the last one ended with and
    holding back LOOKAHEAD_BLOCKS blocks for the next, counts exactly as the whole program does.
    with_info=False: the window's info is empty (only the offset mode's tail reads it).
    """
    kind = np.asarray(blocks["kind"]).astype(np.int64)
    ends_at = np.nonzero(kind == int(Kind.END))[0]
    n = int(ends_at[0]) if len(ends_at) else len(kind)
    commit = len(kind) if commit is None else commit
    ended = bool(len(ends_at)) and n < commit
    commit = min(commit, n)
    kind = kind[:n]
    end = np.asarray(blocks["end"][:n], dtype=np.float64)
    feed = np.asarray(blocks["feed"][:n], dtype=np.float64)
    midx = np.nonzero(kind <= int(Kind.ARC))[0]
    starts = np.empty((len(midx), 3))
    if len(midx):
        starts[0] = start
        starts[1:] = end[midx[:-1]]
    mend = end[midx]
    mkind = kind[midx]
    d = mend - starts
    length = np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2])    # LinePath
    is_arc = mkind == int(Kind.ARC)
    arc_rows = np.flatnonzero(is_arc)
    arcs = None
    if len(arc_rows):
        rows = midx[arc_rows]           # field by field: indexing the whole records copies every field
        arcs = ArcArrays(starts[arc_rows], mend[arc_rows], np.asarray(blocks["center"][rows], dtype=np.float64),
                         blocks["plane"][rows], blocks["direction"][rows], blocks["turns"][rows])
        length[arc_rows] = arcs.length
    blu = params.blu
    lblu = length / blu
    if np.any((lblu < T.MIN_DELTA_BLU) & (length > 0.0)):
        return None
    real = lblu >= T.MIN_DELTA_BLU
    rate = _rates(params, mkind, feed[midx], d, length, is_arc, arcs, arc_rows)
    with np.errstate(divide="ignore", invalid="ignore"):
        dcos = np.where(length[:, None] > 0, d / np.where(length > 0, length, 1.0)[:, None], 0.0)
    sdir = signs(dcos)
    end_dirs = sdir.copy()
    takeup = params.mode == "takeup" and any(b > 0 for b in params.backlash)
    pieces = _pieces(params, arcs, arc_rows, real, sdir, length, takeup)
    if pieces is None:
        return None
    owner, piece_len, d0, d1 = pieces
    per = _sum_by(owner, plan_counts(piece_len / blu, rate[owner], params.acl_blu, params.dcl_blu), len(midx))
    if arcs is not None and params.mode == "offset" and with_info:     # only the offset tail needs where arcs end
        cuts = arcs.quadrant_cuts()
        if cuts is None:
            return None
        end_dirs[arc_rows] = arcs.end_dirs(cuts)
    rows_c = int(np.searchsorted(midx, commit))     # committed motion rows
    if takeup:
        more, takeup_state = _takeup_samples(params, kind, midx, real, sdir, owner, d0, d1, takeup_state,
                                             int(np.searchsorted(owner, rows_c)))
        per += more
    per = np.where(real, per, 0)[:rows_c]
    dwell = kind[:commit] == int(Kind.DWELL)
    dw = np.zeros(commit, dtype=np.int64)
    if dwell.any():
        p = np.asarray(blocks["p"][:commit], dtype=np.float64)
        dw[dwell] = [dwell_samples(float(v), params.sample_hz) for v in p[dwell]]
    total = int(per.sum()) + int(dw.sum())
    info = _info(midx, rows_c, real, starts, per, dw, end_dirs) if with_info else ()
    pos = tuple(float(v) for v in mend[rows_c - 1]) if rows_c else tuple(start)
    return Window(total, info, takeup_state, pos, ended)


def _info(midx, rows_c, real, starts, per, dw, end_dirs) -> tuple:
    """Window.info: the committed motion blocks, their starts, samples done when each ends (dwells
    before it included) and end directions (the offset-mode tail)."""
    midx_c = midx[:rows_c]
    after = np.cumsum(per) + np.cumsum(dw)[midx_c]
    keep = real[:rows_c]
    return midx_c[keep], starts[:rows_c][keep], after[keep], np.where(keep[:, None], end_dirs[:rows_c], 0)[keep]


def _pieces(params, arcs, arc_rows, real, sdir, length, takeup):
    """(owner row, length, start dirs, end dirs) of every piece of every real move, in program order.

    A line is one piece; an arc is one piece, or with takeups (stream.arc_pieces) cut
    where an axis with backlash reverses. None: too many cuts for arrays.
    """
    n_pieces = np.ones(len(sdir), dtype=np.int64)
    cut_arc = cut_u = np.zeros(0)
    if arcs is not None and takeup:
        cuts = arcs.quadrant_cuts()
        if cuts is None:
            return None
        cut_arc, cut_u = cuts
        bl = np.asarray(params.backlash) > 0
        keep = bl[arcs.reversing_axis(cut_arc, cut_u)] & real[arc_rows[cut_arc]]
        cut_arc, cut_u = cut_arc[keep], cut_u[keep]
        n_pieces[arc_rows] += np.bincount(cut_arc, minlength=len(arcs))
    count = np.where(real, n_pieces, 0)
    owner = np.repeat(np.arange(len(sdir)), count)
    first = np.cumsum(count) - count                 # index of each row's first piece
    d0 = sdir[owner].copy()
    d1 = d0.copy()
    piece_len = length[owner]
    if arcs is None:
        return owner, piece_len, d0, d1
    is_arc_row = np.zeros(len(sdir), dtype=np.int64) - 1
    is_arc_row[arc_rows] = np.arange(len(arc_rows))
    arc_of = is_arc_row[owner]
    line_p = arc_of < 0
    # piece bounds u0..u1: 0, the cuts, 1 (SubPath(parent, u0, u1); an uncut arc is the parent itself)
    u0 = np.zeros(len(owner))
    u1 = np.ones(len(owner))
    if len(cut_u):
        at = first[arc_rows[cut_arc]] + _rank(cut_arc)     # the piece each cut starts
        u0[at + 1] = cut_u
        u1[at] = cut_u
    ap = np.flatnonzero(~line_p)
    arc_i = arc_of[ap]
    du = u1[ap] - u0[ap]
    cut = n_pieces[owner[ap]] > 1
    piece_len[ap] = np.where(cut, arcs.length[arc_i] * du, arcs.length[arc_i])
    lo, hi = np.where(cut, u0[ap] + du * 0.0, 0.0), np.where(cut, u0[ap] + du * 1.0, 1.0)
    d0[ap], d1[ap] = arcs.axis_dirs(arc_i, lo, hi)
    if takeup:          # the look-ahead reads an arc's start as path.axis_dirs()[0]: the tangent at u = 1e-6
        real_arcs = np.flatnonzero(real[arc_rows])
        head = first[arc_rows[real_arcs]]                  # each real arc's first piece
        same = u1[head] * 1e-3 >= 1e-6                    # its d0 was taken at 0 + 1e-6 too
        sdir[arc_rows[real_arcs[same]]] = d0[head[same]]
        other = real_arcs[~same]
        sdir[arc_rows[other]] = arcs.dirs_at(other, np.full(len(other), 1e-6))
    return owner, piece_len, d0, d1


def _rank(group: np.ndarray) -> np.ndarray:
    """0, 1, 2, ... within each run of equal values of a sorted array."""
    idx = np.arange(len(group))
    starts = np.flatnonzero(np.r_[True, group[1:] != group[:-1]])
    return idx - np.repeat(starts, np.diff(np.r_[starts, len(group)]))


def dwell_samples(seconds: float, sample_hz: float) -> int:
    """Samples of a dwell, as the op stream counts them."""
    return max(0, math.ceil(seconds * sample_hz - 1e-9))


def _rates(params, mkind, feed, d, length, is_arc, arcs, arc_rows) -> np.ndarray:
    """MotionParams.feed_for and rate_blu, elementwise (an arc: its in-plane axes' limits)."""
    prof = params.profile
    is_rapid = mkind == int(Kind.RAPID)
    if params.dialect != "ngc":           # as MotionParams.feed_for
        rapid = np.where(feed > 0, feed, prof.rapid_feed)
    else:
        rapid = np.full(len(feed), float(prof.rapid_feed))
    r = np.where(is_rapid, rapid, np.minimum(feed, prof.max_feed))
    safe = np.where(length > 0, length, 1.0)
    for i, lim in enumerate(params.axis_max_feed):
        if lim <= 0:
            continue
        c = np.abs(d[:, i] / safe)
        line_lim = np.where(c > 1e-12, lim / np.where(c > 1e-12, c, 1.0), np.inf)
        if arcs is not None:
            line_lim[arc_rows] = np.where((arcs.a == i) | (arcs.b == i), lim / 1.0, np.inf)
        r = np.minimum(r, line_lim)
    return r / 60.0 * params.period_s / params.blu


def _plan_samples(params, delta_blu: float, rate_blu: float) -> int:
    trap = T.plan(delta_blu, rate_blu, params.acl_blu, params.dcl_blu)
    return 0 if trap is None else trap.samples


def _takeup_samples(params, kinds, midx, real, sdir, owner, d0, d1, state: TakeupState, n_committed: int):
    """Samples of the takeup moves before each motion block: TakeupTracker's rules as arrays.

    Per axis the tracker's last direction is the latest non-zero value of the
    sequence (effective start direction, end direction) over the pieces, so a
    forward fill finds it; a takeup happens where the effective start direction
    differs from it. The effective start direction is the piece's own, or, for
    an axis idle in a block's first piece, the look-ahead block's (Fig. 3.8).
    The offset itself moves only on the axes whose previous takeup went the
    other way (an arc piece can reverse an axis without one).
    Returns (samples per motion row, the state after the first n_committed pieces).
    """
    n = len(kinds)
    rows = np.nonzero(real)[0]                    # real motion blocks (rows of midx)
    raw = midx[rows]
    # look-ahead: the next real motion block within LOOKAHEAD_BLOCKS raw blocks, no M0/M2 in between
    nxt = np.arange(1, len(raw) + 1)              # searchsorted(raw, raw + 1): raw strictly increases
    has = nxt < len(raw)
    m = np.where(has, raw[np.minimum(nxt, len(raw) - 1)], n)
    stops = np.cumsum((kinds == int(Kind.END)) | (kinds == int(Kind.STOP)))
    mm = np.minimum(m, n) - 1
    blocked = stops[np.maximum(mm, 0)] - stops[raw] > 0
    ok = has & (m <= raw + LOOKAHEAD_BLOCKS) & ~blocked
    after = np.where(ok[:, None], sdir[rows[np.minimum(nxt, len(raw) - 1)]], 0)
    after_of_row = np.zeros((len(sdir), 3), dtype=np.int8)
    after_of_row[rows] = after
    first = np.r_[True, owner[1:] != owner[:-1]] if len(owner) else np.zeros(0, dtype=bool)
    eff = np.where((d0 == 0) & first[:, None], after_of_row[owner], d0)
    # interleave (eff, d1) per piece, forward-fill the non-zero values from the initial +1
    seq = np.empty((2 * len(owner) + 1, 3), dtype=np.int8)
    seq[0] = state.last
    seq[1::2] = eff
    seq[2::2] = d1
    last = _ffill_nonzero(seq)
    has_bl = np.asarray([b > 0 for b in params.backlash])
    take = (eff != 0) & (eff != last[0:-1:2]) & has_bl
    took = np.empty((len(owner) + 1, 3), dtype=np.int8)
    took[0] = state.took                          # at the start: taken up in + (backlash.offset_for)
    took[1:] = np.where(take, eff, 0)
    took = _ffill_nonzero(took)
    moved = take & (eff != took[:-1])
    subset = moved[:, 0] * 1 + moved[:, 1] * 2 + moved[:, 2] * 4
    takeup_rate = params.rate_blu(params.profile.backlash_takeup_feed)
    cost = np.zeros(8, dtype=np.int64)
    for sub in range(1, 8):
        d = [params.backlash[i] if sub >> i & 1 else 0.0 for i in range(3)]
        length = LinePath((0.0, 0.0, 0.0), d).length / params.blu
        cost[sub] = _plan_samples(params, length, takeup_rate)
    after_state = TakeupState(tuple(int(v) for v in last[2 * n_committed]), tuple(int(v) for v in took[n_committed]))
    return _sum_by(owner, cost[subset], len(midx)), after_state


def _sum_by(owner: np.ndarray, values: np.ndarray, n: int) -> np.ndarray:
    """Integer sums of values per owner (bincount's float64 sums are exact below 2**53 samples)."""
    return np.rint(np.bincount(owner, weights=values, minlength=n)).astype(np.int64)


def _ffill_nonzero(seq: np.ndarray) -> np.ndarray:
    """Each row's latest non-zero value per column (rows of zeros keep the one before)."""
    cols = np.ascontiguousarray(seq.T)              # a column at a time, each contiguous
    out = np.empty_like(cols)
    rows = np.arange(len(seq), dtype=np.int32)
    for c, col in enumerate(cols):
        idx = np.where(col != 0, rows, 0)
        np.maximum.accumulate(idx, out=idx)
        np.take(col, idx, out=out[c])
    return out.T

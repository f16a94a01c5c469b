"""Vectorised sample count for whole programs: the same float operations as the planner, in numpy.

Lines and rapids are planned as arrays (eqs 3.1-3.8 elementwise, in the same
order of operations as trapezoid.plan, so the counts are identical); arcs and
backlash takeups go through the planner's own scalar code. Returns None when a
program has a move shorter than trapezoid.MIN_DELTA_BLU but not zero (the
scalar path then handles where the next block starts).

Contract: not an entry point. `motion.estimate_time_s` is the only one; it
tries this and falls back to the scalar walk in estimate.py. Both must give
exactly the planner's sample count (tests/motion/test_motion_estimate.py
compares the three); change the planner first, then both counters.
"""

from __future__ import annotations

import math

import numpy as np

from console.gcode.canon import Kind
from console.motion import trapezoid as T
from console.motion.path import LinePath, end_dirs_of, path_of
from console.motion.stream import LOOKAHEAD_BLOCKS, arc_pieces


def plan_counts(delta, rate, acl: float, dcl: float) -> np.ndarray:
    """trapezoid.plan(...).samples for arrays of DELTA and RATE (0 where there is no move)."""
    delta = np.asarray(delta, dtype=np.float64)
    rate = np.array(rate, dtype=np.float64)
    ok = (delta >= T.MIN_DELTA_BLU) & (rate >= T.MIN_RATE_BLU)
    rate = np.where(ok, rate, 1.0)
    red = np.zeros(len(delta), dtype=np.int64)
    while True:
        pt1 = rate / acl
        pt3 = rate / dcl
        area3 = 0.5 * pt3 * rate
        n1 = np.maximum(np.ceil(pt1 - 1e-9), 1.0)
        s1 = acl * n1 * (n1 - 1) / 2.0
        area2 = delta - s1 - area3 - 0.5 * rate
        need = ok & (area2 < 0.0) & (red < T.MAX_REDUCTIONS)
        if not need.any():
            break
        rate = np.where(need, rate * T.FEED_REDUCTION, rate)
        red += need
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


def fast_count(params, blocks, start):
    """(samples, motion_info) for an uninterrupted run, or None to use the scalar path.

    motion_info = (motion block indices, their start points, samples after each block,
    end directions per axis) for the offset-mode tail.
    """
    kind = np.asarray(blocks["kind"]).astype(np.int64)
    ends_at = np.nonzero(kind == int(Kind.END))[0]
    n = int(ends_at[0]) if len(ends_at) else len(kind)
    kind = kind[:n]
    end = np.asarray(blocks["end"][:n], dtype=np.float64)
    feed = np.asarray(blocks["feed"][:n], dtype=np.float64)
    is_motion = kind <= int(Kind.ARC)
    midx = np.nonzero(is_motion)[0]
    starts = np.empty((len(midx), 3))
    if len(midx):
        starts[0] = start
        starts[1:] = end[midx[:-1]]
    mend = end[midx]
    mkind = kind[midx]
    d = mend - starts
    length = np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2])    # LinePath
    is_arc = mkind == int(Kind.ARC)
    arcs = {}
    for k in np.nonzero(is_arc)[0]:
        b = blocks[int(midx[k])]
        path = path_of(int(Kind.ARC), tuple(starts[k]), tuple(mend[k]), b["center"], int(b["plane"]),
                       int(b["direction"]), int(b["turns"]))
        arcs[int(k)] = path
        length[k] = path.length
    blu = params.blu
    lblu = length / blu
    if np.any((lblu < T.MIN_DELTA_BLU) & (length > 0.0)):
        return None
    rate = _rates(params, mkind, feed[midx], d, length, is_arc)
    real = lblu >= T.MIN_DELTA_BLU
    per = plan_counts(np.where(is_arc, 0.0, lblu), rate, params.acl_blu, params.dcl_blu)
    with np.errstate(divide="ignore", invalid="ignore"):
        dcos = np.where(length[:, None] > 0, d / np.where(length > 0, length, 1.0)[:, None], 0.0)
    sdir = np.where(dcos > 1e-12, 1, np.where(dcos < -1e-12, -1, 0))
    end_dirs = sdir.copy()
    takeup = params.mode == "takeup" and any(b > 0 for b in params.backlash)
    offset = params.mode == "offset"
    owner, lengths, rates = [], [], []          # every arc piece, planned together below
    arc_kind = int(Kind.ARC)
    for k, path in arcs.items():
        if not real[k]:
            continue
        r = params.rate_blu(params.feed_for(arc_kind, float(feed[midx[k]]), path))
        pieces = arc_pieces(path, params.backlash) if takeup else [path]
        arcs[k] = pieces
        for pc in pieces:
            owner.append(k), lengths.append(pc.length / blu), rates.append(r)
        if offset:                              # only the offset tail needs where arcs end
            end_dirs[k] = end_dirs_of(path)
        if takeup:                              # only the look-ahead needs where arcs start
            sdir[k] = path.axis_dirs()[0]
    if owner:
        counts = plan_counts(lengths, rates, params.acl_blu, params.dcl_blu)
        arc_rows = np.asarray(owner, dtype=np.int64)
        per[np.unique(arc_rows)] = 0
        np.add.at(per, arc_rows, counts)
    if takeup:
        per = per + _takeup_samples(params, kind, midx, real, sdir, arcs)
    per = np.where(real, per, 0)
    dwell = kind == int(Kind.DWELL)
    dw = np.zeros(n, dtype=np.int64)
    if dwell.any():
        p = np.asarray(blocks["p"][:n], dtype=np.float64)
        dw[dwell] = [dwell_samples(float(v), params.sample_hz) for v in p[dwell]]
    # samples done when each motion block ends, dwells before it included (offset-mode tail)
    after = np.cumsum(per) + np.cumsum(dw)[midx]
    total = int(per.sum()) + int(dw.sum())
    keep = real
    info = (midx[keep], starts[keep], after[keep], np.where(real[:, None], end_dirs, 0)[keep])
    return total, info


def dwell_samples(seconds: float, sample_hz: float) -> int:
    """Samples of a dwell, as the op stream counts them."""
    return max(0, math.ceil(seconds * sample_hz - 1e-9))


def _rates(params, mkind, feed, d, length, is_arc) -> np.ndarray:
    """MotionParams.feed_for and rate_blu, elementwise."""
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
        r = np.where(is_arc, r, np.minimum(r, line_lim))
    return r / 60.0 * params.period_s / params.blu      # arcs are redone by the scalar path


def _plan_samples(params, delta_blu: float, rate_blu: float) -> int:
    trap = T.plan(delta_blu, rate_blu, params.acl_blu, params.dcl_blu)
    return 0 if trap is None else trap.samples


def _takeup_samples(params, kinds, midx, real, sdir, arcs) -> np.ndarray:
    """Samples of the takeup moves before each motion block: TakeupTracker's rules as arrays.

    Per axis the tracker's last direction is the latest non-zero value of the
    sequence (effective start direction, end direction) over the pieces, so a
    forward fill finds it; a takeup happens where the effective start direction
    differs from it. The effective start direction is the piece's own, or, for
    an axis idle in a block's first piece, the look-ahead block's (Fig. 3.8).
    """
    n = len(kinds)
    rows = np.nonzero(real)[0]                    # real motion blocks (rows of midx)
    raw = midx[rows]
    # look-ahead: the next real motion block within LOOKAHEAD_BLOCKS raw blocks, no M0/M2 in between
    nxt = np.searchsorted(raw, raw + 1)
    has = nxt < len(raw)
    m = np.where(has, raw[np.minimum(nxt, len(raw) - 1)], n)
    stops = np.cumsum((kinds == int(Kind.END)) | (kinds == int(Kind.STOP)))
    mm = np.minimum(m, n) - 1
    blocked = stops[np.maximum(mm, 0)] - stops[raw] > 0
    ok = has & (m <= raw + LOOKAHEAD_BLOCKS) & ~blocked
    after = np.where(ok[:, None], sdir[rows[np.minimum(nxt, len(raw) - 1)]], 0)
    # pieces: (owner row, first?, d0, d1); a line is one piece, an arc its cuts
    sd = sdir[rows]
    count = np.ones(len(rows), dtype=np.int64)
    arc_rows = [(r_i, arcs[k]) for r_i, k in enumerate(rows.tolist()) if k in arcs]
    for r_i, pieces in arc_rows:
        count[r_i] = len(pieces)
    owner = np.repeat(np.arange(len(rows)), count)
    start_of = np.cumsum(count) - count
    first = np.zeros(len(owner), dtype=bool)
    first[start_of] = True
    d0 = sd[owner].astype(np.int64)
    d1 = d0.copy()
    for r_i, pieces in arc_rows:
        for i, pc in enumerate(pieces):
            d0[start_of[r_i] + i], d1[start_of[r_i] + i] = pc.axis_dirs()
    eff = np.where((d0 == 0) & first[:, None], after[owner], d0)
    # interleave (eff, d1) per piece, forward-fill the non-zero values from the initial +1
    seq = np.empty((2 * len(owner) + 1, 3), dtype=np.int64)
    seq[0] = 1
    seq[1::2] = eff
    seq[2::2] = d1
    idx = np.where(seq != 0, np.arange(len(seq))[:, None], 0)
    last = np.take_along_axis(seq, np.maximum.accumulate(idx, axis=0), axis=0)
    has_bl = np.asarray([b > 0 for b in params.backlash])
    take = (eff != 0) & (eff != last[0:-1:2]) & has_bl
    # the offset moves only where the direction of the axis's previous takeup differs
    tk = np.empty((len(owner) + 1, 3), dtype=np.int64)
    tk[0] = 1
    tk[1:] = np.where(take, eff, 0)
    tidx = np.where(tk != 0, np.arange(len(tk))[:, None], 0)
    prev = np.take_along_axis(tk, np.maximum.accumulate(tidx, axis=0), axis=0)[:-1]
    moved = take & (eff != prev)
    any_take = take.any(axis=1)
    subset = np.where(any_take, moved[:, 0] * 1 + moved[:, 1] * 2 + moved[:, 2] * 4, 0)
    takeup_rate = params.rate_blu(params.profile.backlash_takeup_feed)
    cost = np.zeros(8, dtype=np.int64)
    for sub in range(1, 8):
        d = [params.backlash[i] if sub >> i & 1 else 0.0 for i in range(3)]
        length = LinePath((0.0, 0.0, 0.0), d).length / params.blu
        cost[sub] = _plan_samples(params, length, takeup_rate)
    out = np.zeros(len(midx), dtype=np.int64)
    np.add.at(out, rows[owner], cost[subset])
    return out

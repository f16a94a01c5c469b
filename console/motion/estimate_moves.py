"""The blended estimate's move table: the program's moves as arrays, their rates, takeups, path modes and merges.

estimate_blend.py builds the pieces (lines, corner blends, fillets, arcs) and
their two passes from this table; the planner does the same sample by sample.
"""

from __future__ import annotations

import numpy as np

from console.gcode.canon import Kind
from console.motion.estimate_fast import dwell_samples
from console.motion.lookahead import G64
from console.motion.naive_cam import extends
from console.motion.path import path_of
from console.motion.stream import LOOKAHEAD_BLOCKS, arc_pieces, path_tolerances, takeup_op
from console.motion.trapezoid import MIN_DELTA_BLU

BREAKS = (Kind.DWELL, Kind.SPINDLE, Kind.COOLANT, Kind.TOOL_CHANGE, Kind.STOP, Kind.OPTIONAL_STOP, Kind.END)


def moves(params, blocks, start) -> dict:
    """Arrays of the program's moves (length >= MIN_DELTA_BLU) with mode, tolerance and run breaks."""
    kind = np.asarray(blocks["kind"]).astype(np.int64)
    ends = np.nonzero(kind == int(Kind.END))[0]
    n = int(ends[0]) + 1 if len(ends) else len(kind)
    kind = kind[:n]
    end = np.asarray(blocks["end"][:n], dtype=np.float64)
    motion = kind <= int(Kind.ARC)
    midx = np.nonzero(motion)[0]
    starts = np.empty((len(midx), 3))
    if len(midx):
        starts[0] = start
        starts[1:] = end[midx[:-1]]
    mend = end[midx]
    d = mend - starts
    length = np.sqrt((d * d).sum(axis=1))
    mkind = kind[midx]
    arcs = {}
    for k in np.nonzero(mkind == int(Kind.ARC))[0]:
        b = blocks[int(midx[k])]
        arcs[int(k)] = path_of(int(Kind.ARC), tuple(starts[k]), tuple(mend[k]), b["center"], int(b["plane"]),
                               int(b["direction"]), int(b["turns"]))
        length[k] = arcs[int(k)].length
    mode, tol, q = _path_modes(params, blocks, kind)
    # a stop-like block between two moves (or before the first) ends the run
    breaks = np.cumsum(np.isin(kind, [int(k) for k in BREAKS]))
    before = np.concatenate(([0], breaks[midx[:-1]])) if len(midx) else np.zeros(0, dtype=np.int64)
    brk = breaks[midx] - before > 0
    dwell = sum(dwell_samples(float(blocks["p"][i]), params.sample_hz)
                for i in np.nonzero(kind == int(Kind.DWELL))[0])
    keep = length / params.blu >= MIN_DELTA_BLU
    # a skipped move (too short) carries its break to the next kept move
    if not keep.all():
        carried = np.cumsum(brk)
        kept_at = np.nonzero(keep)[0]
        prev = np.concatenate(([0], carried[kept_at[:-1]]))
        brk_k = carried[kept_at] - prev > 0
    else:
        kept_at = np.arange(len(midx))
        brk_k = brk
    mode_k, tol_k, q_k = mode[midx][kept_at], tol[midx][kept_at], q[midx][kept_at]
    chg = np.ones(len(kept_at), dtype=bool)
    chg[1:] = (mode_k[1:] != mode_k[:-1]) | (tol_k[1:] != tol_k[:-1]) | (q_k[1:] != q_k[:-1])
    rate = _rates_of(params, mkind, blocks, midx, d, length, arcs, kept_at)
    return {"n": len(kept_at), "raw": midx[kept_at], "starts": starts[kept_at], "ends": mend[kept_at], "d": d[kept_at],
            "length": length[kept_at], "lblu": length[kept_at] / params.blu, "rate": rate,
            "rapid": mkind[kept_at] == int(Kind.RAPID), "mode": mode_k, "tol": tol_k, "q": q_k,
            "brk": brk_k | chg, "arcs": renumber(arcs, kept_at),
            "dwell": dwell}


def renumber(arcs: dict, rows) -> dict:
    """{position in rows: path} for the arcs whose row is in the sorted array `rows`."""
    if not arcs:
        return {}
    keys = np.fromiter(arcs, dtype=np.int64, count=len(arcs))
    at = np.searchsorted(rows, keys)
    ok = (at < len(rows)) & (rows[np.minimum(at, len(rows) - 1)] == keys)
    return {int(j): arcs[int(k)] for j, k in zip(at[ok], keys[ok])}


def _rates_of(params, mkind, blocks, midx, d, length, arcs, kept_at) -> np.ndarray:
    """MotionParams.feed_for and rate_blu: lines and rapids as arrays, arcs through feed_for itself."""
    prof = params.profile
    k = kept_at
    kinds = mkind[k]
    feed = np.asarray(blocks["feed"][midx[k]], dtype=np.float64)
    rapid = kinds == int(Kind.RAPID)
    quick = np.where(feed > 0, feed, prof.rapid_feed) if params.dialect != "ngc" else float(prof.rapid_feed)
    rate = np.where(rapid, quick, np.minimum(feed, prof.max_feed))
    c = np.abs(d[k] / np.where(length[k] > 0, length[k], 1.0)[:, None])
    for i, lim in enumerate(params.axis_max_feed):
        if lim > 0:
            rate = np.where(c[:, i] > 1e-12, np.minimum(rate, lim / np.maximum(c[:, i], 1e-300)), rate)
    rate = rate / 60.0 * params.period_s / params.blu
    for i in np.flatnonzero(kinds == int(Kind.ARC)):
        rate[i] = params.rate_blu(params.feed_for(int(Kind.ARC), float(feed[i]), arcs[int(k[i])]))
    return rate


def with_takeups(params, blocks, mv):
    """(moves cut where takeup moves stop the run, their samples): the op stream's takeups, as arrays.

    As OpStream: an arc is cut where an axis with backlash reverses (stream.arc_pieces); before
    each piece TakeupTracker's rule decides on a takeup: an axis whose first direction (an idle
    axis: the next move's, Fig. 3.8, on a block's first piece) differs from its last one. A
    takeup ends the run; its own samples are its trapezoid's, from the axes whose offset moves.
    """
    n = mv["n"]
    dcos = mv["d"] / np.where(mv["length"] > 0, mv["length"], 1.0)[:, None]
    sdir = np.where(dcos > 1e-12, 1, np.where(dcos < -1e-12, -1, 0))
    arcs = mv["arcs"]
    count = np.ones(n, dtype=np.int64)
    cut = {k: arc_pieces(path, params.backlash) for k, path in arcs.items()}
    for k, pieces in cut.items():
        count[k] = len(pieces)
        sdir[k] = arcs[k].axis_dirs()[0]
    rows = np.repeat(np.arange(n), count)
    at = np.cumsum(count) - count                   # each move's first piece
    first = np.zeros(len(rows), dtype=bool)
    first[at] = True
    d0, d1 = sdir[rows].copy(), sdir[rows].copy()
    paths = {}
    for k, pieces in cut.items():
        for i, pc in enumerate(pieces):
            paths[int(at[k]) + i] = pc
            d0[at[k] + i], d1[at[k] + i] = pc.axis_dirs()
    after = _lookahead(blocks, mv["raw"], sdir)
    eff = np.where((d0 == 0) & first[:, None], after[rows], d0)
    # the tracker's last direction per axis: the latest non-zero of (start, end) of every piece before
    seq = np.empty((2 * len(rows) + 1, 3), dtype=np.int64)
    seq[0], seq[1::2], seq[2::2] = 1, eff, d1
    last = _ffill(seq)[0:-1:2]
    has_bl = np.asarray(params.backlash) > 0
    take = (eff != 0) & (eff != last) & has_bl
    any_take = take.any(axis=1)
    # the offset moves on an axis only where its previous takeup went the other way
    tk = np.empty((len(rows) + 1, 3), dtype=np.int64)
    tk[0], tk[1:] = 1, np.where(take, eff, 0)
    moved = take & (eff != _ffill(tk)[:-1])
    subset = moved[:, 0] * 1 + moved[:, 1] * 2 + moved[:, 2] * 4
    samples = int(_takeup_costs(params)[subset[any_take]].sum())
    out = {key: (val[rows] if isinstance(val, np.ndarray) else val) for key, val in mv.items()}
    out.update(n=len(rows), brk=any_take | (first & mv["brk"][rows]), arcs=paths)
    out["length"] = out["length"].copy()
    for j, pc in paths.items():
        out["length"][j] = pc.length
    out["lblu"] = out["length"] / params.blu
    return out, samples


def _ffill(seq):
    """Each row's latest non-zero value per column (rows before the first non-zero keep theirs)."""
    idx = np.where(seq != 0, np.arange(len(seq))[:, None], 0)
    return np.take_along_axis(seq, np.maximum.accumulate(idx, axis=0), axis=0)


def _takeup_costs(params):
    """Samples of a takeup move by the axes whose offset moves (bit 0 x, 1 y, 2 z)."""
    cost = np.zeros(8, dtype=np.int64)
    for sub in range(1, 8):
        to = tuple(-params.backlash[i] if sub >> i & 1 else 0.0 for i in range(3))
        trap = takeup_op(params, 0, 0, ((0.0, 0.0, 0.0), to), 0.0).trap(params.acl_blu, params.dcl_blu)
        cost[sub] = trap.samples if trap is not None else 0
    return cost


def _lookahead(blocks, raw, sdir):
    """OpStream._lookahead_dirs per move: the next move's first directions within LOOKAHEAD_BLOCKS, no M0/M2 between."""
    kind = np.asarray(blocks["kind"]).astype(np.int64)
    stops = np.cumsum((kind == int(Kind.END)) | (kind == int(Kind.STOP)))
    out = np.zeros_like(sdir)
    if len(raw) > 1:
        ok = (raw[1:] - raw[:-1] <= LOOKAHEAD_BLOCKS) & (stops[raw[1:] - 1] == stops[raw[:-1]])
        out[:-1] = np.where(ok[:, None], sdir[1:], 0)
    return out


def _path_modes(params, blocks, kind):
    """op.mode, op.tol and op.q of every block (OpStream._set_path_mode, forward filled)."""
    n = len(kind)
    mode = np.full(n, params.path_mode, dtype=np.int64)
    tol = np.full(n, params.path_tolerance, dtype=np.float64)
    q = np.full(n, params.naive_cam_tolerance, dtype=np.float64)
    at = np.nonzero(kind == int(Kind.PATH_MODE))[0]
    if len(at) == 0:
        return mode, tol, q
    code = np.round(np.asarray(blocks["p"][at], dtype=np.float64) * 10).astype(np.int64)
    m = np.where(code == 611, 0, np.where(code == 610, 1, 2))
    pq = [path_tolerances(params, int(c), float(p), float(qq))
          for c, p, qq in zip(code, blocks["center"][at, 0], blocks["center"][at, 1])]
    idx = np.searchsorted(at, np.arange(n), side="right") - 1       # last PATH_MODE at or before
    has = idx >= 0
    mode[has] = m[idx[has]]
    tol[has] = np.array([t for t, _ in pq])[idx[has]]
    q[has] = np.array([v for _, v in pq])[idx[has]]
    return mode, tol, q


def merge(params, mv):
    """G64 Q: chains of feed lines merged as the look-ahead merges them (naive_cam.extends)."""
    cand = (mv["mode"] == G64) & (mv["q"] > 0.0) & ~mv["rapid"]
    cand[list(mv["arcs"])] = False
    if not cand.any():
        return mv
    starts, ends, rate, q = mv["starts"].tolist(), mv["ends"].tolist(), mv["rate"].tolist(), mv["q"].tolist()
    brk = mv["brk"].tolist()
    first, last = [], []
    chain = None                                    # first row of the chain being built
    for k in range(mv["n"]):
        if (chain is not None and cand[k] and not brk[k] and rate[k] == rate[chain]
                and extends(starts[chain], ends[chain:k], ends[k], q[k])):
            last[-1] = k
            continue
        first.append(k), last.append(k)
        chain = k if cand[k] else None
    if len(first) == mv["n"]:
        return mv
    first, last = np.asarray(first), np.asarray(last)
    out = {key: (val[first] if isinstance(val, np.ndarray) else val) for key, val in mv.items()}
    out["ends"] = mv["ends"][last]
    out["raw"] = mv["raw"][last]
    out["d"] = out["ends"] - out["starts"]
    merged = last > first
    out["length"] = np.where(merged, np.sqrt((out["d"] ** 2).sum(axis=1)), out["length"])
    out["lblu"] = out["length"] / params.blu
    row = {int(f): j for j, f in enumerate(first)}
    out["arcs"] = {row[k]: path for k, path in mv["arcs"].items()}
    out["n"] = len(first)
    return out

"""Run time of a blended program (G61 / G64) from junction speeds and per-piece trapezoids, as arrays.

The planner's look-ahead (lookahead.Run) plans each piece's end speed backward
from the next stop and follows it sample by sample. Here the same pieces (lines
shortened by corner arcs, the arcs, programmed arcs) and the same limits
(blend.Limits) are built for the whole program at once, and the two passes are
closed forms in v^2 (each a running minimum, one numpy call): backward
`w_j = min(c_j, w_(j+1) + 2 a L)`, forward `x_j = min(w_j, x_(j-1) + 2 a L)`.
Each piece then takes the continuous time of its trapezoid between its entry
and exit speeds. G61.1 moves, takeups and dwells are counted exactly as in the
exact-stop estimate. The result agrees with the planner's samples within the
tolerance tests/motion/test_motion_estimate_blend.py states, not exactly (the
planner's steps are whole samples).
"""

from __future__ import annotations

import numpy as np

from console.gcode.canon import Kind
from console.motion.blend import (CURVED_JUMP_SHARE, REVERSAL_RAD, TANGENT_RAD, Limits, end_tangent, start_tangent,
                                  turn_angle)
from console.motion.blend_arrays import blend_distances, blend_limits, jump_limits, line_limits, turn_angles
from console.motion.estimate_fast import dwell_samples, plan_counts
from console.motion.fillet import line_arc, planar
from console.motion.lookahead import G64, PLAN_SHARE
from console.motion.path import ArcPath, path_of
from console.motion.naive_cam import extends
from console.motion.stream import LOOKAHEAD_BLOCKS, arc_pieces, path_tolerances, takeup_op
from console.motion.trapezoid import MIN_DELTA_BLU

_BREAKS = (Kind.DWELL, Kind.SPINDLE, Kind.COOLANT, Kind.TOOL_CHANGE, Kind.STOP, Kind.OPTIONAL_STOP, Kind.END)


def blended_samples(params, blocks, start) -> float:
    """Samples an uninterrupted run of `blocks` takes (float: a sum of continuous piece times)."""
    other, pieces = program_pieces(params, blocks, start)
    if pieces is None:
        return other
    return other + passes(pieces["L"], pieces["acl"], pieces["dcl"], pieces["target"], pieces["run_end"],
                           pieces["last"])


def program_pieces(params, blocks, start):
    """(samples outside the blended runs: dwells, takeups, G61.1 moves; blended_pieces of the rest or None)."""
    mv = _moves(params, blocks, start)
    total = float(mv["dwell"])
    if mv["n"] == 0:
        return total, None
    if params.mode == "takeup" and any(b > 0 for b in params.backlash):
        mv, takeup = _with_takeups(params, blocks, mv)
        total += takeup
    mv = _merge(params, mv)
    exact = mv["mode"] == 0
    if exact.any():
        total += float(plan_counts(np.where(exact, mv["lblu"], 0.0), mv["rate"], params.acl_blu,
                                   params.dcl_blu).sum())
    blended = ~exact
    return total, (blended_pieces(params, mv, blended) if blended.any() else None)


# ---- the moves ----
def _moves(params, blocks, start) -> dict:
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
    breaks = np.cumsum(np.isin(kind, [int(k) for k in _BREAKS]))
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
            "brk": brk_k | chg, "arcs": _renumber(arcs, kept_at),
            "dwell": dwell}


def _renumber(arcs: dict, rows) -> dict:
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


def _with_takeups(params, blocks, mv):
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


def _merge(params, mv):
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


# ---- the pieces and the two passes ----
def blended_pieces(params, mv, sel) -> dict:
    """The look-ahead's pieces of the blended moves `sel` as arrays, move piece j at 2j, its junction at 2j+1.

    L (BLU), acl/dcl (BLU/sample^2), target (BLU/sample: min(feed, geometry)); run_end marks the
    junction after a run's last move (a stop), last a run's last move; why (bench breakdown): what
    sets each piece's target (WHY_* codes), and feed: the feed part of the target alone.
    """
    lim = Limits(params)
    idx = np.nonzero(sel)[0]
    n = len(idx)
    L = mv["lblu"][idx]
    rate = mv["rate"][idx]
    rapid = mv["rapid"][idx]
    first = mv["brk"][idx].copy()
    first[0] = True
    first[1:] |= idx[1:] != idx[:-1] + 1                      # a G61.1 move between: separate runs
    tgt_op = np.where(rapid, rate, np.minimum(rate, lim.max_rate))
    arcs = _renumber(mv["arcs"], idx)
    # per move: limits of its line (or arc) piece, tangents at both ends
    dcos = mv["d"][idx] / np.where(mv["length"][idx] > 0, mv["length"][idx], 1.0)[:, None]
    acl, dcl, vgeo = line_limits(lim, dcos)
    t0, t1 = dcos.copy(), dcos.copy()
    for j, path in arcs.items():
        pc = lim.arc(path, None)
        acl[j], dcl[j], vgeo[j] = pc.acl, pc.dcl, pc.vgeo
        t0[j], t1[j] = start_tangent(path), end_tangent(path)
    line = np.ones(n, dtype=bool)
    line[list(arcs)] = False
    # junction j between move j-1 and j (j >= 1, same run)
    u1, u2 = t1[:-1], t0[1:]
    theta = turn_angles(u1, u2)
    inner = ~first[1:]
    corner = inner & (theta > TANGENT_RAD)
    tol = mv["tol"][idx][1:]
    blend = (corner & (mv["mode"][idx][1:] == G64) & (tol > 0.0) & (theta < REVERSAL_RAD)
             & line[:-1] & line[1:])
    d_mu = blend_distances(theta, tol, mv["length"][idx][:-1], mv["length"][idx][1:])
    d_mu = np.where(blend, d_mu, 0.0)
    d_in = np.concatenate(([0.0], d_mu))                      # cut from the start of each move
    # never more than what the blend before left of the line (Run._corner)
    d_mu = np.minimum(d_mu, np.maximum(mv["length"][idx][:-1] - d_in[:-1], 0.0))
    blend &= d_mu > 0.0
    # G64 line-arc and arc-line corners: fillets (fillet.py), one at a time as the look-ahead builds them
    cand = (corner & (mv["mode"][idx][1:] == G64) & (tol > 0.0) & (theta < REVERSAL_RAD)
            & (line[:-1] != line[1:]))
    fl = _fillets(lim, cand, arcs, dcos, mv["length"][idx], tol)
    fil = fl["ok"]
    d_in = np.concatenate(([0.0], np.where(fil, fl["next"], d_mu)))      # cut from the start of each move
    d_out = np.concatenate((np.where(fil, fl["prev"], d_mu), [0.0]))     # cut from its end
    jump = np.where(corner & ~blend & ~fil, jump_limits(lim, u1, u2, ~(line[:-1] & line[1:])), np.inf)
    bl = blend_limits(lim, u1, u2, theta, np.where(blend, d_mu, 0.0), blend)
    bl = {"L": np.where(fil, fl["L"], bl["L"]), "v": np.where(fil, fl["v"], bl["v"]),
          "at": np.where(fil, fl["at"], bl["at"])}
    r_blend = np.where(blend, np.where(blend, d_mu, 0.0) / np.tan(0.5 * np.where(blend, theta, 1.0)), np.inf)
    r_blend = np.where(fil, fl["r"], r_blend)
    blend = blend | fil
    # interleave: move piece j at 2j, junction piece after it at 2j+1 (zero length when no blend)
    m = 2 * n
    PL = np.zeros(m)
    PL[0::2] = np.maximum(L - (d_in + d_out) / lim.blu, 0.0)
    PL[1:-1:2] = np.where(blend, bl["L"], 0.0)
    PA, PD, PT = np.ones(m), np.ones(m), np.full(m, np.inf)
    PA[0::2], PD[0::2] = acl, dcl
    PT[0::2] = np.minimum(vgeo, tgt_op)
    PA[1:-1:2] = np.where(blend, bl["at"], 1.0)
    PD[1:-1:2] = PA[1:-1:2]
    pair = np.minimum(tgt_op[:-1], tgt_op[1:])
    PT[1:-1:2] = np.where(blend, np.minimum(bl["v"], pair), jump)
    # zero-length move pieces are not queued: they set no limit
    PT[0::2] = np.where(PL[0::2] > 0.0, PT[0::2], np.inf)
    run_end = np.zeros(m, dtype=bool)                         # the junction after a run's last move
    starts = np.nonzero(first)[0]
    run_end[2 * starts[1:] - 1] = True
    run_end[-1] = True
    last = np.roll(run_end, -1)                               # a run's last move: it stops at full decel
    feed = np.full(m, np.inf)
    feed[0::2] = tgt_op
    feed[1:-1:2] = np.where(blend, pair, np.inf)
    why = np.full(m, WHY_FEED)
    why[0::2] = np.where(vgeo < tgt_op, np.where(line, WHY_AXIS_VEL, WHY_ARC), WHY_FEED)
    kink = np.where(line[:-1] & line[1:], WHY_JUMP, WHY_KINK)
    why[1:-1:2] = np.where(blend, np.where(bl["v"] < pair, WHY_BLEND, WHY_FEED), kink)
    radius = np.full(m, np.inf)                                # BLU, curved pieces only
    radius[1:-1:2] = r_blend / lim.blu
    for j, path in arcs.items():
        arc = getattr(path, "parent", path)
        radius[2 * j] = min(arc.r0, arc.r1) / lim.blu
    return {"L": PL, "acl": PA, "dcl": PD, "target": PT, "run_end": run_end, "last": last,
            "why": why, "feed": feed, "radius": radius}


def _fillets(lim, cand, arcs, dcos, length, tol) -> dict:
    """Fillets at the candidate junctions (Run._fillet): cuts of the moves before and after, piece limits.

    Where the fillet meets a spiral its speed is capped by the small kink there (the look-ahead caps
    only the fillet's end: a little slower here).
    """
    n = len(cand)
    out = {key: np.zeros(n) for key in ("prev", "next", "L", "v", "at", "r")}
    out["ok"] = np.zeros(n, dtype=bool)
    for j in np.nonzero(cand)[0].tolist():
        t = float(tol[j])
        if j + 1 in arcs:                                           # line -> arc
            arc, u = arcs[j + 1], tuple(dcos[j].tolist())
            if not isinstance(arc, ArcPath) or not planar(arc, u, t):
                continue
            got = line_arc(u, arc, t, 0.5 * float(length[j]), leaving=True)
            if got is None:
                continue
            d1, cut, _, fillet, rest = got
            out["prev"][j], out["next"][j] = d1, cut
            kink = (fillet.end_tangent(), rest.tangent(0.0))
        else:                                                        # arc -> line
            arc, u = arcs[j], tuple(dcos[j + 1].tolist())
            if not isinstance(arc, ArcPath) or not planar(arc, u, t):
                continue
            got = line_arc(tuple(-c for c in u), arc, t, 0.5 * float(length[j + 1]), leaving=False)
            if got is None:
                continue
            d1, cut, alpha, fillet, _ = got
            out["prev"][j], out["next"][j] = cut, d1
            kink = (arc.tangent(1.0 - alpha / abs(arc.sweep)), fillet.u1)
        pc = lim.blend(fillet, None, None)
        v = pc.vgeo
        if turn_angle(*kink) > TANGENT_RAD:
            v = min(v, lim.jump_limit(*kink, CURVED_JUMP_SHARE))
        out["L"][j], out["v"][j], out["at"][j], out["r"][j] = pc.L, v, pc.acl, fillet.r
        out["ok"][j] = True
    return out


# what sets a piece's target speed: the feed, an axis's velocity, v^2/r on a corner blend or a programmed
# arc, a sharp corner between lines (G61, reversals) or next to an arc (its one-sample velocity jump)
WHY_FEED, WHY_AXIS_VEL, WHY_BLEND, WHY_ARC, WHY_JUMP, WHY_KINK = range(6)


def passes(L, acl, dcl, target, run_end, last, share: float = PLAN_SHARE, staircase: bool = True) -> float:
    """Backward and forward pass in v^2 (running minima), then the trapezoid time of every piece.

    `share` of the deceleration is planned (the look-ahead's PLAN_SHARE); `staircase` adds what
    the planner's sampled braking takes beyond the continuous curve (breakdown.py turns both off).
    """
    ad = np.where(last, dcl, share * dcl)
    # end-of-piece cap: the lower target of the piece and the next (0 at a stop)
    c = np.minimum(target, np.concatenate((target[1:], [0.0])))
    c = np.where(run_end, 0.0, c)
    c2 = np.where(np.isfinite(c), c * c, 1e300)
    # backward: w_j = min over k >= j of c_k + D_k - D_j, D = cumsum of 2 a L of the piece after
    step = 2.0 * np.concatenate((share * dcl[1:] * L[1:], [0.0]))
    D = np.cumsum(step) - step
    w = np.minimum.accumulate((c2 + D)[::-1])[::-1] - D
    # forward: x_j = min(w_j, x_(j-1) + 2 acl_j L_j), x_(-1) = 0; a stop resets through w = 0
    E = np.cumsum(2.0 * acl * L)
    x = E + np.minimum(np.minimum.accumulate(w - E), 0.0)
    x = np.maximum(np.minimum(x, w), 0.0)
    v1 = np.sqrt(x)
    v0 = np.concatenate(([0.0], v1[:-1]))
    t = np.where(np.isfinite(target), target, 1e150)
    peak2 = (2.0 * acl * ad * L + ad * v0 * v0 + acl * v1 * v1) / (acl + ad)
    vp = np.sqrt(np.maximum(np.minimum(peak2, t * t), np.maximum(v0, v1) ** 2))
    ramp = (vp * vp - v0 * v0) / (2.0 * acl) + (vp * vp - v1 * v1) / (2.0 * ad)
    with np.errstate(divide="ignore", invalid="ignore"):
        cruise = np.where(vp > 0.0, np.maximum(L - ramp, 0.0) / vp, 0.0)
    # The planner brakes under v = sqrt(a^2 + vend^2 + 2 a r) - a, not the continuous curve: its
    # integral of dr / v from vp down to vend is (vp - vend) / a + ln(vp / vend). A run's last piece
    # stops on the exact staircase (no log term).
    slow = np.where(last | (v1 <= 0.0) | (not staircase), 0.0, np.log(np.maximum(vp, ad) / np.maximum(v1, ad)))
    time = (vp - v0) / acl + (vp - v1) / ad + cruise + slow
    return float(np.where(L > 0.0, time, 0.0).sum())


__all__ = ["blended_samples", "program_pieces", "passes"]

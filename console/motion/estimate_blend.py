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
planner's steps are whole samples). The program's moves as arrays (rates, takeups, path modes,
merges) come from estimate_moves.py.
"""

from __future__ import annotations

import numpy as np

from console.motion import estimate_moves as EM
from console.motion.blend import (CURVED_JUMP_SHARE, REVERSAL_RAD, TANGENT_RAD, Limits, end_tangent, start_tangent,
                                  turn_angle)
from console.motion.blend_arrays import blend_distances, blend_limits, jump_limits, line_limits, turn_angles
from console.motion.estimate_fast import plan_counts
from console.motion.fillet import line_arc, planar
from console.motion.lookahead import G64, PLAN_SHARE
from console.motion.path import ArcPath


def blended_samples(params, blocks, start) -> float:
    """Samples an uninterrupted run of `blocks` takes (float: a sum of continuous piece times)."""
    other, pieces = program_pieces(params, blocks, start)
    if pieces is None:
        return other
    return other + passes(pieces["L"], pieces["acl"], pieces["dcl"], pieces["target"], pieces["run_end"],
                           pieces["last"])


def program_pieces(params, blocks, start):
    """(samples outside the blended runs: dwells, takeups, G61.1 moves; blended_pieces of the rest or None)."""
    mv = EM.moves(params, blocks, start)
    total = float(mv["dwell"])
    if mv["n"] == 0:
        return total, None
    if params.mode == "takeup" and any(b > 0 for b in params.backlash):
        mv, takeup = EM.with_takeups(params, blocks, mv)
        total += takeup
    mv = EM.merge(params, mv)
    exact = mv["mode"] == 0
    if exact.any():
        total += float(plan_counts(np.where(exact, mv["lblu"], 0.0), mv["rate"], params.acl_blu,
                                   params.dcl_blu).sum())
    blended = ~exact
    return total, (blended_pieces(params, mv, blended) if blended.any() else None)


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
    arcs = EM.renumber(mv["arcs"], idx)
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

"""Where a blended program's time goes: what binds each piece, and the best speed profile its pieces allow.

The blended estimate's pieces (estimate_blend.program_pieces: the look-ahead's
lines, corner blends, programmed arcs and sharp junctions) are timed four ways:
as the planner runs them (the estimate); without the planner's margins (braking
at 100% instead of PLAN_SHARE, no staircase term); time-optimal at the full
limits (`optimal_samples`); and at each piece's speed cap with unlimited
acceleration. The cap time is split by what sets each cap (feed, axis velocity,
v^2/r of blends or arcs). The differences say what the planner leaves on the
table (estimate -> optimum) and what its blending geometry costs (optimum ->
caps -> the issue's bound).
"""

from __future__ import annotations

import math

import numpy as np

from console.motion import estimate_blend as EB
from console.motion.blend import CURVED_JUMP_SHARE, JUMP_SHARE, TANGENT_SHARE
from console.motion.stream import MotionParams, as_block_array

_SUB = 32                   # steps per curved piece for the time integral of the optimum
CAP_NAMES = {EB.WHY_FEED: "feed (F, machine max)", EB.WHY_AXIS_VEL: "axis velocity",
             EB.WHY_BLEND: "v^2/r on corner blends", EB.WHY_ARC: "v^2/r on programmed arcs"}


def breakdown(profile, blocks, start=(0.0, 0.0, 0.0)) -> dict | None:
    """Seconds of the blended program four ways and the cap time by binder; None if nothing blends."""
    p = MotionParams(profile, None)
    other, pc = EB.program_pieces(p, as_block_array(blocks), tuple(float(v) for v in start))
    if pc is None:
        return None
    per = p.period_s
    L, A, D, T, stop, last, why = (pc[k] for k in ("L", "acl", "dcl", "target", "run_end", "last", "why"))
    with np.errstate(divide="ignore", invalid="ignore"):
        at_cap = np.where(L > 0.0, L / T, 0.0)
    caps = {name: float(at_cap[why == code].sum()) * per for code, name in CAP_NAMES.items()}
    kinks = np.isfinite(T) & ((why == EB.WHY_JUMP) | (why == EB.WHY_KINK))
    free = T.copy()
    free[kinks] = np.inf
    return {
        "other_s": other * per,
        "planned_s": EB.passes(L, A, D, T, stop, last) * per,
        "no_margins_s": EB.passes(L, A, D, T, stop, last, share=1.0, staircase=False) * per,
        "optimal_s": optimal_samples(pc) * per,
        "optimal_no_kinks_s": optimal_samples(dict(pc, target=free)) * per,
        "at_caps_s": float(at_cap.sum()) * per,
        "caps_s": caps,
        "kinks": int(kinks.sum()),
        "kinks_next_to_arcs": int((np.isfinite(T) & (why == EB.WHY_KINK)).sum()),
        "runs": int(stop.sum()),
    }


def optimal_samples(pc) -> float:
    """Time-optimal run of the same pieces at the full limits, unlimited look-ahead (continuous time, samples).

    Lines accelerate at their full tangential limit; a curved piece of radius r uses
    the whole acceleration a of its axes as the planner's model has it (one circle:
    a_t^2 + (v^2/r)^2 <= a^2, so v <= sqrt(a r)); a sharp junction allows the
    velocity jump of a full acceleration in one sample (its cap over its share).
    Along a curve u = v^2 obeys du/ds = +-2 sqrt(a^2 - u^2/r^2): u = a r sin(phi0 + 2 s / r).
    """
    L, A, D, T, why, stop = (pc[k] for k in ("L", "acl", "dcl", "target", "why", "run_end"))
    R = pc["radius"]
    curved = np.isfinite(R) & (L > 0.0)
    a_full = np.where(curved, A / TANGENT_SHARE, A)
    d_full = np.where(curved, D / TANGENT_SHARE, D)
    cap = T.copy()
    bend = curved & ((why == EB.WHY_BLEND) | (why == EB.WHY_ARC))
    cap[bend] = np.minimum(pc["feed"][bend], np.sqrt(a_full[bend] * R[bend]))
    cap = np.where(why == EB.WHY_JUMP, T / JUMP_SHARE, np.where(why == EB.WHY_KINK, T / CURVED_JUMP_SHARE, cap))
    cap2 = np.where(np.isfinite(cap), cap * cap, 1e300)
    u_max = np.where(curved, a_full * R, np.inf)
    fwd = _sweep(L, a_full, R, cap2, u_max, stop, reverse=False)      # v^2 reachable at each piece's start
    bwd = _sweep(L, d_full, R, cap2, u_max, stop, reverse=True)       # v^2 stoppable from at each piece's end
    # the speed at a junction is the lower of the two passes there
    u_in = np.minimum(fwd, np.concatenate(([0.0], bwd[:-1])))
    u_out = np.minimum(bwd, np.concatenate((fwd[1:], [0.0])))
    return _integrate(L, a_full, d_full, R, cap2, u_max, u_in, u_out)


def _sweep(L, a, R, cap2, u_max, stop, reverse: bool):
    """Forward (entry v^2 of each piece) or backward (exit v^2) limit pass, piece by piece."""
    n = len(L)
    out = np.empty(n)
    u = 0.0
    order = range(n - 1, -1, -1) if reverse else range(n)
    Ll, al, Rl, cl, ul, sl = L.tolist(), a.tolist(), R.tolist(), cap2.tolist(), u_max.tolist(), stop.tolist()
    for j in order:
        if reverse and sl[j]:
            u = 0.0                                      # the run stops after this piece
        c = cl[j]
        if u > c:
            u = c
        out[j] = u
        u = _grow(u, Ll[j], al[j], Rl[j], ul[j])
        if u > c:
            u = c
        if not reverse and sl[j]:
            u = 0.0
    return out


def _grow(u: float, L: float, a: float, R: float, u_max: float) -> float:
    """v^2 after L at full acceleration from v^2 = u (a line: + 2 a L; a curve: the friction circle)."""
    if L <= 0.0:
        return u
    if R == math.inf:
        return u + 2.0 * a * L
    if u >= u_max:
        return u_max
    phi = math.asin(u / u_max) + 2.0 * L / R
    return u_max if phi >= 0.5 * math.pi else u_max * math.sin(phi)


def _profile(u0, s, a, R, u_max):
    """Arrays: v^2 at distance s from where it was u0, growing at full acceleration."""
    line = ~np.isfinite(R)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(line, 0.0, np.minimum(u0 / np.where(line, 1.0, u_max), 1.0))
        phi = np.arcsin(ratio) + 2.0 * s / np.where(line, 1.0, R)
        curve = u_max * np.sin(np.minimum(phi, 0.5 * np.pi))
    return np.where(line, u0 + 2.0 * a * s, curve)


def _integrate(L, a, d, R, cap2, u_max, fwd, bwd) -> float:
    """Sum over pieces of the integral of ds / v, v^2 = min(forward, backward, cap).

    Lines in closed form (a trapezoid between the entry and exit speeds); curves on _SUB
    steps, each taking v^2 as linear between its ends under the cap (2 h / (v0 + v1) below it:
    finite at a stop; a little long where v^2 is concave).
    """
    line = (L > 0.0) & ~np.isfinite(R)
    total = _line_time(L[line], a[line], d[line], cap2[line], fwd[line], bwd[line])
    curve = np.nonzero((L > 0.0) & np.isfinite(R))[0]
    for chunk in np.array_split(curve, max(1, len(curve) // 20_000)):
        if not len(chunk):
            continue
        Lc = L[chunk][:, None]
        s = Lc * np.arange(_SUB + 1)[None, :] / _SUB
        f = _profile(fwd[chunk][:, None], s, a[chunk][:, None], R[chunk][:, None], u_max[chunk][:, None])
        b = _profile(bwd[chunk][:, None], Lc - s, d[chunk][:, None], R[chunk][:, None], u_max[chunk][:, None])
        total += _capped_steps(np.maximum(np.minimum(f, b), 0.0), Lc / _SUB, cap2[chunk][:, None])
    return total


def _capped_steps(u, h, cap2) -> float:
    """Time over steps of length h where v^2 runs linearly between the ends u[:, k], u[:, k + 1], capped."""
    u0, u1 = u[:, :-1], u[:, 1:]
    lo, hi = np.minimum(u0, u1), np.maximum(u0, u1)
    with np.errstate(divide="ignore", invalid="ignore"):
        # share of the step below the cap (where the linear v^2 crosses it)
        below = np.where(hi <= cap2, 1.0, np.where(lo >= cap2, 0.0, (cap2 - lo) / np.maximum(hi - lo, 1e-300)))
    top = np.minimum(hi, cap2)
    v_lo, v_top = np.sqrt(lo), np.sqrt(top)
    t_below = 2.0 * h * below / np.maximum(v_lo + v_top, 1e-300)
    t_above = h * (1.0 - below) / np.sqrt(np.where(below < 1.0, cap2, 1.0))
    return float((t_below + t_above).sum())


def _line_time(L, a, d, cap2, u0, u1) -> float:
    """Trapezoids: from v0 at a up to the peak (or the cap), down at d to v1."""
    v0, v1 = np.sqrt(u0), np.sqrt(u1)
    peak2 = (2.0 * a * d * L + d * u0 + a * u1) / (a + d)
    vp = np.sqrt(np.maximum(np.minimum(peak2, cap2), np.maximum(u0, u1)))
    ramp = (vp * vp - u0) / (2.0 * a) + (vp * vp - u1) / (2.0 * d)
    cruise = np.where(vp > 0.0, np.maximum(L - ramp, 0.0) / np.maximum(vp, 1e-300), 0.0)
    return float(((vp - v0) / a + (vp - v1) / d + cruise).sum())


__all__ = ["breakdown", "optimal_samples", "CAP_NAMES"]

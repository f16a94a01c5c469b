"""The shortest time a program could take: every move at its feed (issue 13's bound), and a corner-aware bound.

`lower_bound_s` is the issue's `sum(length / min(F, limits))`: no acceleration
at all. `corner_bound_s` adds what no path within the tolerance can avoid at
the axes' accelerations, whatever planner drives it (see its docstring), so
the gap between the two is physics and the gap above the second the planner's.
"""

from __future__ import annotations

import numpy as np

from console.motion import ops as O
from console.motion.path import LinePath
from console.motion.stream import MotionParams, OpStream, as_block_array

_G64 = 2                    # op.mode of a blended move (lookahead.G64)
_SEARCH_STEPS = 60          # ternary steps of the convex search over lambda (interval shrinks to 1e-10)
SEPARATION = 8              # moves apart at most whose tubes are checked for touching


def lower_bound_s(profile, blocks, start=(0.0, 0.0, 0.0), dialect=None) -> float:
    """sum(length / min(F, machine and axis limits)) over the moves the planner would run, seconds."""
    return float(_moves(profile, blocks, start, dialect)[1].sum())


def corner_bound_s(profile, blocks, start=(0.0, 0.0, 0.0), dialect=None) -> float:
    """A lower bound on the run time of any path within the program's tolerance, at the axes' accelerations.

    The tool passes within rho_i of every vertex V_i in order: at an exact-stop or
    exact-path vertex rho = 0; at a G64 corner between two lines the tubes of
    radius tol = P (+ Q) around the two lines meet only within tol / cos(theta / 2)
    of the corner (theta the turn), so the tool crosses there; next to an arc, or
    where the tubes of two moves that are not neighbours touch within SEPARATION
    moves, rho is unbounded (no constraint). For three vertices passed at
    t0 < t1 < t2, T = t2 - t0: a path whose axis k accelerates at most a_k leaves
    the straight interpolation of its two outer points by at most a_k T^2 / 8 on
    that axis, so T >= sqrt(8 min_lambda max_k (|V1 - V0 - lambda (V2 - V0)|_k - slack) / a_k),
    slack = rho_1 + max(rho_0, rho_2); and each move takes at least
    (length - rho at both ends) / min(F, limits). Summing over every vertex
    counts each move twice: 2 x time >= the sum of the T's plus the first and
    last move's times. Tubes farther apart than SEPARATION moves are not checked.
    """
    verts, feed_s, is_line, tol = _moves(profile, blocks, start, dialect, geometry=True)
    n = len(feed_s)
    if n < 2:
        return float(feed_s.sum())
    acc = np.array([_axis_accel(profile, a) for a in "xyz"])
    rho = _vertex_slack(verts, is_line, tol)
    length = np.linalg.norm(np.diff(verts, axis=0), axis=1)
    with np.errstate(invalid="ignore"):
        short = np.where(np.isfinite(rho[:-1] + rho[1:]), np.maximum(length - rho[:-1] - rho[1:], 0.0), 0.0)
    move_s = feed_s * short / np.where(length > 0.0, length, 1.0)
    v0, v1, v2 = verts[:-2], verts[1:-1], verts[2:]
    slack = rho[1:-1] + np.maximum(rho[:-2], rho[2:])
    h_s2 = _min_over_lambda(v1 - v0, v2 - v0, slack, acc)
    t_corner = np.sqrt(8.0 * np.where(np.isfinite(h_s2), np.maximum(h_s2, 0.0), 0.0))
    t_pair = np.maximum(t_corner, move_s[:-1] + move_s[1:])
    return float(0.5 * (t_pair.sum() + move_s[0] + move_s[-1]))


def _axis_accel(profile, axis: str) -> float:
    a = getattr(profile.axes[axis], "max_accel", 0.0)
    return a if a > 0 else min(profile.accel, profile.decel)


def _vertex_slack(verts, is_line, tol) -> np.ndarray:
    """rho per vertex: how far from it the tool may cross (0 at the ends, inf next to an arc or touching tubes)."""
    rho = np.zeros(len(verts))
    d_in, d_out = verts[1:-1] - verts[:-2], verts[2:] - verts[1:-1]
    cos_turn = np.einsum("ij,ij->i", d_in, d_out) / (np.linalg.norm(d_in, axis=1) * np.linalg.norm(d_out, axis=1))
    cos_half = np.sqrt(np.clip(0.5 * (1.0 + cos_turn), 0.0, 1.0))
    t = np.maximum(tol[:-1], tol[1:])
    with np.errstate(divide="ignore", invalid="ignore"):
        inner = np.where(t > 0.0, t / cos_half, 0.0)
    rho[1:-1] = np.where(is_line[:-1] & is_line[1:], inner, np.inf)
    rho[_touching(verts, tol)] = np.inf
    return rho


def _touching(verts, tol) -> np.ndarray:
    """Vertices between two moves at most SEPARATION apart whose tubes touch (the tool may skip them)."""
    n = len(tol)
    a0, a1 = verts[:-1], verts[1:]
    mark = np.zeros(len(verts) + 1, dtype=np.int64)
    for k in range(2, min(SEPARATION, n - 1) + 1):
        d = segment_distances(a0[:-k], a1[:-k], a0[k:], a1[k:])
        j = np.flatnonzero(d <= tol[:-k] + tol[k:])
        np.add.at(mark, j + 1, 1)                      # vertices j+1 .. j+k lie between them
        np.add.at(mark, j + k + 1, -1)
    return np.cumsum(mark)[:len(verts)] > 0


def segment_distances(p0, p1, q0, q1) -> np.ndarray:
    """Distance between segments p0-p1 and q0-q1, row by row (closest points, clamped)."""
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a, e = (d1 * d1).sum(axis=1), (d2 * d2).sum(axis=1)
    b, c, f = (d1 * d2).sum(axis=1), (d1 * r).sum(axis=1), (d2 * r).sum(axis=1)
    den = a * e - b * b
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(den > 1e-300, np.clip((b * f - c * e) / den, 0.0, 1.0), 0.0)
        t = np.where(e > 0.0, (b * s + f) / e, 0.0)
        t = np.clip(t, 0.0, 1.0)
        s = np.where(a > 0.0, np.clip((b * t - c) / a, 0.0, 1.0), 0.0)
    w = p0 + s[:, None] * d1 - (q0 + t[:, None] * d2)
    return np.sqrt((w * w).sum(axis=1))


def _min_over_lambda(w, d, slack, acc) -> np.ndarray:
    """min over lambda in [0, 1] of max_k (|w - lambda d|_k - slack) / a_k: convex in lambda, ternary search."""
    lo, hi = np.zeros(len(w)), np.ones(len(w))

    def g(lam):
        return ((np.abs(w - lam[:, None] * d) - slack[:, None]) / acc).max(axis=1)

    for _ in range(_SEARCH_STEPS):
        m1, m2 = lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0
        left = g(m1) <= g(m2)
        hi = np.where(left, m2, hi)
        lo = np.where(left, lo, m1)
    return g(0.5 * (lo + hi))


def _moves(profile, blocks, start, dialect, geometry: bool = False):
    """Each move's time at its feed (s); with geometry also the vertices, line flags and tolerances."""
    p = MotionParams(profile, dialect)
    stream = OpStream(p, as_block_array(blocks), start)
    here = tuple(float(v) for v in start)
    verts, feed, line, tol = [here], [], [], []
    while True:
        ops = stream.next_ops()
        if ops is None:
            break
        for op in ops:
            if op.kind != O.MOVE or op.rate_blu <= 0.0 or op.length_blu <= 0.0:
                continue
            feed.append(op.length_blu / op.rate_blu * p.period_s)
            if geometry:
                verts.append(tuple(op.path.end))
                line.append(isinstance(op.path, LinePath))
                tol.append(op.tol + op.q if op.mode == _G64 else 0.0)
    feed_s = np.array(feed, dtype=np.float64)
    if not geometry:
        return None, feed_s
    return (np.array(verts, dtype=np.float64).reshape(-1, 3), feed_s, np.array(line, dtype=bool),
            np.array(tol, dtype=np.float64))


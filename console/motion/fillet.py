"""G64 corner blends between a line and a programmed arc: a fillet circle tangent to both, within P.

LinuxCNC blends line-arc corners with an arc tangent to both as well. The line
and the arc must lie in the arc's plane (no helix, one radius); the fillet of
radius rho is tangent to the line at T1 and to the arc's circle at T2 (inside
it when both turn the same way, outside when they turn opposite ways). Its
distance from the programmed path is largest where its distances to the line,
rho (1 - cos psi), and to the circle are equal (one increases, the other
decreases along the fillet): found by bisection, and accepted only where those
nearest points lie on the programmed line and arc. rho starts from the
line-line formula and shrinks until the deviation is within P, T1 within the
line's share and T2 within half the arc.
"""

from __future__ import annotations

import math

from console.motion.blend import REVERSAL_RAD, BlendArc, blend_distance
from console.motion.path import ArcPath

_TRIES = 8                  # shrinking steps of rho before the corner stays sharp
_BISECT = 32                # bisection steps for the deviation's crossing point (to 2^-32 of the fillet's sweep)
_MARGIN = 1.0 - 1e-6        # the deviation must stay this far under P (floats of the pieces' points)
SPIRAL_SHARE = 0.1          # of P: how much an arc's end radii may differ for a fillet


def planar(arc, u_line, tol: float) -> bool:
    """Can a fillet join this line direction and this arc: a flat arc of at most one turn, the line in its plane?

    The radii at the two ends may differ by up to SPIRAL_SHARE of P (a spiral: CAM output's
    rounded centres); the fillet then meets the circle of the corner's radius, within P less that.
    """
    a, b, n = arc.axes
    # not a full circle: the offline deviation check (offline/reference.py) takes a move that ends
    # where it starts for no move and measures its fillet against the move before it
    return (arc.dn == 0.0 and abs(u_line[n]) <= 1e-12 and arc.r0 > 0.0 and arc.r1 > 0.0
            and abs(arc.sweep) < 2.0 * math.pi - 1e-9 and arc.start != arc.end
            and abs(arc.r1 - arc.r0) <= SPIRAL_SHARE * tol)


def line_arc(u_in, arc, tol: float, max_line: float, leaving: bool):
    """The fillet where a line meets an arc, or None: (line cut, arc cut length, arc cut angle, fillet, rest).

    `leaving`: the line ends where `arc` starts, u_in its direction, and rest is the arc from T2
    to its end; else `arc` ends where the line starts, u_in is the line's direction reversed (the
    corner seen backward in time) and rest is None (cut_end gives the arc piece up to T2). T2 is on
    the circle of the corner's radius, so the pieces join without a gap; on a spiral their
    tangents differ a little at T2 (the caller's jump limit).
    """
    a, b, _ = arc.axes
    sweep = abs(arc.sweep)
    sigma = (1.0 if arc.sweep > 0 else -1.0) * (1.0 if leaving else -1.0)
    corner = arc.start if leaving else arc.end
    ox, oy = arc.center_ab
    kx, ky = corner[a] - ox, corner[b] - oy
    R = math.hypot(kx, ky)
    ux, uy = u_in[a], u_in[b]
    norm = math.hypot(ux, uy)
    ux, uy = ux / norm, uy / norm
    tx, ty = -sigma * ky / R, sigma * kx / R                 # the circle's direction away from the corner
    cross, dot = ux * ty - uy * tx, ux * tx + uy * ty
    theta = math.atan2(abs(cross), dot)
    if theta <= 1e-9 or theta >= REVERSAL_RAD:
        return None
    s = 1.0 if cross > 0.0 else -1.0
    max_alpha = 0.5 * sweep
    # the circle of the corner's radius is within |r1 - r0| of the spiral near the corner
    room = tol * _MARGIN - abs(arc.r1 - arc.r0)
    d = blend_distance(theta, room, 2.0 * max_line, 2.0 * R * max_alpha)
    rho = d / math.tan(0.5 * theta)
    geo = (R, sigma, s, kx, ky, ux, uy)
    for _ in range(_TRIES):
        got = _geometry(rho, geo)
        if got is None:
            rho *= 0.5
            continue
        d1, alpha, phi, fx, fy, dev, psi = got
        shrink = min(1.0, max_line / d1, max_alpha / alpha, room / dev if dev > 0.0 else 1.0)
        if shrink >= 1.0:
            return _build(arc, u_in, leaving, rho, d1, alpha, (phi, psi), ox + fx, oy + fy)
        rho *= 0.95 * shrink
    return None


def _geometry(rho: float, geo):
    """(d1, alpha, fillet sweep, centre - O, deviation) of the fillet of radius rho, or None if it does not fit."""
    R, sigma, s, kx, ky, ux, uy = geo
    inside = s == sigma
    D = R - rho if inside else R + rho                    # |F - O| for the two tangencies
    if D <= 0.0:
        return None
    nx, ny = -s * uy, s * ux                              # the line's normal toward the turn
    wx, wy = kx + rho * nx, ky + rho * ny
    bb = wx * ux + wy * uy
    disc = bb * bb - (wx * wx + wy * wy - D * D)
    if disc < 0.0:
        return None
    sq = math.sqrt(disc)
    d1 = bb - sq if abs(bb - sq) < abs(bb + sq) else bb + sq   # the crossing near the corner
    if d1 <= 0.0:
        return None
    fx, fy = wx - d1 * ux, wy - d1 * uy                   # F - O
    ex, ey = fx / D, fy / D
    alpha = sigma * math.atan2(kx * ey - ky * ex, kx * ex + ky * ey)
    if alpha <= 0.0:
        return None
    # the fillet from T1 (F - rho n) to T2 (O + R e), turning by phi in the sense s
    ax, ay = -rho * nx, -rho * ny
    bx, by = R * ex - fx, R * ey - fy
    phi = s * math.atan2(ax * by - ay * bx, ax * bx + ay * by)
    if not 0.0 < phi < math.pi:
        return None
    psi = _crossing(rho, R, phi, inside)                  # the upper end of the bracket: never under the crossing
    dev = rho * (1.0 - math.cos(psi))
    # the nearest points there must lie on the programmed line (before the corner) and arc (after it)
    if rho * math.sin(psi) > d1:
        return None
    c, sn = math.cos(s * psi), math.sin(s * psi)
    px, py = fx + (ax * c - ay * sn), fy + (ax * sn + ay * c)
    beta = sigma * math.atan2(kx * py - ky * px, kx * px + ky * py)
    if not -1e-12 <= beta <= alpha + 1e-12:
        return None
    return d1, alpha, phi, fx, fy, dev, psi


def _crossing(rho: float, R: float, phi: float, inside: bool) -> float:
    """Angle psi from T1 where the fillet is as far from the line as from the circle."""
    lo, hi = 0.0, phi
    for _ in range(_BISECT):
        psi = 0.5 * (lo + hi)
        chi = phi - psi
        if inside:
            to_circle = R - math.sqrt((R - rho) ** 2 + rho * rho + 2.0 * (R - rho) * rho * math.cos(chi))
        else:
            to_circle = math.sqrt((R + rho) ** 2 + rho * rho - 2.0 * (R + rho) * rho * math.cos(chi)) - R
        if rho * (1.0 - math.cos(psi)) < to_circle:
            lo = psi
        else:
            hi = psi
    return hi


def _build(arc, u_in, leaving: bool, rho: float, d1: float, alpha: float, angles, fa: float, fb: float):
    """The pieces; the fillet's split is where it stops being nearer the line than the circle (psi of phi)."""
    phi, psi = angles
    a, b, n = arc.axes
    ca, cb = arc.center_ab
    corner = arc.start if leaving else arc.end
    sign = 1.0 if arc.sweep > 0 else -1.0
    t2 = _turned(arc, corner, sign * alpha if leaving else -sign * alpha)
    centre = [0.0, 0.0, 0.0]
    centre[a], centre[b], centre[n] = fa, fb, corner[n]
    centre = tuple(centre)
    t1 = tuple(p - d1 * u for p, u in zip(corner, u_in))
    r2 = math.hypot(t2[a] - ca, t2[b] - cb)
    if leaving:
        fillet = BlendArc.through(t1, tuple(u_in), centre, rho, phi, t2, psi / phi)
        return d1, r2 * alpha, alpha, fillet, _arc_from(arc, t2, arc.end, sign * (abs(arc.sweep) - alpha))
    circle = [0.0, 0.0, 0.0]                                 # the circle's tangent at T2, in the arc's sense
    circle[a], circle[b] = -sign * (t2[b] - cb) / r2, sign * (t2[a] - ca) / r2
    return d1, r2 * alpha, alpha, BlendArc.through(t2, tuple(circle), centre, rho, phi, t1, 1.0 - psi / phi), None


def cut_end(path, arc, alpha: float):
    """The arc piece `path` (of `arc`) ending alpha before arc's end, on the circle of the end's radius."""
    sign = 1.0 if arc.sweep > 0 else -1.0
    return _arc_from(arc, path.start, _turned(arc, arc.end, -sign * alpha), sign * (abs(path.sweep) - alpha))


def _turned(arc, point, beta: float):
    """`point` turned by beta about the arc's centre in its plane."""
    a, b, n = arc.axes
    ca, cb = arc.center_ab
    ka, kb = point[a] - ca, point[b] - cb
    c, sn = math.cos(beta), math.sin(beta)
    p = [0.0, 0.0, 0.0]
    p[a], p[b], p[n] = ca + ka * c - kb * sn, cb + ka * sn + kb * c, point[n]
    return tuple(p)


def _arc_from(arc, start, end, sweep: float):
    """An ArcPath of arc's centre and plane from start to end sweeping `sweep` (a spiral if the radii differ)."""
    a, b, n = arc.axes
    ca, cb = arc.center_ab
    out = ArcPath.__new__(ArcPath)
    out.start, out.end, out.axes, out.center_ab = tuple(start), tuple(end), arc.axes, arc.center_ab
    out.r0 = math.hypot(start[a] - ca, start[b] - cb)
    out.r1 = math.hypot(end[a] - ca, end[b] - cb)
    out.theta0 = math.atan2(start[b] - cb, start[a] - ca)
    out.sweep = sweep
    out.n0, out.dn = start[n], 0.0
    out.length = 0.5 * (out.r0 + out.r1) * abs(sweep)
    out.u0, out.u1 = 0.0, 1.0
    return out


__all__ = ["line_arc", "planar", "cut_end", "SPIRAL_SHARE"]

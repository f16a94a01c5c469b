"""Path geometry: 3-D lines (seed §3.3.3) and any-plane circular/helical arcs (§3.3.4).

A path maps a distance along it (machine units) to a point; the interpolators
call `point(u)` with u = s/length in [0, 1]. `distance_to_path` is the contour
error (perpendicular for lines, radial plus helical for arcs) the simulator uses.
"""

from __future__ import annotations

import math

from console.gcode import arcs
from console.gcode.canon import Kind

TWO_PI = 2.0 * math.pi
# In-plane axis pair (first, second) and the normal axis for each plane, chosen so that
# first x second = normal (right-handed): G2 is clockwise seen from the normal's + side.
# The decoder's table, keyed by the records' plane (17/18/19 = int(Plane.XY/XZ/YZ)).
PLANE_AXES = {plane10 // 10: axes for plane10, axes in arcs.PLANE_AXES.items()}


class LinePath:
    """Straight line: direction cosines DCOSX/Y/Z (eq. 3.11) and DELTA (eq. 3.10)."""

    __slots__ = ("start", "end", "length", "dcos")

    def __init__(self, start, end):
        self.start = tuple(float(v) for v in start)
        self.end = tuple(float(v) for v in end)
        d = [e - s for s, e in zip(self.start, self.end)]
        self.length = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])      # eq. 3.10
        n = self.length or 1.0
        self.dcos = (d[0] / n, d[1] / n, d[2] / n)                            # eq. 3.11

    def point(self, u: float):
        if u >= 1.0:
            return self.end
        s0, e = self.start, self.end
        return (s0[0] + (e[0] - s0[0]) * u, s0[1] + (e[1] - s0[1]) * u, s0[2] + (e[2] - s0[2]) * u)

    def tangent(self, u: float):
        return self.dcos

    def axis_dirs(self, u0: float = 0.0, u1: float = 1.0):
        """Sign of each axis's motion at the start and at the end of [u0, u1]."""
        s = tuple(_sign(c) for c in self.dcos)
        return s, s


class ArcPath:
    """Arc or helix about `center` in a plane, swept `sweep_rad` (+ CCW, - CW)."""

    __slots__ = ("start", "end", "center_ab", "axes", "r0", "r1", "theta0", "sweep",
                 "n0", "dn", "length", "u0", "u1")

    def __init__(self, start, end, center, plane: int, direction: int, turns: int):
        self.start = tuple(float(v) for v in start)
        self.end = tuple(float(v) for v in end)
        a, b, n = PLANE_AXES[int(plane)]
        self.axes = (a, b, n)
        ca, cb = float(center[a]), float(center[b])
        self.center_ab = (ca, cb)
        self.r0 = math.hypot(self.start[a] - ca, self.start[b] - cb)
        self.r1 = math.hypot(self.end[a] - ca, self.end[b] - cb)
        self.theta0 = math.atan2(self.start[b] - cb, self.start[a] - ca)
        theta1 = math.atan2(self.end[b] - cb, self.end[a] - ca)
        ccw = direction >= 0
        sweep = (theta1 - self.theta0) % TWO_PI if ccw else (self.theta0 - theta1) % TWO_PI
        if sweep < 1e-12:
            sweep = TWO_PI                      # same start and end angle: a full circle
        sweep += TWO_PI * (max(int(turns), 1) - 1)
        self.sweep = sweep if ccw else -sweep
        self.n0 = self.start[n]
        self.dn = self.end[n] - self.start[n]
        r_mean = 0.5 * (self.r0 + self.r1)
        self.length = math.hypot(r_mean * sweep, self.dn)
        self.u0, self.u1 = 0.0, 1.0

    def point(self, u: float):
        if u >= 1.0:
            return self.end
        a, b, n = self.axes
        th = self.theta0 + self.sweep * u
        r = self.r0 + (self.r1 - self.r0) * u
        p = [0.0, 0.0, 0.0]
        p[a] = self.center_ab[0] + r * math.cos(th)
        p[b] = self.center_ab[1] + r * math.sin(th)
        p[n] = self.n0 + self.dn * u
        return (p[0], p[1], p[2])

    def tangent(self, u: float):
        """Unit feed-vector direction at u: eqs 3.13-3.14 (at right angles to the radius)."""
        a, b, n = self.axes
        th = self.theta0 + self.sweep * u
        r = self.r0 + (self.r1 - self.r0) * u
        ta = -math.sin(th) * r * self.sweep + math.cos(th) * (self.r1 - self.r0)
        tb = math.cos(th) * r * self.sweep + math.sin(th) * (self.r1 - self.r0)
        t = [0.0, 0.0, 0.0]
        t[a], t[b], t[n] = ta, tb, self.dn
        norm = math.sqrt(ta * ta + tb * tb + self.dn * self.dn) or 1.0
        return (t[0] / norm, t[1] / norm, t[2] / norm)

    def quadrant_splits(self):
        """u values strictly inside (0, 1) where an in-plane axis reverses (angles k*pi/2)."""
        th0, sw = self.theta0, self.sweep
        lo, hi = (th0, th0 + sw) if sw > 0 else (th0 + sw, th0)
        k = math.floor(lo / (math.pi / 2)) + 1
        out = []
        while k * math.pi / 2 < hi - 1e-12:
            u = (k * math.pi / 2 - th0) / sw
            if 1e-9 < u < 1 - 1e-9:
                out.append(u)
            k += 1
        return sorted(out)

    def axis_dirs(self, u0: float = 0.0, u1: float = 1.0):
        """Sign of each axis's motion just after u0 and just before u1 (one quadrant apart at most)."""
        eps = min(1e-6, (u1 - u0) * 1e-3)
        t0, t1 = self.tangent(u0 + eps), self.tangent(u1 - eps)
        return tuple(_sign(c) for c in t0), tuple(_sign(c) for c in t1)


def _sign(x: float, eps: float = 1e-12) -> int:
    return 1 if x > eps else (-1 if x < -eps else 0)


def path_of(kind: int, start, end, center, plane: int, direction: int, turns: int):
    """The geometry of one motion block, or None for a non-motion block."""
    if kind == Kind.ARC:
        return ArcPath(start, end, center, plane, direction, turns)
    if kind in (Kind.LINE, Kind.RAPID):
        return LinePath(start, end)
    return None


def end_dirs_of(path):
    """Direction of each axis's last motion along a path (an arc: within its last quadrant)."""
    if isinstance(path, ArcPath):
        cuts = path.quadrant_splits()
        d0, d1 = path.axis_dirs(cuts[-1] if cuts else 0.0, 1.0)
        # an axis whose tangent vanishes right at the end still moved just before it
        return tuple(e if e != 0 else s for s, e in zip(d0, d1))
    return path.axis_dirs()[1]


def _field(block, name):
    try:
        return block[name]
    except (TypeError, KeyError, IndexError, ValueError):
        return getattr(block, name)


def distance_to_path(point, block, start) -> float:
    """Contour error of `point` from the programmed path of `block` started at `start`."""
    kind = int(_field(block, "kind"))
    end = tuple(float(v) for v in _field(block, "end"))
    start = tuple(float(v) for v in start)
    if kind == Kind.ARC:
        arc = ArcPath(start, end, tuple(float(v) for v in _field(block, "center")),
                      int(_field(block, "plane")), int(_field(block, "direction")),
                      int(_field(block, "turns")))
        return _arc_distance(point, arc)
    return _line_distance(point, start, end)


def _line_distance(point, start, end) -> float:
    d = [e - s for s, e in zip(start, end)]
    w = [float(p) - s for p, s in zip(point, start)]
    dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
    t = 0.0 if dd == 0 else max(0.0, min(1.0, (w[0] * d[0] + w[1] * d[1] + w[2] * d[2]) / dd))
    q = [w[i] - t * d[i] for i in range(3)]
    return math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2])


def _arc_distance(point, arc: ArcPath) -> float:
    a, b, n = arc.axes
    pa, pb, pn = float(point[a]) - arc.center_ab[0], float(point[b]) - arc.center_ab[1], float(point[n])
    th = math.atan2(pb, pa)
    # the nearest turn of the sweep to this angle gives u (helix height, spiral radius)
    best = None
    turns = int(abs(arc.sweep) / TWO_PI) + 2
    for k in range(-1, turns + 1):
        rel = (th - arc.theta0) % TWO_PI if arc.sweep > 0 else (arc.theta0 - th) % TWO_PI
        u = (rel + TWO_PI * k) / abs(arc.sweep)
        u = max(0.0, min(1.0, u))
        q = arc.point(u)
        d = math.dist((float(point[0]), float(point[1]), float(point[2])), q)
        if u not in (0.0, 1.0):
            r = arc.r0 + (arc.r1 - arc.r0) * u
            d = math.hypot(math.hypot(pa, pb) - r, pn - (arc.n0 + arc.dn * u))
        best = d if best is None else min(best, d)
    return best

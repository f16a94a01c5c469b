"""path.ArcPath for arrays of arcs: lengths, quadrant cuts, piece lengths and axis directions, in numpy.

Every value a sample count depends on (radii, angles, sweep, length, cut positions)
is computed with the same float operations in the same order as ArcPath, so the
counts are identical: hypot and atan2 go through the math module element by
element (numpy's vectorised atan2 and hypot differ from libm in the last bit on
some inputs), the rest is IEEE arithmetic that numpy rounds as Python does.
Tangents only give signs (with ArcPath's 1e-12 margin), so numpy's sin and cos serve.
"""

from __future__ import annotations

import math

import numpy as np

from console.motion.path import PLANE_AXES, TWO_PI

HALF_PI = math.pi / 2
MAX_CUTS = 4_000_000        # more quadrant crossings than this (arcs of huge turn counts): the scalar path


def signs(x: np.ndarray) -> np.ndarray:
    """path._sign elementwise, as int8: +1 / -1 beyond 1e-12, else 0."""
    return (x > 1e-12).view(np.int8) - (x < -1e-12).view(np.int8)


def _exact(fn, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    return np.fromiter(map(fn, x.tolist(), y.tolist()), dtype=np.float64, count=len(x))


class ArcArrays:
    """m arcs from their start, end, centre (m, 3), plane (17/18/19), direction and turns (m,)."""

    def __init__(self, start, end, center, plane, direction, turns):
        m = len(plane)
        rows = np.arange(m)
        table = np.array([PLANE_AXES.get(p, (0, 1, 2)) for p in range(20)], dtype=np.int64)
        axes = table[np.asarray(plane, dtype=np.int64)]
        self.a, self.b, self.n = axes[:, 0], axes[:, 1], axes[:, 2]
        ca, cb = center[rows, self.a], center[rows, self.b]
        sa, sb = start[rows, self.a] - ca, start[rows, self.b] - cb
        ea, eb = end[rows, self.a] - ca, end[rows, self.b] - cb
        self.r0, self.r1 = _exact(math.hypot, sa, sb), _exact(math.hypot, ea, eb)
        self.theta0 = _exact(math.atan2, sb, sa)
        theta1 = _exact(math.atan2, eb, ea)
        ccw = np.asarray(direction) >= 0
        sweep = np.where(ccw, np.remainder(theta1 - self.theta0, TWO_PI), np.remainder(self.theta0 - theta1, TWO_PI))
        sweep = np.where(sweep < 1e-12, TWO_PI, sweep)
        sweep = sweep + TWO_PI * (np.maximum(np.asarray(turns, dtype=np.int64), 1) - 1)
        self.sweep = np.where(ccw, sweep, -sweep)
        self.dn = end[rows, self.n] - start[rows, self.n]
        r_mean = 0.5 * (self.r0 + self.r1)
        arc_len = r_mean * sweep
        self.length = np.abs(arc_len)               # math.hypot(x, 0.0) is |x| exactly: planar arcs
        helix = np.flatnonzero(self.dn != 0.0)
        self.length[helix] = _exact(math.hypot, arc_len[helix], self.dn[helix])

    def __len__(self) -> int:
        return len(self.r0)

    def dirs_at(self, arc: np.ndarray, u: np.ndarray) -> np.ndarray:
        """(len(u), 3) int8 signs of ArcPath.tangent(u) of the arcs `arc` (indices)."""
        th = self.theta0[arc] + self.sweep[arc] * u
        r0, dr, sw = self.r0[arc], self.r1[arc] - self.r0[arc], self.sweep[arc]
        r = r0 + dr * u
        s, c = np.sin(th), np.cos(th)
        ta = -s * r * sw + c * dr
        tb = c * r * sw + s * dr
        dn = self.dn[arc]
        norm = np.sqrt(ta * ta + tb * tb + dn * dn)
        norm[norm == 0.0] = 1.0
        out = np.zeros((len(arc), 3), dtype=np.int8)
        flat, at = out.ravel(), np.arange(0, 3 * len(arc), 3)      # flat indices: faster than 2-D ones
        flat[at + self.a[arc]] = signs(ta / norm)
        flat[at + self.b[arc]] = signs(tb / norm)
        flat[at + self.n[arc]] = signs(dn / norm)
        return out

    def axis_dirs(self, arc, u0, u1) -> tuple[np.ndarray, np.ndarray]:
        """ArcPath.axis_dirs(u0, u1) for each arc index: the signs just after u0 and just before u1."""
        eps = np.minimum(1e-6, (u1 - u0) * 1e-3)
        both = self.dirs_at(np.concatenate((arc, arc)), np.concatenate((u0 + eps, u1 - eps)))
        return both[:len(arc)], both[len(arc):]

    def quadrant_cuts(self) -> tuple[np.ndarray, np.ndarray] | None:
        """(arc index, u) of every ArcPath.quadrant_splits() value, sorted by arc then u; None if too many."""
        th0, sw = self.theta0, self.sweep
        lo = np.where(sw > 0, th0, th0 + sw)
        hi = np.where(sw > 0, th0 + sw, th0)
        k0 = np.floor(lo / HALF_PI) + 1
        count = np.maximum(np.floor((hi - lo) / HALF_PI) + 2, 0).astype(np.int64)   # candidates, a few too many
        if int(count.sum()) > MAX_CUTS:
            return None
        arc = np.repeat(np.arange(len(sw)), count)
        first = np.cumsum(count) - count
        rank = np.arange(len(arc)) - first[arc]
        # sorted by arc, then u: u rises with k on a counter-clockwise arc and falls on a clockwise one,
        # so a clockwise arc's candidates are taken in reverse (what a lexsort by (arc, u) gives)
        rank = np.where(sw[arc] > 0, rank, count[arc] - 1 - rank)
        k = k0[arc] + rank
        angle = k * math.pi / 2
        u = (angle - th0[arc]) / sw[arc]
        keep = (angle < hi[arc] - 1e-12) & (1e-9 < u) & (u < 1 - 1e-9)   # the loop's bound holds for a prefix
        return arc[keep], u[keep]

    def reversing_axis(self, arc, u) -> np.ndarray:
        """stream._reversing_axis: at angle k*pi/2 the in-plane axis whose tangent vanishes."""
        k = np.rint((self.theta0[arc] + self.sweep[arc] * u) / HALF_PI).astype(np.int64)
        return np.where(k % 2 == 0, self.a[arc], self.b[arc])

    def end_dirs(self, cuts) -> np.ndarray:
        """path.end_dirs_of for every arc: the directions within its last quadrant."""
        arc, u = cuts
        last = np.zeros(len(self))
        if len(arc):
            ends = np.flatnonzero(np.r_[arc[1:] != arc[:-1], True])
            last[arc[ends]] = u[ends]
        every = np.arange(len(self))
        d0, d1 = self.axis_dirs(every, last, np.ones(len(self)))
        return np.where(d1 != 0, d1, d0)

"""Pieces of a blended run (G61 exact path, G64 P): straight lines, corner blend arcs, programmed arcs.

A run of moves is cut into pieces, each with one speed limit and one
tangential acceleration limit (BLU, BLU/sample, BLU/sample^2). In G64 a corner
between two lines is replaced by a circular arc tangent to both, as large as
the tolerance P and half of each line allow; other junctions (G61, arcs) keep
the corner and limit the speed so the velocity jump in one sample stays inside
half of each axis's acceleration (the sample that crosses such a junction
changes its speed by at most the other half). On curved pieces 78% of the
acceleration goes to the centripetal v^2/r and 60% to the speed change: the two
are at right angles, so each axis sees at most sqrt(0.78^2 + 0.6^2) = 98.4% of
its limit (the rest is room for the samples' chords). A corner kept sharp next to
a curved piece may jump by CURVED_JUMP_SHARE only: the jump comes on top of the
centripetal part (with 65% + 50% and the half jump, LinuxCNC's 51MeanderAve.ngc
exceeded the y limit by 3.6% at an arc-to-arc corner).
"""

from __future__ import annotations

import math

from console.motion.path import ArcPath, LinePath

CURVE_SHARE = 0.78          # of the acceleration: centripetal on curved pieces
TANGENT_SHARE = 0.6         # of the acceleration: speed change on curved pieces (at right angles to the above)
JUMP_SHARE = 0.5            # of each axis's acceleration: the velocity jump at a corner kept sharp
# ... next to a curved piece: jump + the crossing's speed change (1 - JUMP_SHARE) x TANGENT_SHARE at right
# angles to the centripetal part: 0.14 + sqrt(0.3^2 + 0.78^2) = 0.976 of the limit
CURVED_JUMP_SHARE = 0.14
TANGENT_RAD = 1e-9          # directions closer than this are one straight line
REVERSAL_RAD = math.pi - 1e-3   # a corner sharper than this is not rounded (it stops, nearly)


class Piece:
    """One piece of a run: a path with u = s / length in [0, 1] and its limits."""

    __slots__ = ("path", "L", "op", "ops", "acl", "dcl", "vgeo", "target", "vend",
                 "jump", "op_end", "full_end", "full_path", "rest_op", "s0")

    def __init__(self, path, length_blu: float, op, ops, acl: float, dcl: float, vgeo: float):
        self.path = path
        self.L = length_blu
        self.op = op                # the op reported while this piece runs (line, block, single block)
        self.ops = ops              # the ops whose feeds bound the speed (two for a corner blend)
        self.acl, self.dcl = acl, dcl
        self.vgeo = vgeo            # geometric speed limit (axes, centripetal), BLU/sample
        self.target = 0.0           # min(feed x override, vgeo), set by the look-ahead
        self.vend = 0.0             # planned speed limit at the end of this piece
        self.jump = 0.0             # junction after this piece: 0 = tangent, else its speed limit
        self.op_end = False         # this piece ends its op (a block end when op.block_end)
        self.full_end = None        # a line shortened by a blend: where its op really ends
        self.full_path = None       # an arc shortened by a fillet: its path before
        self.rest_op = 0.0          # units of the op's path after this piece
        self.s0 = 0.0               # BLU of the op's path before this piece (a line after a blend)

    def __repr__(self) -> str:
        return f"Piece({type(self.path).__name__}, L={self.L:.3f}, vend={self.vend:.4f})"


class BlendArc:
    """Circular arc from `start` (tangent u1) turning by theta toward u2 with radius r (machine units)."""

    __slots__ = ("start", "end", "u1", "n", "r", "theta", "centre", "length", "split")

    def __init__(self, corner, u1, u2, d: float, theta: float):
        self.u1 = u1
        self.theta = theta
        self.r = d / math.tan(0.5 * theta)
        self.start = tuple(c - a * d for c, a in zip(corner, u1))
        self.end = tuple(c + b * d for c, b in zip(corner, u2))
        cos_t = sum(a * b for a, b in zip(u1, u2))
        w = [b - cos_t * a for a, b in zip(u1, u2)]
        nw = math.sqrt(sum(c * c for c in w))
        self.n = tuple(c / nw for c in w)                         # toward the inside of the corner
        self.centre = tuple(p + self.r * c for p, c in zip(self.start, self.n))
        self.length = self.r * theta
        self.split = 0.5            # before this share of it the arc is within P of the move before the corner

    @classmethod
    def through(cls, start, u1, centre, r: float, theta: float, end, split: float):
        """The arc from `start` (tangent u1) about `centre` turning by theta, ending exactly on `end` (a fillet)."""
        arc = cls.__new__(cls)
        arc.start, arc.end, arc.u1, arc.centre, arc.r, arc.theta = start, end, u1, centre, r, theta
        arc.split = split
        arc.n = tuple((c - p) / r for c, p in zip(centre, start))
        arc.length = r * theta
        return arc

    def end_tangent(self):
        c, s = math.cos(self.theta), math.sin(self.theta)
        return tuple(a * c + b * s for a, b in zip(self.u1, self.n))

    def point(self, u: float):
        if u >= 1.0:
            return self.end
        phi = self.theta * u
        c, s, r = math.cos(phi), math.sin(phi), self.r
        o, n, t = self.centre, self.n, self.u1
        return (o[0] + r * (t[0] * s - n[0] * c), o[1] + r * (t[1] * s - n[1] * c),
                o[2] + r * (t[2] * s - n[2] * c))

    def max_tangent(self, k: int) -> float:
        """Largest |tangent component| of axis k over the arc: t(phi) = u1 cos(phi) + n sin(phi)."""
        a, b = self.u1[k], self.n[k]
        ends = max(abs(a), abs(a * math.cos(self.theta) + b * math.sin(self.theta)))
        phi = math.atan2(b, a) % math.pi                          # where |t_k| peaks (mod pi)
        return math.hypot(a, b) if phi <= self.theta else ends


class Limits:
    """Per-axis and path limits in BLU and samples, and the piece constructors that use them."""

    def __init__(self, params):
        p = params
        prof = p.profile
        self.blu = p.blu
        self.acl, self.dcl = p.acl_blu, p.dcl_blu
        self.axis_acc = tuple(p.accel_blu(a) if a > 0 else min(self.acl, self.dcl) for a in p.axis_max_accel)
        self.axis_vel = tuple(p.rate_blu(f) if f > 0 else math.inf for f in p.axis_max_feed)
        self.max_rate = p.rate_blu(prof.max_feed)

    def line(self, path, op, ops=None) -> Piece:
        u = path.dcos
        acl, dcl, v = self.acl, self.dcl, math.inf
        for k in range(3):
            c = abs(u[k])
            if c > 1e-12:
                acl = min(acl, self.axis_acc[k] / c)
                dcl = min(dcl, self.axis_acc[k] / c)
                v = min(v, self.axis_vel[k] / c)
        return Piece(path, path.length / self.blu, op, ops or (op,), acl, dcl, v)

    def _curve(self, path, op, ops, axes, radius_blu: float, tangent_max) -> Piece:
        a = min(self.acl, self.dcl, *(self.axis_acc[k] for k in axes))
        v = math.sqrt(CURVE_SHARE * a * radius_blu)
        for k in axes:
            c = tangent_max(k)
            if c > 1e-12:
                v = min(v, self.axis_vel[k] / c)
        at = TANGENT_SHARE * a
        return Piece(path, path.length / self.blu, op, ops, at, at, v)

    def blend(self, arc: BlendArc, op, ops) -> Piece:
        axes = [k for k in range(3) if abs(arc.u1[k]) > 1e-12 or abs(arc.n[k]) > 1e-12]
        return self._curve(arc, op, ops, axes, arc.r / self.blu, arc.max_tangent)

    def arc(self, path, op) -> Piece:
        """A programmed arc or helix (or a piece of one): centripetal limit on its smaller radius."""
        arc = getattr(path, "parent", path)
        a, b, n = arc.axes
        axes = [a, b] + ([n] if abs(arc.dn) > 0.0 else [])
        r = min(arc.r0, arc.r1)
        t_n = abs(arc.dn) / arc.length if arc.length > 0 else 0.0
        return self._curve(path, op, (op,), axes, r / self.blu, lambda k: t_n if k == n else 1.0)

    def piece(self, path, op) -> Piece:
        return self.line(path, op) if isinstance(path, LinePath) else self.arc(path, op)

    def jump_limit(self, u1, u2, share: float = JUMP_SHARE) -> float:
        """Speed at which the direction change u1 -> u2 in one sample stays within `share` of each axis."""
        v = math.inf
        for k in range(3):
            du = abs(u2[k] - u1[k])
            if du > 1e-12:
                v = min(v, share * self.axis_acc[k] / du)
        return v


def end_tangent(path):
    return path.dcos if isinstance(path, LinePath) else path.tangent(1.0)


def start_tangent(path):
    return path.dcos if isinstance(path, LinePath) else path.tangent(0.0)


def turn_angle(u1, u2) -> float:
    c = max(-1.0, min(1.0, u1[0] * u2[0] + u1[1] * u2[1] + u1[2] * u2[2]))
    # acos loses precision near 1: the chord |u2 - u1| = 2 sin(theta/2) does not
    chord = math.sqrt(sum((b - a) ** 2 for a, b in zip(u1, u2)))
    return 2.0 * math.asin(min(1.0, 0.5 * chord)) if c > 0 else math.acos(c)


def blend_distance(theta: float, tol: float, len1: float, len2: float) -> float:
    """Tangent length d of the corner arc: deviation r(1 - cos(theta/2)) <= tol, d <= half of each line."""
    half = 0.5 * theta
    # r (1 - cos) = tol with d = r tan: d = tol tan / (1 - cos); 1 - cos = 2 sin^2(theta/4)
    d_tol = tol * math.tan(half) / (2.0 * math.sin(0.5 * half) ** 2)
    return min(d_tol, 0.5 * len1, 0.5 * len2)


def is_arc(path) -> bool:
    return isinstance(getattr(path, "parent", path), ArcPath)

"""blend.py's limits and corner geometry for arrays of moves (the blended estimate's pieces).

Each function is the elementwise twin of the one named in its docstring, so the
estimate builds the pieces the look-ahead builds (tests/motion/test_motion_estimate_blend.py).
"""

from __future__ import annotations

import math

import numpy as np

from console.motion.blend import CURVE_SHARE, CURVED_JUMP_SHARE, JUMP_SHARE, TANGENT_SHARE


def line_limits(lim, dcos):
    """Limits.line for every move as arrays: tangential accel, decel and speed limit."""
    c = np.abs(dcos)
    acc = np.asarray(lim.axis_acc)
    vel = np.asarray(lim.axis_vel)
    with np.errstate(divide="ignore"):
        per_a = np.where(c > 1e-12, acc / np.where(c > 1e-12, c, 1.0), np.inf)
        per_v = np.where(c > 1e-12, vel / np.where(c > 1e-12, c, 1.0), np.inf)
    return (np.minimum(lim.acl, per_a.min(axis=1)), np.minimum(lim.dcl, per_a.min(axis=1)),
            per_v.min(axis=1))


def turn_angles(u1, u2):
    """blend.turn_angle for arrays of unit vectors."""
    c = np.clip((u1 * u2).sum(axis=1), -1.0, 1.0)
    chord = np.sqrt(((u2 - u1) ** 2).sum(axis=1))
    return np.where(c > 0, 2.0 * np.arcsin(np.minimum(1.0, 0.5 * chord)), np.arccos(c))


def blend_distances(theta, tol, len1, len2):
    """blend.blend_distance for arrays."""
    half = 0.5 * theta
    with np.errstate(divide="ignore", invalid="ignore"):
        d_tol = tol * np.tan(half) / (2.0 * np.sin(0.5 * half) ** 2)
    return np.minimum(np.where(np.isfinite(d_tol), d_tol, 0.0), np.minimum(0.5 * len1, 0.5 * len2))


def jump_limits(lim, u1, u2, curved):
    """Limits.jump_limit for arrays (CURVED_JUMP_SHARE where `curved`: a junction next to a curved piece)."""
    du = np.abs(u2 - u1)
    acc = np.asarray(lim.axis_acc)
    share = np.where(curved, CURVED_JUMP_SHARE, JUMP_SHARE)[:, None]
    with np.errstate(divide="ignore"):
        v = np.where(du > 1e-12, share * acc / np.where(du > 1e-12, du, 1.0), np.inf)
    return v.min(axis=1)


def blend_limits(lim, u1, u2, theta, d, ok):
    """Limits.blend of the corner arcs (BlendArc's radius, normal and per-axis tangent peaks) as arrays."""
    safe = np.where(ok, theta, 1.0)
    r = np.where(ok, d / np.tan(0.5 * safe), 0.0)
    cos_t = (u1 * u2).sum(axis=1)
    w = u2 - cos_t[:, None] * u1
    nw = np.sqrt((w * w).sum(axis=1))
    nrm = w / np.where(nw > 0, nw, 1.0)[:, None]
    inplane = (np.abs(u1) > 1e-12) | (np.abs(nrm) > 1e-12)
    acc = np.asarray(lim.axis_acc)
    a = np.minimum(min(lim.acl, lim.dcl), np.where(inplane, acc, np.inf).min(axis=1))
    v = np.sqrt(CURVE_SHARE * a * r / lim.blu)
    # largest |tangent| of each axis over the arc: t(phi) = u1 cos(phi) + n sin(phi)
    ends = np.maximum(np.abs(u1), np.abs(u1 * np.cos(safe)[:, None] + nrm * np.sin(safe)[:, None]))
    phi = np.mod(np.arctan2(nrm, u1), math.pi)
    peak = np.where(phi <= safe[:, None], np.hypot(u1, nrm), ends)
    vel = np.asarray(lim.axis_vel)
    with np.errstate(divide="ignore"):
        per_v = np.where(inplane & (peak > 1e-12), vel / np.where(peak > 1e-12, peak, 1.0), np.inf)
    v = np.minimum(v, per_v.min(axis=1))
    return {"L": r * safe / lim.blu, "v": v, "at": TANGENT_SHARE * a}

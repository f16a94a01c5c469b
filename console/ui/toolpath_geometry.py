"""Canonical blocks -> preview polylines (feeds and rapids, arcs expanded), decimated for big programs."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from console.gcode.canon import Kind

# In-plane axes (a, b) of each arc plane, ordered so that +1 is counter-clockwise seen from +normal.
_PLANE_AXES = {17: (0, 1, 2), 18: (2, 0, 1), 19: (1, 2, 0)}
MAX_POINTS = 60_000          # points kept for the preview; beyond, every polyline is thinned
ARC_SEGMENTS_PER_TURN = 48


@dataclass(frozen=True)
class Toolpath:
    feed: np.ndarray          # (n, 3) points, NaN rows separate disconnected pieces
    rapid: np.ndarray         # (m, 3)
    extents_min: tuple[float, float, float]
    extents_max: tuple[float, float, float]
    decimated: bool


def build_toolpath(blocks: np.ndarray, start=(0.0, 0.0, 0.0), max_points: int = MAX_POINTS) -> Toolpath:
    """Walk the motion blocks from `start`; feeds and rapids as two NaN-separated polylines."""
    pos = np.array(start, dtype=float)
    feed: list[np.ndarray] = []
    rapid: list[np.ndarray] = []
    gap = np.full((1, 3), np.nan)
    for rec in blocks:
        kind = int(rec["kind"])
        end = np.array(rec["end"], dtype=float)
        if kind == Kind.RAPID:
            rapid += [np.vstack([pos, end]), gap]
        elif kind == Kind.LINE:
            feed += [np.vstack([pos, end]), gap]
        elif kind == Kind.ARC:
            feed += [arc_points(pos, end, np.array(rec["center"], float), int(rec["plane"]),
                                int(rec["direction"]), int(rec["turns"])), gap]
        else:
            continue
        pos = end
    feed_pts = np.vstack(feed) if feed else np.zeros((0, 3))
    rapid_pts = np.vstack(rapid) if rapid else np.zeros((0, 3))
    total = len(feed_pts) + len(rapid_pts)
    decimated = total > max_points
    if decimated:
        feed_pts = _thin(feed_pts, max_points * max(len(feed_pts), 1) // max(total, 1))
        rapid_pts = _thin(rapid_pts, max_points * max(len(rapid_pts), 1) // max(total, 1))
    both = np.vstack([feed_pts, rapid_pts, np.array([start], float)])
    finite = both[np.isfinite(both).all(axis=1)]
    lo = tuple(float(v) for v in finite.min(axis=0))
    hi = tuple(float(v) for v in finite.max(axis=0))
    return Toolpath(feed_pts, rapid_pts, lo, hi, decimated)


def arc_points(start: np.ndarray, end: np.ndarray, center: np.ndarray, plane: int, direction: int,
               turns: int) -> np.ndarray:
    """Points along an arc or helix; the normal axis moves linearly (spiral if radii differ)."""
    a, b, n = _PLANE_AXES.get(plane, _PLANE_AXES[17])
    a0 = math.atan2(start[b] - center[b], start[a] - center[a])
    a1 = math.atan2(end[b] - center[b], end[a] - center[a])
    r0 = math.hypot(start[a] - center[a], start[b] - center[b])
    r1 = math.hypot(end[a] - center[a], end[b] - center[b])
    extra = 2 * math.pi * max(turns - 1, 0)
    if direction >= 0:
        sweep = (a1 - a0) % (2 * math.pi) or 2 * math.pi
        sweep += extra
    else:
        sweep = -((a0 - a1) % (2 * math.pi) or 2 * math.pi) - extra
    count = max(2, int(abs(sweep) / (2 * math.pi) * ARC_SEGMENTS_PER_TURN) + 2)
    t = np.linspace(0.0, 1.0, count)
    ang = a0 + sweep * t
    rad = r0 + (r1 - r0) * t
    pts = np.empty((count, 3))
    pts[:, a] = center[a] + rad * np.cos(ang)
    pts[:, b] = center[b] + rad * np.sin(ang)
    pts[:, n] = start[n] + (end[n] - start[n]) * t
    pts[-1] = end
    return pts


def _thin(points: np.ndarray, keep: int) -> np.ndarray:
    if len(points) <= keep or keep < 2:
        return points if keep >= 2 else points[:0]
    stride = math.ceil(len(points) / keep)
    idx = np.arange(0, len(points), stride)
    # NaN separators must survive thinning or distant pieces get joined by false lines
    seps = np.flatnonzero(~np.isfinite(points[:, 0]))
    near = np.concatenate([seps - 1, seps, seps + 1])
    idx = np.union1d(idx, near[(near >= 0) & (near < len(points))])
    return points[idx]


VIEWS = {"XY": (0, 1), "XZ": (0, 2), "YZ": (1, 2)}


def project(points: np.ndarray, view: str) -> tuple[np.ndarray, np.ndarray]:
    """The two machine axes shown in a view (horizontal, vertical)."""
    h, v = VIEWS[view]
    return points[:, h], points[:, v]

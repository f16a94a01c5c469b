"""Canonical blocks -> preview polylines (feeds and rapids, arcs expanded), decimated for big programs."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from console.gcode.canon import Kind

# In-plane axes (a, b) of each arc plane, ordered so that +1 is counter-clockwise seen from +normal.
_PLANE_AXES = {17: (0, 1, 2), 18: (2, 0, 1), 19: (1, 2, 0)}
MAX_POINTS = 60_000          # points kept for the preview; beyond, blocks are subsampled
ARC_SEGMENTS_PER_TURN = 48


@dataclass(frozen=True)
class Toolpath:
    feed: np.ndarray          # (n, 3) points, NaN rows separate disconnected pieces
    rapid: np.ndarray         # (m, 3)
    extents_min: tuple[float, float, float]
    extents_max: tuple[float, float, float]
    decimated: bool


def build_toolpath(blocks: np.ndarray, start=(0.0, 0.0, 0.0), max_points: int = MAX_POINTS) -> Toolpath:
    """Feeds and rapids as two NaN-separated polylines; lines vectorised, only arcs walked one by one."""
    kinds = blocks["kind"] if len(blocks) else np.zeros(0, np.uint8)
    motion = blocks[np.isin(kinds, (Kind.RAPID, Kind.LINE, Kind.ARC))]
    decimated = len(motion) * 3 > max_points
    if decimated:  # a coarser path through every k-th end point; arcs become chords
        keep = np.unique(np.append(np.arange(0, len(motion), math.ceil(len(motion) * 3 / max_points)),
                                   len(motion) - 1))
        motion = motion[keep].copy()
        motion["kind"][motion["kind"] == Kind.ARC] = Kind.LINE
    ends = np.asarray(motion["end"], float).reshape(-1, 3)
    starts = np.vstack([np.array(start, float)[None, :], ends[:-1]]) if len(ends) else ends
    kind = np.asarray(motion["kind"]) if len(motion) else np.zeros(0, np.uint8)
    rapid_pts = _segments(starts[kind == Kind.RAPID], ends[kind == Kind.RAPID])
    pieces = [_segments(starts[kind == Kind.LINE], ends[kind == Kind.LINE])]
    gap = np.full((1, 3), np.nan)
    for i in np.flatnonzero(kind == Kind.ARC):
        rec = motion[i]
        pieces += [arc_points(starts[i], ends[i], np.array(rec["center"], float), int(rec["plane"]),
                              int(rec["direction"]), int(rec["turns"])), gap]
    feed_pts = np.vstack(pieces)
    both = np.vstack([ends, np.array([start], float)])
    lo = tuple(float(v) for v in both.min(axis=0))
    hi = tuple(float(v) for v in both.max(axis=0))
    for pts in (feed_pts, rapid_pts):   # arcs bulge past their end points
        finite = pts[np.isfinite(pts).all(axis=1)]
        if len(finite):
            lo = tuple(min(a, float(b)) for a, b in zip(lo, finite.min(axis=0)))
            hi = tuple(max(a, float(b)) for a, b in zip(hi, finite.max(axis=0)))
    return Toolpath(feed_pts, rapid_pts, lo, hi, decimated)


def _segments(starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """Rows start, end, NaN for every segment."""
    out = np.full((len(starts) * 3, 3), np.nan)
    out[0::3], out[1::3] = starts, ends
    return out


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


VIEWS = {"XY": (0, 1), "XZ": (0, 2), "YZ": (1, 2)}


def project(points: np.ndarray, view: str) -> tuple[np.ndarray, np.ndarray]:
    """The two machine axes shown in a view (horizontal, vertical)."""
    h, v = VIEWS[view]
    return points[:, h], points[:, v]

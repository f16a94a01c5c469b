"""Contour error per sample (seed §2.4, §4.3): distance of the actual position from the commanded path.

Lines: the perpendicular distance to the programmed segment (clamped to its
ends, so a corner being cut counts). Arcs: the radial error in the arc's
plane, actual radius minus programmed radius (negative = inside). Vectorised
over the samples of each block, so it costs nothing inside the sample loop.
"""

from __future__ import annotations

import numpy as np

from console.gcode.canon import Kind, Plane

# in-plane axis pair of each arc plane
PLANE_PAIRS = {int(Plane.XY): (0, 1), int(Plane.XZ): (0, 2), int(Plane.YZ): (1, 2)}
MOTION = (int(Kind.RAPID), int(Kind.LINE), int(Kind.ARC))


def block_starts(blocks: np.ndarray, start) -> np.ndarray:
    """(n, 3) start point of every block: the end of the motion block before it."""
    starts = np.empty((len(blocks), 3))
    here = np.asarray(start, dtype=float).copy()
    for i, b in enumerate(blocks):
        starts[i] = here
        if int(b["kind"]) in MOTION:
            here = np.asarray(b["end"], dtype=float).copy()
    return starts


def segment_distance(points: np.ndarray, a, b) -> np.ndarray:
    """Distance of each point (n, 3) from the segment a-b."""
    a = np.asarray(a, dtype=float)
    d = np.asarray(b, dtype=float) - a
    w = points - a
    dd = float(d @ d)
    t = np.zeros(len(points)) if dd == 0.0 else np.clip(w @ d / dd, 0.0, 1.0)
    return np.linalg.norm(w - t[:, None] * d, axis=1)


def signed_line_error(points: np.ndarray, a, b, pair: tuple[int, int]) -> np.ndarray:
    """Signed perpendicular error of points from the line a-b within a plane (+ = left of travel)."""
    i, j = pair
    a = np.asarray(a, dtype=float)
    d = np.asarray(b, dtype=float) - a
    n = float(np.hypot(d[i], d[j])) or 1.0
    w = points - a
    return (d[i] * w[:, j] - d[j] * w[:, i]) / n


def radial_error(points: np.ndarray, block, start) -> np.ndarray:
    """Actual radius minus programmed radius, in the arc's plane (the mean of start/end radius)."""
    i, j = PLANE_PAIRS[int(block["plane"])]
    c = np.asarray(block["center"], dtype=float)
    s = np.asarray(start, dtype=float)
    e = np.asarray(block["end"], dtype=float)
    r = 0.5 * (np.hypot(s[i] - c[i], s[j] - c[j]) + np.hypot(e[i] - c[i], e[j] - c[j]))
    return np.hypot(points[:, i] - c[i], points[:, j] - c[j]) - r


def contour_errors(blocks: np.ndarray, start, block_index: np.ndarray, points: np.ndarray,
                   feed_only: bool = False) -> np.ndarray:
    """Contour error of each sample's point against the path around that sample's block.

    The path near a sample is its block and the motion block before it: at a
    block change the axes are still finishing the previous move, which is
    on the path, so the smaller of the two errors is taken. Arcs give the
    signed radial error, lines the (unsigned) distance to the segment;
    samples of non-motion blocks (dwell, spindle, ...) and before the first
    block are measured from the point where the tool should stand. With
    feed_only, samples of rapid and non-motion blocks are NaN (not cutting).
    """
    out = np.zeros(len(points))
    if len(points) == 0:
        return out
    starts = block_starts(blocks, start) if len(blocks) else np.zeros((0, 3))
    prev = _previous_motion(blocks)
    for k, group in block_groups(block_index):
        pts = points[group]
        err = _block_error(blocks, starts, start, k, pts)
        if 0 <= k < len(blocks) and prev[k] >= 0:
            before = _block_error(blocks, starts, start, int(prev[k]), pts)
            err = np.where(np.abs(before) < np.abs(err), before, err)
        if feed_only and not (0 <= k < len(blocks) and int(blocks[k]["kind"]) in FEED):
            err = np.full(len(pts), np.nan)
        out[group] = err
    return out


FEED = (int(Kind.LINE), int(Kind.ARC))


def block_groups(block_index: np.ndarray):
    """(block, sample indices) for each block the samples visit: one sort, not a mask over every sample per block."""
    order = np.argsort(block_index, kind="stable")
    bounds = np.flatnonzero(np.diff(block_index[order])) + 1
    for group in np.split(order, bounds):
        yield int(block_index[group[0]]), group


def _previous_motion(blocks) -> np.ndarray:
    """For each block, the index of the motion block before it (-1: none)."""
    prev = np.full(len(blocks), -1, dtype=np.int64)
    last = -1
    for i, b in enumerate(blocks):
        prev[i] = last
        if int(b["kind"]) in MOTION:
            last = i
    return prev


def _block_error(blocks, starts, start, k: int, pts: np.ndarray) -> np.ndarray:
    if k < 0 or k >= len(blocks):
        anchor = np.asarray(start, dtype=float) if k < 0 else _final_point(blocks, starts)
        return np.linalg.norm(pts - anchor, axis=1)
    b = blocks[k]
    kind = int(b["kind"])
    if kind == int(Kind.ARC):
        return radial_error(pts, b, starts[k])
    if kind in MOTION:
        return segment_distance(pts, starts[k], b["end"])
    return np.linalg.norm(pts - starts[k], axis=1)


def _final_point(blocks, starts) -> np.ndarray:
    last = blocks[-1]
    return np.asarray(last["end"], dtype=float) if int(last["kind"]) in MOTION else starts[-1]

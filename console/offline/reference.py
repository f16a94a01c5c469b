"""Figures of the reference itself (not of the mill): distance from the programmed path, axis speeds and accelerations."""

from __future__ import annotations

import numpy as np

from console.gcode.canon import Kind
from console.offline.axis_limits import limits_exceeded
from console.offline.contour import MOTION, _block_error, block_groups, block_starts
from console.offline.result import per_axis

ARC = int(Kind.ARC)
# a move shorter than this (units) does not move: the planner drops such pieces and blends across them
# (a CAM round-off line of 6.5e-14 mm in a corner was measured as the only move before the next block)
ZERO_LENGTH = 1e-9


def path_deviation(blocks, start, block_index, path_ref) -> float:
    """Largest distance of the planner's path point from the programmed path.

    A sample is measured against its block and the move before it that has a
    length (a blend arc starts in the block before; zero-length moves are skipped).
    """
    if len(path_ref) == 0:
        return 0.0
    starts = block_starts(blocks, start) if len(blocks) else np.zeros((0, 3))
    prev = _previous_real_move(blocks, starts)
    worst = 0.0
    for k, group in block_groups(block_index):
        pts = path_ref[group]
        err = np.abs(_block_error(blocks, starts, start, k, pts))
        if 0 <= k < len(blocks) and prev[k] >= 0:
            err = np.minimum(err, np.abs(_block_error(blocks, starts, start, int(prev[k]), pts)))
        worst = max(worst, float(err.max()))
    return worst


def _previous_real_move(blocks, starts) -> np.ndarray:
    """For each block, the last motion block before it that moves (-1: none).

    An arc that ends where it starts is a full circle, which moves; a line or rapid to where it is (within
    ZERO_LENGTH) does not.
    """
    prev = np.full(len(blocks), -1, dtype=np.int64)
    last = -1
    for i, b in enumerate(blocks):
        prev[i] = last
        kind = int(b["kind"])
        if kind in MOTION and (kind == ARC
                               or np.linalg.norm(np.asarray(b["end"], dtype=float) - starts[i]) > ZERO_LENGTH):
            last = i
    return prev


def axis_velocity_per_min(ref, hz: float) -> np.ndarray:
    """Largest |first difference| per axis, units/min (like feeds)."""
    if len(ref) < 2:
        return np.zeros(3)
    return np.abs(np.diff(ref, axis=0)).max(axis=0) * hz * 60.0


def axis_acceleration(ref, hz: float, start) -> np.ndarray:
    """Largest |second difference| per axis, units/s^2, from rest at `start` (as the reference began)."""
    if len(ref) == 0:
        return np.zeros(3)
    pts = np.vstack([start, start, ref])
    return np.abs(np.diff(pts, n=2, axis=0)).max(axis=0) * hz * hz


def reference_figures(blocks, start, block_index, ref, path_ref, hz: float) -> dict:
    """The simulate --json fields of the planned path and, apart, of the backlash compensation.

    max_axis_velocity/acceleration are the planned path's (path_ref): what the
    planner's limits bound, comparable with the profile's. The motor-side
    reference adds the backlash compensation (ref - path_ref: the offset
    ramp after each reversal, or takeup moves); its own peaks are
    max_takeup_velocity/acceleration.
    """
    takeup = np.asarray(ref, dtype=float) - np.asarray(path_ref, dtype=float)
    return {"max_path_deviation": path_deviation(blocks, start, block_index, path_ref),
            "max_axis_velocity": per_axis(axis_velocity_per_min(path_ref, hz)),
            "max_axis_acceleration": per_axis(axis_acceleration(path_ref, hz, start)),
            "max_takeup_velocity": per_axis(axis_velocity_per_min(takeup, hz)),
            "max_takeup_acceleration": per_axis(axis_acceleration(takeup, hz, np.zeros(3)))}


def program_tolerance(profile, blocks) -> float:
    """The largest deviation the program allows anywhere: G64 P plus Q (naive-CAM merge), 0 if it never blends."""
    from console.gcode.canon import Kind
    from console.motion.stream import MotionParams, path_tolerances
    params = MotionParams(profile)
    modes = blocks[blocks["kind"] == int(Kind.PATH_MODE)]
    tol = profile.path_tolerance + profile.naive_cam_tolerance if profile.path_mode == "G64" else 0.0
    for m in modes:
        code = round(float(m["p"]) * 10)
        if code == 640:
            p, q = path_tolerances(params, code, float(m["center"][0]), float(m["center"][1]))
            tol = max(tol, p + q)
    return tol


def planner_figures(profile, blocks, start, limit_samples: int = 5_000_000) -> dict:
    """Run the planner alone (no mill) and measure its path: the reference figures and the tolerance."""
    from console.motion import Planner, PlannerState
    planner = Planner(profile, blocks, start)
    path, ref, idx = [], [], []
    wait = (PlannerState.STOPPED, PlannerState.STEP_WAIT)
    while planner.tick() and len(path) < limit_samples:
        path.append(planner.path_ref_tuple), ref.append(planner.ref_tuple), idx.append(planner.block_index)
        if planner.state in wait:
            planner.resume()
    path = np.array(path).reshape(-1, 3)
    out = reference_figures(blocks, start, np.array(idx, dtype=np.int64), np.array(ref).reshape(-1, 3), path,
                            profile.sample_hz)
    out["path_velocity"] = out["max_axis_velocity"]          # the planned path's (older name, kept)
    out["path_acceleration"] = out["max_axis_acceleration"]
    out["limits_exceeded"] = limits_exceeded(profile, out["max_axis_velocity"], out["max_axis_acceleration"])
    out["tolerance"] = program_tolerance(profile, blocks)
    out["samples"] = planner.samples
    return out

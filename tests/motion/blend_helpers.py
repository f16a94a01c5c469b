"""Helpers for the blending tests: a bench profile with per-axis limits, a recorder, limit checks."""

from __future__ import annotations

import dataclasses

import numpy as np

from console.gcode.canon import Block, Kind
from console.motion import Planner, PlannerState
from console.offline import reference
from console.profile import load_profile

AXIS_FEED = {"x": 3000.0, "y": 2500.0, "z": 1500.0}       # mm/min
AXIS_ACCEL = {"x": 500.0, "y": 400.0, "z": 300.0}         # mm/s^2


def limited_profile(name="bench-mill-mm", mode="G64", tol=0.02, backlash="none", **motion):
    """A shipped profile with different limits per axis, in the given path mode."""
    prof = load_profile(name)
    scale = 1.0 if prof.units == "mm" else 1.0 / 25.4
    axes = {a: dataclasses.replace(ax, max_feed=AXIS_FEED[a] * scale, max_accel=AXIS_ACCEL[a] * scale)
            for a, ax in prof.axes.items()}
    return dataclasses.replace(prof, axes=axes, path_mode=mode, path_tolerance=tol * scale,
                               backlash_mode=backlash, **motion)


def mode_block(n, code, p=-1.0, q=-1.0):
    return Block(Kind.PATH_MODE, n, center=(p, q, 0.0), p=code)


def record(planner: Planner, limit=3_000_000, on_sample=None):
    """path_ref, ref and block index of every sample to DONE (M0/M1/single block resumed at once)."""
    path, ref, idx = [], [], []
    for k in range(limit):
        if on_sample is not None:
            on_sample(k, planner)
        if not planner.tick():
            break
        path.append(planner.path_ref_tuple if hasattr(planner, "path_ref_tuple") else tuple(planner.path_ref))
        ref.append(planner.ref_tuple)
        idx.append(planner.block_index)
        if planner.state in (PlannerState.STOPPED, PlannerState.STEP_WAIT):
            planner.resume()
    else:
        raise AssertionError("planner did not finish")
    return np.array(path).reshape(-1, 3), np.array(ref).reshape(-1, 3), np.array(idx, dtype=np.int64)


def axis_velocity(points, hz):
    """Largest |velocity| per axis, units/min, of a sampled reference (first differences)."""
    return np.abs(np.diff(points, axis=0)).max(axis=0) * hz * 60.0 if len(points) > 1 else np.zeros(3)


def axis_acceleration(points, hz, start):
    """Largest |acceleration| per axis, units/s^2 (second differences, from rest at `start`)."""
    if len(points) == 0:
        return np.zeros(3)
    pts = np.vstack([start, start, points, points[-1:], points[-1:]])
    return np.abs(np.diff(pts, n=2, axis=0)).max(axis=0) * hz * hz


def path_deviation(blocks, start, idx, points):
    """Largest distance of the samples from the programmed path (block and the last move with a length)."""
    return reference.path_deviation(blocks, start, idx, points)


def limits_of(profile):
    feed = np.array([profile.axes[a].max_feed for a in "xyz"])
    acc = np.array([profile.axes[a].max_accel for a in "xyz"])
    return feed, acc

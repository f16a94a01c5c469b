"""Predicted contour error of a 45-degree line and a circle in XY (§2.4), on the offline simulator.

The simulator (planner + CLU + simulated card) runs with the identified model
in place of the true plant: each axis's drive gain from its measured velocity
gain, the profile's tau, no backlash and no pitch error, so what is left is
what gain matching can change.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from console.profile import AXES


def identified_profile(profile, kt_true_per_s: dict[str, float], factors: dict[str, float]):
    """The profile with [sim] replaced by the identified drives and the given gain factors."""
    axes = dict(profile.axes)
    sim_axes = dict(profile.sim.axes) if profile.sim is not None else {}
    for a in AXES:
        ax = axes[a]
        m = profile.axis_model(a)
        kt = kt_true_per_s.get(a, m.kt_per_s)
        rpm = kt / (m.kdac_v_per_count * m.ke_counts_per_rad) * 60.0 / (2.0 * math.pi) * profile.dac_full_scale_v
        axes[a] = dataclasses.replace(ax, backlash=0.0, gain_factor=factors.get(a, ax.gain_factor), pitch_map=())
        if a in sim_axes:
            sim_axes[a] = dataclasses.replace(sim_axes[a], rpm_at_full_scale=rpm, tau_s=ax.drive.tau_s, backlash=0.0,
                                              pitch_error_amplitude=0.0)
    sim = dataclasses.replace(profile.sim, axes=sim_axes, noise_counts=0.0) if profile.sim is not None else None
    return dataclasses.replace(profile, axes=axes, sim=sim, backlash_mode="none")


def predict_contours(profile, kt_true_per_s: dict[str, float], factors: dict[str, float],
                     feed_per_min: float, size: float) -> dict[str, float]:
    """{"line45_max", "circle_max"}: the largest contour error of each path, machine units."""
    from console.gcode import decode_text
    from console.offline.runner import default_start, simulate
    model = identified_profile(profile, kt_true_per_s, factors)
    x, y, z = start = default_start(model)
    size = float(size)
    r = size / 2.0
    paths = {
        "line45_max": f"G90 G1 X{x + size:.5f} Y{y + size:.5f} F{feed_per_min:g}\nM2\n",
        "circle_max": f"G90 G2 X{x:.5f} Y{y:.5f} I{r:.5f} J0 F{feed_per_min:g}\nM2\n",
    }
    out = {}
    for name, text in paths.items():
        program = decode_text(text, model, "ngc", start=start)
        if program.errors:
            raise ValueError(f"contour test path refused: {program.errors[0].message}")
        trace = simulate(model, program.blocks, start=start, trace=True).trace
        xy = trace.actual[:, :2] - (x, y)
        if name == "line45_max":   # distance from the line through the start at 45 degrees
            err = (xy[:, 1] - xy[:, 0]) / math.sqrt(2.0)
        else:                      # radial error about the centre (x + r, y)
            err = np.hypot(xy[:, 0] - r, xy[:, 1]) - r
        out[name] = float(np.max(np.abs(err)))
    return out

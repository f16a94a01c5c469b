"""Predicted contour error of a 45-degree line and a circle in XY from the identified axis models (§2.4)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class AxisLoop:
    """One identified axis loop: the drive as measured, the compensator as the CLU runs it."""

    kt_per_s: float          # true hardware gain Kdac*Km*Ke (counts/s per DAC count)
    tau_s: float
    kp: float
    kd_s: float
    gain_factor: float
    ff1: float               # DAC counts per count/s
    counts_per_unit: float
    dac_limit: float


def trapezoid_s(length: float, feed_per_s: float, accel_per_s2: float, period_s: float) -> np.ndarray:
    """Distance along the path at each sample of a trapezoidal (or triangular) speed profile."""
    v = min(feed_per_s, math.sqrt(length * accel_per_s2))
    t_acc = v / accel_per_s2
    d_acc = 0.5 * accel_per_s2 * t_acc ** 2
    t_flat = (length - 2.0 * d_acc) / v
    total = 2.0 * t_acc + t_flat
    t = np.arange(0.0, total + 0.5, period_s)          # half a second of settling at the end
    s = np.where(t < t_acc, 0.5 * accel_per_s2 * t ** 2,
                 np.where(t < t_acc + t_flat, d_acc + v * (t - t_acc),
                          length - 0.5 * accel_per_s2 * np.clip(total - t, 0.0, None) ** 2))
    return np.minimum(s, length)


def simulate_xy(loops: tuple[AxisLoop, AxisLoop], ref: np.ndarray, period_s: float) -> np.ndarray:
    """Actual XY positions (units) for a reference (N, 2) in units; exact ZOH of Kt/(s(1+tau s))."""
    n = len(ref)
    out = np.zeros_like(ref)
    for k, lp in enumerate(loops):
        a = math.exp(-period_s / lp.tau_s)
        r = ref[:, k] * lp.counts_per_unit
        vel = np.gradient(r, period_s)
        x, v, e_prev = r[0], 0.0, 0.0
        for i in range(n):
            e = r[i] - x
            q = lp.gain_factor * (lp.kp * e + lp.kd_s / period_s * (e - e_prev) + lp.ff1 * vel[i])
            e_prev = e
            u = lp.kt_per_s * round(max(-lp.dac_limit, min(lp.dac_limit, q)))
            out[i, k] = x / lp.counts_per_unit
            x += u * period_s + (v - u) * lp.tau_s * (1.0 - a)
            v = u + (v - u) * a
    return out


def line_contour_error(loops, feed_per_min: float, accel_per_s2: float, period_s: float,
                       length: float = 2.0) -> float:
    """Largest perpendicular distance from a 45-degree line, in units."""
    s = trapezoid_s(length, feed_per_min / 60.0, accel_per_s2, period_s)
    direction = np.array([math.sqrt(0.5), math.sqrt(0.5)])
    act = simulate_xy(loops, np.outer(s, direction), period_s)
    normal = np.array([-direction[1], direction[0]])
    return float(np.max(np.abs(act @ normal)))


def circle_contour_error(loops, feed_per_min: float, accel_per_s2: float, period_s: float,
                         radius: float = 1.0) -> float:
    """Range of the radial error (max - min) over one full circle, in units."""
    s = trapezoid_s(2.0 * math.pi * radius, feed_per_min / 60.0, accel_per_s2, period_s)
    angle = s / radius
    ref = np.column_stack([radius * np.cos(angle), radius * np.sin(angle)])
    act = simulate_xy(loops, ref, period_s)
    radial = np.hypot(act[:, 0], act[:, 1]) - radius
    return float(radial.max() - radial.min())

"""Least-squares fit of the drive's first-order step response (§2.3.2): tau_m and speed, current-limit flags."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

TAU_MIN_S, TAU_MAX_S = 0.002, 2.0
TAU_TOLERANCE = 0.10          # a step whose tau is this far off the small steps' is not first order
RESIDUAL_FLOOR = 0.5          # in counts: below this a fit is as good as quantization allows


@dataclass(frozen=True)
class StepFit:
    """One open-loop voltage step, fitted with x = A + B t + C exp(-t/tau)."""

    dac_counts: int
    volts: float
    tau_s: float
    speed_counts_per_s: float     # final speed B
    residual_rms_counts: float
    samples: int
    accel_counts_per_s2: float    # initial acceleration of the fitted curve, B/tau
    current_limited: bool = False


def fit_step(t_s: np.ndarray, pos_counts: np.ndarray) -> tuple[float, float, float]:
    """Fit samples taken after a step starts; returns (tau_s, speed_counts_per_s, residual_rms_counts).

    For a fixed tau the model is linear in A, B, C, so the fit is a 1-D search on
    tau with a linear least-squares solve inside (variable projection). The start
    time of the step is absorbed by A and C, so it need not be known exactly.
    """
    t = np.asarray(t_s, dtype=float) - float(t_s[0])
    x = np.asarray(pos_counts, dtype=float)
    if len(t) < 5:
        raise ValueError("a step needs at least 5 samples")

    def residual(log_tau: float) -> tuple[float, np.ndarray]:
        tau = math.exp(log_tau)
        basis = np.column_stack([np.ones_like(t), t, np.exp(-t / tau)])
        coef, *_ = np.linalg.lstsq(basis, x, rcond=None)
        err = basis @ coef - x
        return float(np.dot(err, err)), coef

    grid = np.linspace(math.log(TAU_MIN_S), math.log(TAU_MAX_S), 60)
    costs = [residual(g)[0] for g in grid]
    best = int(np.argmin(costs))
    lo, hi = grid[max(best - 1, 0)], grid[min(best + 1, len(grid) - 1)]
    log_tau = golden_min(lambda g: residual(g)[0], lo, hi)
    cost, coef = residual(log_tau)
    return math.exp(log_tau), float(coef[1]), math.sqrt(cost / len(t))


def golden_min(f, lo: float, hi: float, iterations: int = 60) -> float:
    """The minimum of a unimodal f on [lo, hi] by golden-section search."""
    ratio = (math.sqrt(5.0) - 1.0) / 2.0
    a, b = lo, hi
    c, d = b - ratio * (b - a), a + ratio * (b - a)
    fc, fd = f(c), f(d)
    for _ in range(iterations):
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - ratio * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + ratio * (b - a)
            fd = f(d)
    return (a + b) / 2.0


def flag_current_limit(fits: list[StepFit]) -> list[StepFit]:
    """Mark the steps that stop being first order (current limit, §2.3.2).

    A linear drive keeps tau whatever the step; a current-limited one accelerates
    at a fixed rate, so its fitted tau grows with the step and the fit degrades.
    The reference is the smaller half of the steps by size.
    """
    if not fits:
        return []
    by_size = sorted(fits, key=lambda f: abs(f.dac_counts))
    small = by_size[: max(1, (len(by_size) + 1) // 2)]
    tau_ref = float(np.median([f.tau_s for f in small]))
    res_ref = max(float(np.median([f.residual_rms_counts for f in small])), RESIDUAL_FLOOR)
    biggest_small = abs(small[-1].dac_counts)
    out = []
    for f in fits:
        if abs(f.dac_counts) <= biggest_small:      # too small to reach the current limit
            out.append(StepFit(**{**f.__dict__, "current_limited": False}))
            continue
        off = abs(f.tau_s - tau_ref) / tau_ref > TAU_TOLERANCE
        poor = f.residual_rms_counts > 4.0 * res_ref
        out.append(StepFit(**{**f.__dict__, "current_limited": bool(off or poor)}))
    return out


@dataclass(frozen=True)
class DriveFit:
    """tau_m and Km from the first-order steps; Km in rad/s per volt at the motor."""

    tau_s: float
    tau_spread_s: float
    km_rad_per_s_per_v: float
    steps: tuple[StepFit, ...]
    friction_v: float = 0.0       # volts the drive takes before the motor turns (static friction)

    @property
    def linear_steps(self) -> int:
        return sum(not s.current_limited for s in self.steps)


def combine_steps(fits: list[StepFit], ke_counts_per_rad: float) -> DriveFit:
    """Mean tau of the linear steps weighted by speed; Km as the least-squares slope of speed on volts.

    A small step moves few counts per sample, so quantisation weighs more on its
    tau: weighting by speed gives each step the say its signal earns. The line
    speed = Km (V - V0) has an intercept: the friction deadband V0 takes the
    first volts of every step, and a slope through the origin would read it as
    a lower Km.
    """
    flagged = flag_current_limit(fits)
    good = [f for f in flagged if not f.current_limited] or flagged
    taus = np.array([f.tau_s for f in good])
    weights = np.array([abs(f.speed_counts_per_s) for f in good])
    volts = np.array([f.volts for f in good])
    speed_rad_s = np.array([f.speed_counts_per_s for f in good]) / ke_counts_per_rad
    km, friction = speed_line(volts, speed_rad_s)
    return DriveFit(float(np.average(taus, weights=weights)), float(taus.max() - taus.min()), km, tuple(flagged),
                    friction)


def speed_line(volts: np.ndarray, speed: np.ndarray) -> tuple[float, float]:
    """(slope, deadband) of speed = slope * (volts - deadband); through the origin with one voltage."""
    if len(set(np.round(volts, 9))) < 2:
        return float(np.dot(volts, speed) / np.dot(volts, volts)), 0.0
    slope, intercept = np.polyfit(volts, speed, 1)
    return float(slope), max(0.0, float(-intercept / slope))

"""Gain matching (§2.4, §5.2): velocity-loop gain = speed / following error; software factors to match."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SETTLE_LOOP_TIMES = 8.0        # skip this many loop time constants (1/K) after reaching speed


@dataclass(frozen=True)
class GainSample:
    speed_per_s: float
    ferror: float              # mean following error over the constant-speed window, units
    samples: int

    @property
    def gain_per_s(self) -> float:
        return self.speed_per_s / self.ferror


def constant_speed_gain(t_s: np.ndarray, ref: np.ndarray, ferr: np.ndarray, loop_gain_guess_per_s: float) -> GainSample:
    """Speed / mean following error over the part of a move where the reference speed is constant.

    The window starts a few loop time constants after the reference reaches
    speed, so the transient of the acceleration has died out.
    """
    t = np.asarray(t_s, float)
    r = np.asarray(ref, float)
    e = np.asarray(ferr, float)
    vel = np.diff(r) / np.diff(t)
    top = np.max(np.abs(vel))
    steady = np.abs(np.abs(vel) - top) <= 1e-6 * max(top, 1e-12)
    idx = np.flatnonzero(steady)
    if top <= 0 or len(idx) < 10:
        raise ValueError("the move never ran at constant speed")
    first, last = idx[0], idx[-1]
    skip = SETTLE_LOOP_TIMES / loop_gain_guess_per_s
    window = (t[1:] >= t[first] + skip) & (t[1:] <= t[last + 1]) & steady
    if window.sum() < 10:
        raise ValueError("the constant-speed part of the move is too short")
    w = np.flatnonzero(window) + 1
    return GainSample(float(top), float(np.abs(e[w].mean())), int(len(w)))


def matching_factors(gains_per_s: dict[str, float], factors: dict[str, float], target_per_s: float) -> dict[str, float]:
    """New gain factors that bring each measured velocity gain to the target."""
    return {a: factors[a] * target_per_s / g for a, g in gains_per_s.items()}


def mismatch_pct(gains_per_s: dict[str, float]) -> float:
    """Largest relative spread of the gains: (max - min) / mean, in percent."""
    values = np.array(list(gains_per_s.values()), float)
    return float(100.0 * (values.max() - values.min()) / values.mean())

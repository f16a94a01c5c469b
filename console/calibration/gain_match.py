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
    """Speed / mean following error over the last stretch of a trace where the reference speed is constant.

    The window starts a few loop time constants after the reference reaches
    speed, so the transient of the acceleration has died out. Only the last
    contiguous constant-speed stretch counts (a trace may hold earlier moves).
    """
    t = np.asarray(t_s, float)
    r = np.asarray(ref, float)
    e = np.asarray(ferr, float)
    vel = np.diff(r) / np.diff(t)
    moving = np.flatnonzero(np.abs(vel) > 0)
    if len(moving) == 0:
        raise ValueError("the move never ran at constant speed")
    top = vel[moving[-1]]
    for k in moving[::-1]:             # the speed of the last move's cruise: the largest of that move
        if np.sign(vel[k]) != np.sign(top):
            break
        if abs(vel[k]) > abs(top):
            top = vel[k]
    steady = np.abs(vel - top) <= 1e-6 * abs(top)
    idx = np.flatnonzero(steady)
    last = idx[-1]
    first = last
    while first > 0 and steady[first - 1]:
        first -= 1
    skip = SETTLE_LOOP_TIMES / loop_gain_guess_per_s
    w = np.arange(first, last + 1) + 1              # rows whose reference step is at cruise speed
    w = w[t[w] >= t[first + 1] + skip]
    if len(w) < 10:
        raise ValueError("the constant-speed part of the move is too short")
    return GainSample(float(abs(top)), float(abs(e[w].mean())), int(len(w)))


def matching_factors(gains_per_s: dict[str, float], factors: dict[str, float], target_per_s: float) -> dict[str, float]:
    """New gain factors that bring each measured velocity gain to the target."""
    return {a: factors[a] * target_per_s / g for a, g in gains_per_s.items()}


def mismatch_pct(gains_per_s: dict[str, float]) -> float:
    """Largest relative spread of the gains: (max - min) / mean, in percent."""
    values = np.array(list(gains_per_s.values()), float)
    return float(100.0 * (values.max() - values.min()) / values.mean())

"""Backlash statistics: lost motion from slow travel both ways, mean and spread, the proposal on the BLU."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SKIP_AFTER_CONTACT = 10      # samples after the table starts moving (it has caught up with the screw)
MIN_SAMPLES = 20


@dataclass(frozen=True)
class BacklashStats:
    mean: float           # machine units
    spread: float         # max - min of the samples
    std: float
    samples: int
    proposal: float       # the mean rounded to a whole number of counts (the CLU can do no finer)


def backlash_stats(samples: list[float], blu: float) -> BacklashStats:
    if not samples:
        raise ValueError("no backlash samples")
    values = np.asarray(samples, dtype=float)
    mean = float(values.mean())
    proposal = max(0.0, round(mean / blu) * blu)
    return BacklashStats(mean, float(values.max() - values.min()), float(values.std()), len(values),
                         round(proposal, 10))


def lost_motion(motor_travel: float, table_travel: float) -> float:
    """Backlash from one reversal: screw travel minus the travel the table made of it.

    Taking the table's own travel off corrects for however late the movement
    was noticed (sensor threshold, the operator's reaction on the dial gauge).
    """
    return abs(motor_travel) - abs(table_travel)


def first_motion(table: np.ndarray, threshold: float, direction: int) -> int | None:
    """Index of the first sample where the table is `threshold` on from where it stood, in `direction`.

    Only motion in the run's own direction counts: a table still carried the
    old way while the screw closes its following error is not the reversal.
    """
    moved = np.flatnonzero((np.asarray(table, float) - table[0]) * direction >= threshold)
    return int(moved[0]) if len(moved) else None


def contact_offset(motor: np.ndarray, table: np.ndarray, threshold: float) -> float:
    """Mean of table minus screw while the table is carried along (after it started moving).

    Moving slowly, the screw passes through the encoder counts at random
    phase, so the mean over many samples is free of the count quantisation
    that a single reading has. The last tenth (deceleration, rest) is left out.
    """
    motor = np.asarray(motor, float)
    table = np.asarray(table, float)
    direction = 1 if motor[-1] >= motor[0] else -1
    start = first_motion(table, threshold, direction)
    if start is None:
        raise ValueError("the table never moved: reverse further")
    lo, hi = start + SKIP_AFTER_CONTACT, len(motor) - max(1, len(motor) // 10)
    if hi - lo < MIN_SAMPLES:
        raise ValueError("too few samples with the table moving: reverse further")
    return float(np.mean(table[lo:hi] - motor[lo:hi]))


def backlash_from_runs(plus: tuple[np.ndarray, np.ndarray], minus: tuple[np.ndarray, np.ndarray],
                       threshold: float) -> float:
    """Lost motion between a run in + and a run in -: (table - screw) moving - less moving +."""
    return contact_offset(*minus, threshold) - contact_offset(*plus, threshold)

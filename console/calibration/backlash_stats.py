"""Backlash statistics: mean and spread of repeated measurements, the proposal rounded to the BLU."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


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

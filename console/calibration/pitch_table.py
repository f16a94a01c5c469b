"""Leadscrew pitch map from rotary-versus-table errors: forward/reverse trims as LinuxCNC COMP_FILE type 1."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PitchTable:
    """Trims are added to the commanded position so the table lands where it was told.

    pos[i] are nominal machine positions (strictly increasing); fwd[i] applies
    while the axis moves in +, rev[i] while it moves in -. Between points the
    trim is interpolated linearly; outside it is held at the end value.
    """

    pos: np.ndarray
    fwd: np.ndarray
    rev: np.ndarray

    def rows(self, decimals: int = 6) -> list[list[float]]:
        """[[position, forward, reverse], ...] for the profile's `pitch_map` key."""
        return [[round(float(p), decimals), round(float(f), decimals) + 0.0, round(float(r), decimals) + 0.0]
                for p, f, r in zip(self.pos, self.fwd, self.rev)]

    def trim(self, pos: float, direction: int) -> float:
        column = self.fwd if direction >= 0 else self.rev
        return float(np.interp(pos, self.pos, column))


def build_table(pos: np.ndarray, err_fwd: np.ndarray, err_rev: np.ndarray) -> PitchTable:
    """Table from measured errors (table reading minus commanded, both directions).

    The errors are taken relative to the first forward point, where the axis
    was referenced, so the map never shifts the whole axis; trims are the
    negated errors (motor = commanded - error puts the table on the command).
    """
    pos = np.asarray(pos, dtype=float)
    if len(pos) < 2 or np.any(np.diff(pos) <= 0):
        raise ValueError("pitch map positions must increase strictly, at least two")
    ref = float(err_fwd[0])
    return PitchTable(pos, -(np.asarray(err_fwd, float) - ref), -(np.asarray(err_rev, float) - ref))


def errors(table_pos: np.ndarray, commanded: np.ndarray) -> np.ndarray:
    return np.asarray(table_pos, float) - np.asarray(commanded, float)


def peak_error(err: np.ndarray, ref: float) -> float:
    """Peak position error: the largest distance of the table from its command, about the reference."""
    return float(np.max(np.abs(np.asarray(err, dtype=float) - ref)))


def points(start: float, end: float, spacing: float) -> np.ndarray:
    n = max(2, int(round((end - start) / spacing)) + 1)
    return np.linspace(start, end, n)

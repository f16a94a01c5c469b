"""Building BLOCK_DTYPE records: one tuple per canonical block, turned into a numpy array at the end."""

from __future__ import annotations

import numpy as np

from console.gcode.canon import BLOCK_DTYPE, Kind


def rec(kind: Kind, st, line: int, *, end=None, center=(0.0, 0.0, 0.0), feed: float = 0.0,
        p: float = 0.0, direction: int = 0, turns: int = 0) -> tuple:
    """One record; non-motion blocks carry the current position as their end."""
    return (int(kind), st.plane // 10, direction, turns, line, st.pos if end is None else end, center, feed, p)


def to_array(records: list[tuple]) -> np.ndarray:
    if not records:
        return np.zeros(0, dtype=BLOCK_DTYPE)
    return np.array(records, dtype=BLOCK_DTYPE)

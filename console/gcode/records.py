"""Building BLOCK_DTYPE records: one tuple per canonical block, turned into a numpy array at the end."""

from __future__ import annotations

import numpy as np

from console.gcode.canon import BLOCK_DTYPE, Kind


# the fields of a record tuple, by index (rec builds them in BLOCK_DTYPE's order)
KIND, DIRECTION, TURNS, END, CENTER = (BLOCK_DTYPE.names.index(n) for n in ("kind", "direction", "turns", "end",
                                                                          "center"))


def rec(kind: Kind, st, line: int, *, end=None, center=(0.0, 0.0, 0.0), feed: float = 0.0,
        p: float = 0.0, direction: int = 0, turns: int = 0) -> tuple:
    """One record; non-motion blocks carry the current position as their end."""
    return (int(kind), st.plane // 10, direction, turns, line, st.pos if end is None else end, center, feed, p,
            st.speed_rpm, st.spindle_dir, st.coolant)


def to_array(records) -> np.ndarray:
    """A list of record tuples, or a Sink, as one BLOCK_DTYPE array."""
    if isinstance(records, Sink):
        return records.array()
    if not records:
        return np.zeros(0, dtype=BLOCK_DTYPE)
    return np.array(records, dtype=BLOCK_DTYPE)


class Sink:
    """Output in order: record tuples from the interpreter and whole arrays from the fast path."""

    def __init__(self):
        self.pending: list[tuple] = []
        self.chunks: list[np.ndarray] = []

    def extend(self, records: list[tuple]) -> None:
        self.pending.extend(records)

    def add_array(self, array: np.ndarray) -> None:
        self._flush()
        self.chunks.append(array)

    def _flush(self) -> None:
        if self.pending:
            self.chunks.append(np.array(self.pending, dtype=BLOCK_DTYPE))
            self.pending = []

    def array(self) -> np.ndarray:
        self._flush()
        if not self.chunks:
            return np.zeros(0, dtype=BLOCK_DTYPE)
        return self.chunks[0] if len(self.chunks) == 1 else np.concatenate(self.chunks)

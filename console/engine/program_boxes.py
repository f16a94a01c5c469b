"""A loading program's per-move boxes, measured chunk by chunk, and a run's soft-limit check from them.

Measured whole at program_end, a 200,000-line program took 25-38 ms of CPU inside one sample, longer
than the serial card's 33 ms watchdog (issue 20); here each program_chunk (256 blocks) measures its
own moves, and a run checks the chunks' extents first, then the moves of the chunk that crosses a
limit. Kept per chunk, not in arrays of the program's length: under the engine's mlockall
(MCL_FUTURE) an allocation is faulted in whole at once (200,000 blocks: 21 ms of CPU).
"""

from __future__ import annotations

from bisect import bisect_right

import numpy as np

from console.engine.validate import check_boxes, limit_box
from console.gcode.canon import Kind
from console.gcode.extents import geometry


class ProgramBoxes:
    """Filled by add(chunk) in order; a move's box depends only on the previous move's end, so the
    boxes equal those of the whole program measured at once (the first move's aside: its box depends
    on where the machine stands at the run, and is measured then)."""

    def __init__(self, start):
        self.moves = 0
        self._blocks = 0
        self._last_end = np.asarray(start, dtype=np.float64).copy()
        self._parts: list[tuple] = []          # per chunk with moves: (lo, hi, line, block index of each move)
        self._first_move: list[int] = []
        self._first_row: list[int] = []
        self._extent_lo: list[np.ndarray] = []  # per chunk: its moves' lowest and highest point
        self._extent_hi: list[np.ndarray] = []

    def add(self, chunk: np.ndarray) -> None:
        geo = geometry(chunk, self._last_end)
        if len(geo.lo):
            local = np.flatnonzero(chunk["kind"] <= Kind.ARC)
            self._parts.append((geo.lo, geo.hi, geo.line, local + self._blocks))
            self._first_move.append(self.moves)
            self._first_row.append(int(local[0]) + self._blocks)
            self._extent_lo.append(geo.lo.min(axis=0))
            self._extent_hi.append(geo.hi.max(axis=0))
            self._last_end = chunk["end"][int(local[-1])].astype(np.float64)
            self.moves += len(geo.lo)
        self._blocks += len(chunk)

    def first_move_at_or_after(self, block: int) -> int:
        c = bisect_right(self._first_row, block) - 1
        if c < 0:
            return 0
        return self._first_move[c] + int(np.searchsorted(self._parts[c][3], block))

    def move_row(self, move: int) -> int:
        """The block index of move number `move`."""
        c = bisect_right(self._first_move, move) - 1
        return int(self._parts[c][3][move - self._first_move[c]])

    def check_from(self, move: int, profile, start) -> None:
        """Every move from `move` on inside the soft limits from `start` (BlockRefused names the first
        that is not): the chunks' extents, then the moves of the first chunk whose extent crosses."""
        if move >= self.moves:
            return
        c = bisect_right(self._first_move, move) - 1           # the chunk holding `move`
        self._check_part(c, move - self._first_move[c], profile, start)
        if c + 1 >= len(self._parts):
            return
        lo_lim, hi_lim = limit_box(profile, start)
        crossing = (np.array(self._extent_lo[c + 1:]) < lo_lim) | (np.array(self._extent_hi[c + 1:]) > hi_lim)
        bad = np.flatnonzero(crossing.any(axis=1))
        if len(bad):                        # the first chunk that crosses holds the first move that does
            self._check_part(int(bad[0]) + c + 1, 0, profile, start)

    def arrays(self) -> tuple:
        """(lo, hi, line, block index) of every move, whole (tests and tools: not in the loop)."""
        if not self._parts:
            return np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
        return tuple(np.concatenate(column) for column in zip(*self._parts))

    def _check_part(self, c: int, first: int, profile, start) -> None:
        lo, hi, line, _ = self._parts[c]
        check_boxes(lo[first:], hi[first:], line[first:], profile, start)

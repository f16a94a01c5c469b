"""A loading program's per-move boxes, measured chunk by chunk, and a run's soft-limit check from them.

Measured whole at program_end, a 200,000-line program took 25-38 ms of CPU inside one sample, longer
than the serial card's 33 ms watchdog (issue 20); here each program_chunk (256 blocks) measures its
own moves, and a run checks the chunks' extents first, then the moves of the chunks that cross a
limit: the loop's share per command stays bounded whatever the program's length.
"""

from __future__ import annotations

import numpy as np

from console.engine.validate import check_boxes, limit_box
from console.gcode.canon import Kind
from console.gcode.extents import geometry


class ProgramBoxes:
    """Filled by add(chunk) in order; a move's box depends only on the previous move's end, so the
    boxes equal those of the whole program measured at once (the first move's aside: its box depends
    on where the machine stands at the run, and is measured then)."""

    def __init__(self, total_blocks: int, start):
        self.lo = np.empty((total_blocks, 3))
        self.hi = np.empty((total_blocks, 3))
        self.line = np.empty(total_blocks, dtype=np.int64)
        self.rows = np.empty(total_blocks, dtype=np.int64)    # block index of each move
        self.moves = 0
        self._blocks = 0
        self._last_end = np.asarray(start, dtype=np.float64).copy()
        self._chunk_first: list[int] = []                       # first move of each chunk that has any
        self._chunk_lo: list[np.ndarray] = []
        self._chunk_hi: list[np.ndarray] = []

    def add(self, chunk: np.ndarray) -> None:
        geo = geometry(chunk, self._last_end)
        n, m = len(geo.lo), self.moves
        if n:
            self.lo[m:m + n], self.hi[m:m + n], self.line[m:m + n] = geo.lo, geo.hi, geo.line
            self.rows[m:m + n] = np.flatnonzero(chunk["kind"] <= Kind.ARC) + self._blocks
            self._last_end = chunk["end"][self.rows[m + n - 1] - self._blocks].astype(np.float64)
            self._chunk_first.append(m)
            self._chunk_lo.append(geo.lo.min(axis=0))
            self._chunk_hi.append(geo.hi.max(axis=0))
            self.moves = m + n
        self._blocks += len(chunk)

    def first_move_at_or_after(self, block: int) -> int:
        return int(np.searchsorted(self.rows[:self.moves], block))

    def check_from(self, move: int, profile, start) -> None:
        """Every move from `move` on inside the soft limits from `start` (BlockRefused names the first
        that is not): the chunks' extents, then the moves of the first chunk whose extent crosses."""
        if move >= self.moves:
            return
        firsts = np.asarray(self._chunk_first + [self.moves])
        c = int(np.searchsorted(firsts, move, side="right")) - 1    # the chunk holding `move`
        self._check_moves(move, int(firsts[c + 1]), profile, start)
        if c + 1 >= len(self._chunk_lo):
            return
        lo_lim, hi_lim = limit_box(profile, start)
        crossing = ((np.array(self._chunk_lo[c + 1:]) < lo_lim) | (np.array(self._chunk_hi[c + 1:]) > hi_lim))
        bad = np.flatnonzero(crossing.any(axis=1))
        if len(bad):                        # the first chunk that crosses holds the first move that does
            k = int(bad[0]) + c + 1
            self._check_moves(int(firsts[k]), int(firsts[k + 1]), profile, start)

    def _check_moves(self, a: int, b: int, profile, start) -> None:
        check_boxes(self.lo[a:b], self.hi[a:b], self.line[a:b], profile, start)

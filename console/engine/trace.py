"""The trace ring buffer: one TRACE_DTYPE row per sample, the last ~10 s, over any buffer (local or shared)."""

from __future__ import annotations

import numpy as np

from console.engine.api import TRACE_DTYPE

TRACE_SECONDS = 10.0
HEADER = np.dtype([("written", np.int64)])   # rows written since start (the next row goes at written % n)


def trace_rows(sample_hz: float) -> int:
    return int(TRACE_SECONDS * sample_hz) + 1


def trace_nbytes(rows: int) -> int:
    return HEADER.itemsize + rows * TRACE_DTYPE.itemsize


class TraceRing:
    """Writer and reader of the ring. The writer is the engine; a reader may be in another process."""

    def __init__(self, rows: int, buffer=None):
        self.rows = rows
        buf = buffer if buffer is not None else bytearray(trace_nbytes(rows))
        self._head = np.ndarray((1,), dtype=HEADER, buffer=buf, offset=0)
        self.data = np.ndarray((rows,), dtype=TRACE_DTYPE, buffer=buf, offset=HEADER.itemsize)
        # row views for the writer (fields of one row are set in place, no allocation)
        self._t = self.data["t"]
        self._ref = self.data["ref"]
        self._act = self.data["act"]
        self._ferr = self.data["ferr"]
        self._dac = self.data["dac"]
        self._line = self.data["line"]

    @property
    def written(self) -> int:
        return int(self._head["written"][0])

    def append(self, t_s: float, ref, act, ferr, dac, line: int) -> None:
        n = int(self._head["written"][0])
        k = n % self.rows
        self._t[k] = t_s
        self._ref[k] = ref
        self._act[k] = act
        self._ferr[k] = ferr
        self._dac[k] = dac
        self._line[k] = line
        self._head["written"][0] = n + 1      # published after the row is complete

    def last(self, seconds: float | None, sample_hz: float) -> np.ndarray:
        """A copy of the newest rows, oldest first (rows overwritten while copying are dropped)."""
        end = self.written
        want = self.rows - 1 if seconds is None else max(0, min(self.rows - 1, int(round(seconds * sample_hz))))
        start = max(0, end - want)
        idx = np.arange(start, end) % self.rows
        out = self.data[idx].copy()
        overwritten = self.written - self.rows + 1   # rows before this may have been reused meanwhile
        if overwritten > start:
            out = out[overwritten - start:]
        return out

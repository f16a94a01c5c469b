"""The trace ring buffer: one TRACE_DTYPE row per sample, the last ~10 s, over any buffer (local or shared)."""

from __future__ import annotations

import struct

import numpy as np

from console.engine.api import TRACE_DTYPE

TRACE_SECONDS = 10.0
HEADER = np.dtype([("written", np.int64)])   # rows written since start (the next row goes at written % n)


def trace_rows(sample_hz: float) -> int:
    return int(TRACE_SECONDS * sample_hz) + 1


def trace_nbytes(rows: int) -> int:
    return HEADER.itemsize + rows * TRACE_DTYPE.itemsize


ROW = struct.Struct("@d3d3d3d3ii")                 # one TRACE_DTYPE row, packed as numpy lays it out (native: no
#                                                    padding here, and each item a memcpy instead of a byte-order pack)
assert ROW.size == TRACE_DTYPE.itemsize and HEADER.itemsize == 8
ROW_BYTES, FIRST_ROW = ROW.size, HEADER.itemsize


class TraceRing:
    """Writer and reader of the ring. The writer is the engine; a reader may be in another process."""

    def __init__(self, rows: int, buffer=None):
        self.rows = rows
        buf = buffer if buffer is not None else bytearray(trace_nbytes(rows))
        self._head = np.ndarray((1,), dtype=HEADER, buffer=buf, offset=0)
        self.data = np.ndarray((rows,), dtype=TRACE_DTYPE, buffer=buf, offset=HEADER.itemsize)
        # the writer's path: struct into the same bytes (no numpy per sample)
        self._buf = memoryview(buf)
        self._written = self._buf[:HEADER.itemsize].cast("q")
        self._pack_into = ROW.pack_into

    @property
    def written(self) -> int:
        return int(self._head["written"][0])

    def append(self, t_s: float, ref, act, ferr, dac, line: int) -> None:
        written = self._written
        n = written[0]
        self._pack_into(self._buf, FIRST_ROW + (n % self.rows) * ROW_BYTES, t_s, ref[0], ref[1], ref[2], act[0], act[1],
                        act[2], ferr[0], ferr[1], ferr[2], dac[0], dac[1], dac[2], line)
        written[0] = n + 1                    # published after the row is complete

    def __deepcopy__(self, memo) -> "TraceRing":
        """A ring of its own over a copy of the bytes (tests fork a virtual engine by deepcopy)."""
        return TraceRing(self.rows, bytearray(self._buf))

    def release(self) -> None:
        """Drop every view of the buffer (shared memory cannot be unmapped while one is held)."""
        self._written.release()
        self._buf.release()
        self._head = self.data = None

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

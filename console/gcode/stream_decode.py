"""Decoding a program file chunk by chunk, handing the blocks on instead of keeping them (verify of big files).

decode_text's steps on a console.gcode.chunks.ProgramChunks: the dialect, the tape marks, the
same run_lines (the fast path lexes one chunk at a time), the no-motion check; the blocks go to
`consumer(blocks)` as they are made (a few thousand at a time) and the Program comes back with
none. A program with O-words or M98/M99 is not streamed (its flow jumps anywhere in the file):
decode_stream returns None and the caller reads it whole.
"""

from __future__ import annotations

import numpy as np

from console.gcode.canon import BLOCK_DTYPE, Kind
from console.gcode.chunks import CHUNK_BYTES, ProgramChunks
from console.gcode.dialect import choose_dialect
from console.gcode.errors import GcodeError
from console.gcode.interp import Interp
from console.gcode.oblocks import uses_control
from console.gcode.program import Program, _program, run_lines
from console.gcode.records import Sink
from console.gcode.tape import find_marks, no_motion_error

FLUSH_RECORDS = 4096        # interpreter records handed on in arrays of this many


class StreamSink(Sink):
    """A Sink that hands every array on to consumer(blocks) and keeps nothing."""

    def __init__(self, consumer):
        super().__init__()
        self.consumer = consumer
        self.motion = False

    def extend(self, records: list[tuple]) -> None:
        super().extend(records)
        if len(self.pending) >= FLUSH_RECORDS:
            self._flush()

    def add_array(self, array: np.ndarray) -> None:
        super().add_array(array)
        self._flush()

    def _flush(self) -> None:
        super()._flush()
        for array in self.chunks:
            self.motion = self.motion or bool((array["kind"] <= int(Kind.ARC)).any())
            self.consumer(array)
        self.chunks = []

    def array(self) -> np.ndarray:
        self._flush()
        return np.zeros(0, dtype=BLOCK_DTYPE)


def _may_hold_control(data: bytes) -> bool:
    return any(letter in data for letter in (b"o", b"O", b"m", b"M"))


def decode_stream(path, profile, dialect: str | None = None, *, consumer_for, start=(0.0, 0.0, 0.0),
                  max_errors: int = 100, progress=None, work_offsets=None, machine=None,
                  chunk_bytes: int = CHUNK_BYTES) -> Program | None:
    """decode_file, the blocks handed on in order; None for a program with O-words or M98/M99.

    consumer_for(dialect) gives the consumer(blocks) once the dialect is chosen.
    OSError (missing, unreadable, refused: a FIFO, a device, above gcode.max_program_mb) propagates.
    """
    control = []

    def scan(chunk) -> None:
        # uses_control looks at the lines holding an o, O, m or M: none in the bytes, none in the text
        # (UTF-8 has those bytes only as those characters), and the chunk need not be decoded
        if not control and _may_hold_control(chunk.data) and uses_control([chunk.text]):
            control.append(chunk.base)

    source = ProgramChunks(path, profile, chunk_bytes, scan)
    if control:
        return None
    lines = source.lines
    choice, errors, warnings = choose_dialect(lines, dialect, profile)
    consumer = consumer_for(choice.dialect)
    marks = find_marks("%" if source.has_percent else "", lines)
    interp = Interp(profile, choice.dialect, start, work_offsets, machine)
    interp.errors.extend(errors)
    interp.warnings.extend(warnings)
    sink = interp.out = StreamSink(consumer)
    try:
        run_lines(interp, lines, max_errors, progress, source if choice.dialect == "ngc" else None, marks,
                  None, control=False)
    except Exception as exc:   # a bug of ours must still not become a traceback for the machinist
        interp.errors.append(GcodeError(0, 0, "E098", f"internal decoder error, please report: "
                                                      f"{type(exc).__name__}: {exc}"))
    sink.array()
    if not interp.errors and not sink.motion:
        dropped = no_motion_error(lines, np.zeros(0, dtype=BLOCK_DTYPE))
        if dropped is not None:
            interp.errors.append(dropped)
    return _program(interp, len(lines), choice, np.zeros(0, dtype=BLOCK_DTYPE))

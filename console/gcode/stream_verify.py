"""verify of a file in bounded memory: decoded chunk by chunk, only the measures and the estimate's counters kept.

The report equals verify_program's (tests/gcode/test_gcode_stream_verify.py): the same decoder
(stream_decode), the same measures (measure.Measure), the estimate counted as the chunks come
(motion.estimate_stream). The blocks themselves are dropped, so the report's program has none
(its block count is the report's `blocks`); the UI and `run`, which need them, read the file whole.
A program with O-words or M98/M99 is read whole too (its flow jumps anywhere in the file).
"""

from __future__ import annotations

from console.gcode.chunks import CHUNK_BYTES
from console.gcode.errors import GcodeError
from console.gcode.measure import Measure
from console.gcode.stream_decode import decode_stream


class _Counters:
    """The consumer of the decoded blocks: measures, and the estimate until it fails."""

    def __init__(self, profile, start, estimate: bool):
        self.profile, self.start, self.want_estimate = profile, start, estimate
        self.measure = Measure(profile, profile.units, start)
        self.estimate = None
        self.failure = None

    def consumer_for(self, dialect: str):
        if self.want_estimate:
            try:
                from console.motion.estimate_stream import StreamEstimate
            except ImportError:
                self.want_estimate = False
            else:
                self.estimate = StreamEstimate(self.profile, self.start, dialect)
        return self.add

    def add(self, blocks) -> None:
        self.measure.add(blocks)
        if self.estimate is not None and self.failure is None:
            try:
                self.estimate.add(blocks)
            except Exception as exc:   # the estimate is advisory; its failure must not hide the verify result
                self.failure = exc

    def seconds(self) -> tuple[float | None, GcodeError | None]:
        if self.estimate is None:
            return None, None
        try:
            if self.failure is None:
                return self.estimate.samples() * self.profile.period_s, None
        except Exception as exc:
            self.failure = exc
        exc = self.failure
        return None, GcodeError(0, 0, "W006", f"time estimate unavailable: {type(exc).__name__}: {exc}")


def verify_streamed(path, profile, dialect: str | None = None, *, progress=None, start=(0.0, 0.0, 0.0),
                    work_offsets=None, estimate: bool = True, machine=None, chunk_bytes: int = CHUNK_BYTES):
    """verify_program's report in bounded memory, or None for a program that must be read whole (O-words)."""
    from console.gcode.verify import VerifyReport, limit_hits
    counters = _Counters(profile, tuple(float(v) for v in start), estimate)
    program = decode_stream(path, profile, dialect, consumer_for=counters.consumer_for, start=start,
                            progress=progress, work_offsets=work_offsets, machine=machine, chunk_bytes=chunk_bytes)
    if program is None:
        return None
    m = counters.measure
    warnings = m.limit_warnings()
    seconds, note = counters.seconds() if estimate and not program.errors else (None, None)
    if note is not None:
        warnings.append(note)
    within = not limit_hits(warnings) and not limit_hits(program.warnings)
    return VerifyReport(str(path), program, [float(v) for v in m.lo], [float(v) for v in m.hi], within,
                        m.feed_length, m.rapid_length, seconds, warnings, block_count=m.blocks)

"""Program verification: decode, then extents, soft limits, feed/rapid length and the planner's time estimate."""

from __future__ import annotations

from dataclasses import dataclass, field

from console.gcode.errors import GcodeError
from console.gcode.measure import Measure
from console.gcode.program import Program, decode_file


@dataclass
class VerifyReport:
    file: str
    program: Program
    extents_min: list[float]
    extents_max: list[float]
    within_soft_limits: bool
    feed_length: float
    rapid_length: float
    estimated_time_s: float | None
    limit_warnings: list[GcodeError] = field(default_factory=list)
    block_count: int | None = None          # streamed (stream_verify): the blocks were counted, not kept

    @property
    def ok(self) -> bool:
        return not self.program.errors

    @property
    def warnings(self) -> list[GcodeError]:
        return self.program.warnings + self.limit_warnings

    @property
    def missing_axis_moves(self) -> list[GcodeError]:
        """The decoder's W005s: A/B/C moves (rotary.py). No offset brings them inside: the program cannot run here."""
        return [w for w in self.program.warnings if w.code == "W005"]

    @property
    def offset_limit_hits(self) -> list[GcodeError]:
        """X/Y/Z outside the soft limits with the offsets it was verified with: a work offset may bring it inside."""
        return [w for w in self.limit_warnings if w.code == "W005"]

    def to_json(self) -> dict:
        p = self.program
        blocks = len(p.blocks) if self.block_count is None else self.block_count
        return {"ok": self.ok, "file": self.file, "dialect": p.dialect, "units": p.units, "lines": p.lines,
                "blocks": int(blocks), "errors": [e.to_json() for e in p.errors],
                "warnings": [w.to_json() for w in self.warnings],
                "extents": {"min": self.extents_min, "max": self.extents_max},
                "within_soft_limits": self.within_soft_limits, "feed_length": self.feed_length,
                "rapid_length": self.rapid_length, "estimated_time_s": self.estimated_time_s}


def verify_program(path, profile, dialect: str | None = None, *, progress=None, start=(0.0, 0.0, 0.0),
                   work_offsets=None, estimate: bool = True, machine=None) -> VerifyReport:
    """Decode the file (OSError propagates) and measure what the program would do.

    estimate=False skips the planner's time estimate (estimated_time_s stays null).
    machine: the tool table and stored parameters (console.gcode.machine_data.MachineData).
    """
    program = decode_file(path, profile, dialect, start=start, progress=progress, work_offsets=work_offsets,
                          machine=machine)
    return report_for(str(path), program, profile, start, estimate=estimate)


def report_for(file: str, program: Program, profile, start=(0.0, 0.0, 0.0), *,
               estimate: bool = True) -> VerifyReport:
    m = Measure(profile, program.units, start)
    m.add(program.blocks)
    limit_warnings = m.limit_warnings()
    estimate, note = _estimate(profile, program, start) if estimate else (None, None)
    if note is not None:
        limit_warnings.append(note)
    within = not limit_hits(limit_warnings) and not limit_hits(program.warnings)   # the decoder's: A/B/C moves
    return VerifyReport(file, program, [float(v) for v in m.lo], [float(v) for v in m.hi], within,
                        m.feed_length, m.rapid_length, estimate, limit_warnings)


def limit_hits(warnings: list[GcodeError]) -> bool:
    """Does any warning say a move leaves the soft limits (W005)?"""
    return any(w.code == "W005" for w in warnings)


def _estimate(profile, program: Program, start) -> tuple[float | None, GcodeError | None]:
    """The motion planner's own count of samples; null while console.motion is absent or the program is bad."""
    if program.errors:
        return None, None
    try:
        from console.motion import estimate_time_s
    except ImportError:
        return None, None
    try:
        return float(estimate_time_s(profile, program.blocks, start, program.dialect)), None
    except Exception as exc:   # the estimate is advisory; its failure must not hide the verify result
        return None, GcodeError(0, 0, "W006", f"time estimate unavailable: {type(exc).__name__}: {exc}")

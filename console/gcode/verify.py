"""Program verification: decode, then extents, soft limits, feed/rapid length and the planner's time estimate."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from console.gcode.canon import Kind
from console.gcode.errors import GcodeError
from console.gcode.extents import geometry
from console.gcode.program import Program, decode_file

AXIS_NAMES = ("X", "Y", "Z")
LIMIT_EPS = 1e-9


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

    @property
    def ok(self) -> bool:
        return not self.program.errors

    @property
    def warnings(self) -> list[GcodeError]:
        return self.program.warnings + self.limit_warnings

    def to_json(self) -> dict:
        p = self.program
        return {"ok": self.ok, "file": self.file, "dialect": p.dialect, "units": p.units, "lines": p.lines,
                "blocks": int(len(p.blocks)), "errors": [e.to_json() for e in p.errors],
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
    geo = geometry(program.blocks, start)
    if len(geo.kind):
        lo = np.minimum(geo.lo.min(axis=0), start)
        hi = np.maximum(geo.hi.max(axis=0), start)
    else:
        lo = hi = np.asarray(start, dtype=np.float64)
    limit_warnings = _soft_limits(geo, profile, program.units)
    feed = float(geo.length[geo.kind != Kind.RAPID].sum())
    rapid = float(geo.length[geo.kind == Kind.RAPID].sum())
    estimate, note = _estimate(profile, program, start) if estimate else (None, None)
    if note is not None:
        limit_warnings.append(note)
    return VerifyReport(file, program, [float(v) for v in lo], [float(v) for v in hi], not _limit_hits(limit_warnings),
                        feed, rapid, estimate, limit_warnings)


def _limit_hits(warnings: list[GcodeError]) -> bool:
    return any(w.code == "W005" for w in warnings)


def _soft_limits(geo, profile, units: str) -> list[GcodeError]:
    """One warning per axis side: the first move that leaves the soft limits."""
    unit = "mm" if units == "mm" else "in"
    out = []
    for a, name in enumerate(AXIS_NAMES):
        axis = profile.axes[name.lower()]
        for values, limit, beyond, word in ((geo.hi[:, a], axis.soft_max, np.greater, "above"),
                                            (geo.lo[:, a], axis.soft_min, np.less, "below")):
            bad = np.nonzero(beyond(values, limit + (LIMIT_EPS if word == "above" else -LIMIT_EPS)))[0]
            if len(bad):
                i = int(bad[0])
                out.append(GcodeError(int(geo.line[i]), 1, "W005",
                                      f"{name} goes to {values[i]:.4f} {unit}, {word} the soft limit "
                                      f"{limit:.4f} {unit} (machine coordinates, work offset applied)"))
    return out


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

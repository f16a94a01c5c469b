"""Decoding a whole program (text or file) or MDI lines into a Program of canonical blocks."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from console.gcode.dialect import DialectChoice, choose_dialect, mdi_dialect
from console.gcode.errors import GcodeError
from console.gcode.flow import Flow
from console.gcode.interp import Interp
from console.gcode.records import Sink, to_array
from console.profile.input_files import read_program
from console.gcode.tape import TapeMarks, find_marks, first_words_after, misplaced_mark, no_motion_error, strip_bom

PROGRESS_EVERY_LINES = 20000


@dataclass
class Program:
    blocks: np.ndarray               # BLOCK_DTYPE, machine units, absolute machine coordinates
    errors: list[GcodeError] = field(default_factory=list)
    warnings: list[GcodeError] = field(default_factory=list)
    lines: int = 0
    dialect: str = "ngc"
    units: str = "inch"
    dialect_source: str = "given"    # "given", "profile" or "detected" (console.gcode.dialect)
    dialect_reason: str = ""
    params: dict | None = None         # persistent parameters after the program (.var: G28/G30, G92, G54-G59.3)
    tool_comments: dict | None = None  # tool number -> its tool table comment (the M6 prompt names the tool)

    @property
    def ok(self) -> bool:
        return not self.errors


def as_text(data) -> str:
    """Bytes are read as UTF-8; undecodable bytes become U+FFFD, which the lexer then reports."""
    if isinstance(data, (bytes, bytearray, memoryview)):
        return bytes(data).decode("utf-8", errors="replace")
    return data if isinstance(data, str) else str(data)


def _as_bytes(data) -> bytes:
    if isinstance(data, (bytes, bytearray, memoryview)):
        return bytes(data)
    return as_text(data).encode("utf-8", errors="replace")


def split_lines(text: str) -> list[str]:
    """File lines as an editor counts them: split on \\n only, no empty line after a final newline."""
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    return lines


def decode_text(text, profile, dialect: str | None = None, *, start=(0.0, 0.0, 0.0), max_errors: int = 100,
                progress=None, work_offsets=None, fast: bool = True, program_dir=None, machine=None) -> Program:
    """Decode a part program. Never raises for any text or bytes: problems come back as errors.

    dialect None is the profile's; "auto" (the shipped profiles' choice) detects it (console.gcode.dialect).
    """
    data = strip_bom(_as_bytes(text))
    source = as_text(data)
    lines = split_lines(source)
    choice, errors, warnings = choose_dialect(lines, dialect, profile)
    marks = find_marks(source, lines)
    del source
    interp = Interp(profile, choice.dialect, start, work_offsets, machine)   # machine: tool table, .var values
    interp.errors.extend(errors)
    interp.warnings.extend(warnings)
    checked = lines
    try:
        checked = run_lines(interp, lines, max_errors, progress, data if fast and choice.dialect == "ngc" else None,
                            marks, program_dir)
    except Exception as exc:   # a bug of ours must still not become a traceback for the machinist
        interp.errors.append(GcodeError(0, 0, "E098", f"internal decoder error, please report: "
                                                      f"{type(exc).__name__}: {exc}"))
    blocks = to_array(interp.out)
    if not interp.errors:
        dropped = no_motion_error(checked, blocks)
        if dropped is not None:
            interp.errors.append(dropped)
    return _program(interp, len(lines), choice, blocks)


def _program(interp: Interp, n_lines: int, choice: DialectChoice, blocks=None) -> Program:
    blocks = to_array(interp.out) if blocks is None else blocks
    return Program(blocks, interp.errors, interp.warnings, n_lines, choice.dialect,
                   interp.profile.units, choice.source, choice.reason, interp.final_params(),
                   interp.state.tools.comments())


def decode_file(path, profile, dialect: str | None = None, *, start=(0.0, 0.0, 0.0), max_errors: int = 100,
                progress=None, work_offsets=None, fast: bool = True, machine=None) -> Program:
    """Decode a file; OSError (missing, unreadable) propagates for the caller to report."""
    data = read_program(path, profile)      # bounded: a FIFO, a device or an oversized file is refused
    return decode_text(data, profile, dialect, start=start, max_errors=max_errors, progress=progress,
                       work_offsets=work_offsets, fast=fast, program_dir=Path(path).resolve().parent,
                       machine=machine)


def run_lines(interp: Interp, lines: list[str], max_errors: int, progress, data: bytes | None,
              marks: TapeMarks = TapeMarks(None, None), program_dir=None, control: bool = True) -> list[str]:
    """Feed the lines to the interpreter (through the fast path where it applies), then end-of-program checks.

    A program with O-words or M98/M99 runs through console.gcode.flow, which says which line comes next.
    control=False: the caller has checked there are none (the streaming decoder, chunk by chunk).
    Returns the lines the no-motion check reads: all of them, or with O-words only those that ran.
    """
    from console.gcode.fastpath import FastPath
    total = len(lines)
    flow = Flow.of(interp, lines, program_dir) if control else None
    fastpath = FastPath(interp, data, total) if data is not None and flow is None else None
    i = 0
    closed = False                       # by the closing %: an end, as M2 (LinuxCNC)
    next_report = PROGRESS_EVERY_LINES
    while i < total:
        if fastpath is not None and interp.state.plain_frame():
            i = fastpath.run_from(i)
            next_report = _report(progress, i, total, next_report)
            if i >= total:
                break
        if interp.state.ended:
            if flow is None or not flow.in_call():
                _after_end(interp, lines if flow is None else flow.lines_outside_definitions(), i, "M2/M30")
            break
        status, nxt = flow.step(i) if flow is not None else (interp.execute_line(lines[i], i + 1), i + 1)
        if status == "tape" and i != marks.opening:
            if i == marks.closing:
                _after_end(interp, lines, i + 1, "closing %")
                closed = True
                break
            interp.errors.append(misplaced_mark(i + 1))
        if len(interp.errors) >= max_errors:
            interp.errors.append(GcodeError(i + 1, 1, "E099", f"more than {max_errors} errors: "
                                                              "checking stopped here"))
            break
        i = nxt
        next_report = _report(progress, i, total, next_report)
    interp.finish()                      # moves cutter compensation still holds back
    if not interp.state.ended and not closed and not interp.errors:
        interp.warnings.append(GcodeError(total, 1, "W001", "program has no M2 or M30 at its end"))
    if progress is not None:
        progress(total, total)
    return lines if flow is None else flow.lines_run()


def _report(progress, i: int, total: int, next_report: int) -> int:
    """Call progress(i, total) once every PROGRESS_EVERY_LINES lines; returns the next line to report at."""
    if progress is None or i < next_report:
        return next_report
    progress(i, total)
    return i + PROGRESS_EVERY_LINES


def _after_end(interp: Interp, lines: list[str], i: int, end: str) -> None:
    j = first_words_after(lines, i)
    if j is not None:
        interp.warnings.append(GcodeError(j + 1, 1, "W002", f"text after the program end ({end}) is ignored"))


class MdiSession:
    """Keeps modal state between MDI lines; each execute() returns the blocks of that line only.

    MDI is ngc unless the operator chooses rs274d (dialect="rs274d"); "auto" and None mean ngc,
    since one typed line is too little to detect from (console.gcode.dialect.mdi_dialect).
    """

    def __init__(self, profile, dialect: str | None = None, work_offsets=None, machine=None):
        self.profile = profile
        self.dialect = mdi_dialect(dialect)
        self.choice = DialectChoice(self.dialect, "given" if dialect in ("ngc", "rs274d") else "mdi default",
                                    "MDI is ngc unless the operator chooses rs274d" if self.dialect == "ngc"
                                    else "the operator chose rs274d for MDI")
        self.interp = Interp(profile, self.dialect, (0.0, 0.0, 0.0), work_offsets, machine)

    def execute(self, text, pos) -> Program:
        interp = self.interp
        interp.state.pos = tuple(float(v) for v in pos)
        interp.state.ended = False
        interp.out, interp.errors, interp.warnings = Sink(), [], []
        lines = split_lines(as_text(strip_bom(_as_bytes(text))))
        try:
            for n, line in enumerate(lines, start=1):
                if interp.execute_line(line, n) == "error":
                    break
        except Exception as exc:
            interp.errors.append(GcodeError(0, 0, "E098", f"internal decoder error: {type(exc).__name__}: {exc}"))
        interp.finish()
        return _program(interp, len(lines), self.choice)

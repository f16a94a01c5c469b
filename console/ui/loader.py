"""Read and verify a program file off the UI thread; the default verifier is console.gcode.verify."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

from console.ui.rules import program_problem


def default_verifier(path, profile, dialect=None, *, progress=None, work_offset=None, start=None):
    """verify_program, given the engine's G54 offset and position when the verifier takes them."""
    import inspect

    from console.gcode.verify import verify_program  # lazy: the UI starts even if gcode is broken
    accepted = inspect.signature(verify_program).parameters
    extra = {}
    if work_offset is not None and "work_offsets" in accepted:
        extra["work_offsets"] = [tuple(work_offset)]
    if start is not None and "start" in accepted:
        extra["start"] = tuple(start)
    return verify_program(path, profile, dialect, progress=progress, **extra)


@dataclass(frozen=True)
class LoadResult:
    path: str
    lines: list[str]
    report: Any = None
    problem: str = ""
    failure: str = ""          # I/O or verifier crash: nothing to show but this


def load_and_verify(path: str, profile, dialect, verifier: Callable, progress: Callable,
                    context: dict | None = None) -> LoadResult:
    """Runs in a worker thread. Never raises: a failure comes back as text.

    context: work_offset and start for the default verifier (other verifiers get none).
    """
    try:
        with open(path, encoding="utf-8", errors="replace") as handle:
            lines = handle.read().splitlines()
    except OSError as exc:
        return LoadResult(path, [], failure=f"cannot read {path}: {exc.strerror or exc}")
    try:
        extra = context or {} if verifier is default_verifier else {}
        report = verifier(path, profile, dialect, progress=progress, **extra)
    except OSError as exc:
        return LoadResult(path, lines, failure=f"cannot read {path}: {exc.strerror or exc}")
    except Exception as exc:  # a verifier bug must show as a refusal, not a traceback
        return LoadResult(path, lines, failure=f"verify failed: {type(exc).__name__}: {exc}")
    return LoadResult(path, lines, report, program_problem(report))

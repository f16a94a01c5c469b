"""Read and verify a program file off the UI thread; the default verifier is console.gcode.verify."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

from console.ui.rules import program_problem


def default_verifier(path, profile, dialect=None, *, progress=None):
    from console.gcode.verify import verify_program  # lazy: the UI starts even if gcode is broken
    return verify_program(path, profile, dialect, progress=progress)


@dataclass(frozen=True)
class LoadResult:
    path: str
    lines: list[str]
    report: Any = None
    problem: str = ""
    failure: str = ""          # I/O or verifier crash: nothing to show but this


def load_and_verify(path: str, profile, dialect, verifier: Callable, progress: Callable) -> LoadResult:
    """Runs in a worker thread. Never raises: a failure comes back as text."""
    try:
        with open(path, encoding="utf-8", errors="replace") as handle:
            lines = handle.read().splitlines()
    except OSError as exc:
        return LoadResult(path, [], failure=f"cannot read {path}: {exc.strerror or exc}")
    try:
        report = verifier(path, profile, dialect, progress=progress)
    except OSError as exc:
        return LoadResult(path, lines, failure=f"cannot read {path}: {exc.strerror or exc}")
    except Exception as exc:  # a verifier bug must show as a refusal, not a traceback
        return LoadResult(path, lines, failure=f"verify failed: {type(exc).__name__}: {exc}")
    return LoadResult(path, lines, report, program_problem(report))

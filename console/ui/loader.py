"""Read and verify a program file off the UI thread; the default verifier is console.gcode.verify."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

from console.engine.off_cpu import unpin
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
    if "machine" in accepted:            # the tool table and stored offsets, as the CLI reads them
        from console.commands.machine_files import machine_data
        extra["machine"] = machine_data(profile)
    return verify_program(path, profile, dialect, progress=progress, **extra)


@dataclass(frozen=True)
class LoadResult:
    path: str
    lines: list[str]
    report: Any = None
    problem: str = ""
    failure: str = ""          # I/O or verifier crash: nothing to show but this
    toolpath: Any = None       # preview polylines, built here so the UI thread only draws
    modal: Any = None          # modal_text.ModalTimeline: the codes in effect at each line


BINARY_PROBE_BYTES = 8192


def not_a_program(path: str) -> str:
    """Why `path` cannot be a part program ("" when it may be one): a directory, unreadable, binary."""
    import os
    if os.path.isdir(path):
        return f"{path} is a directory"
    try:
        with open(path, "rb") as handle:
            head = handle.read(BINARY_PROBE_BYTES)
    except OSError as exc:
        return f"cannot read {path}: {exc.strerror or exc}"
    if b"\0" in head:
        return f"not a program: {path} is a binary file"
    return ""


def load_and_verify(path: str, profile, dialect, verifier: Callable, progress: Callable,
                    context: dict | None = None) -> LoadResult:
    """Runs in a worker thread. Never raises: a failure comes back as text.

    context: work_offset and start for the default verifier (other verifiers get none).
    """
    refused = not_a_program(path)
    if refused:
        return LoadResult(path, [], failure=refused)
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
    from console.ui.toolpath_geometry import build_toolpath
    blocks = report.program.blocks
    toolpath = build_toolpath(blocks, context.get("start", (0, 0, 0)) if context else (0, 0, 0)) \
        if len(blocks) else None
    modal = None
    if not report.program.errors and context:
        from console.ui.modal_text import modal_timeline
        modal = modal_timeline(lines, profile, dialect, [tuple(context["work_offset"])], context.get("start"))
    return LoadResult(path, lines, report, program_problem(report), toolpath=toolpath, modal=modal)


def verify_in_subprocess(path: str, profile, dialect, verifier: Callable, progress: Callable,
                         context: dict | None = None) -> LoadResult:
    """load_and_verify in a child Python (console/ui/verify_child.py), so the decode's CPU never holds
    this process's GIL.

    The engine client's heartbeat thread lives in the UI process; a long verify in a thread here can
    starve it on a busy machine, and the engine then stops the machine (client lost). Runs in a worker
    thread. A plain subprocess with pipes (not multiprocessing, whose resource tracker needs a real
    stderr, which Textual has replaced). If the child cannot start, verify here in the worker thread.
    """
    import subprocess
    import sys

    from console.ui import verify_child
    try:
        child = subprocess.Popen([sys.executable, "-m", "console.ui.verify_child"], stdin=subprocess.PIPE,
                                 stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
        unpin(child.pid)                  # every CPU, not only the UI's (the client keeps off the engine's)
    except OSError:
        return load_and_verify(path, profile, dialect, verifier, progress, context)
    try:
        verify_child.write_frame(child.stdin, sys.path)
        verify_child.write_frame(child.stdin, (path, profile, dialect, verifier, context))
        child.stdin.close()
        while True:
            message = verify_child.read_frame(child.stdout)
            if message is None:
                return LoadResult(path, [], failure=f"verify process died (exit code {child.wait()})")
            if message[0] == "progress":
                progress(*message[1:])
            else:
                return message[1]
    except Exception as exc:  # a broken pipe or unpicklable report: a reason, not a traceback
        return LoadResult(path, [], failure=f"verify process failed: {type(exc).__name__}: {exc}")
    finally:
        if child.poll() is None:
            child.kill()
        child.wait()

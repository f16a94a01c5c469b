"""What the operator may do now, and why not: one reason string per forbidden action (no Textual)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from console.engine.api import AutoState, Status, TaskState


@dataclass
class LoadedProgram:
    """A program file as the UI knows it: text, verify outcome, whether the engine holds its blocks."""

    path: str = ""
    lines: list[str] = field(default_factory=list)
    report: Any = None                 # console.gcode.verify.VerifyReport once verified
    phase: str = "none"                # none | verifying | verified | refused | failed
    problem: str = ""                  # why it may not run (first error, soft limits, I/O)
    in_engine: bool = False            # load_program was acknowledged (and no wizard replaced it since)
    modal: Any = None                  # console.ui.modal_text.ModalTimeline of the program, when built

    @property
    def runnable(self) -> bool:
        return self.phase == "verified" and self.in_engine


def program_problem(report) -> str:
    """Why a verified report still forbids running ("" when it may run)."""
    errors = list(report.program.errors)
    if errors:
        first = errors[0]
        more = f" (+{len(errors) - 1} more)" if len(errors) > 1 else ""
        return f"{len(errors)} error(s): line {first.line}: {first.code} {first.message}{more}"
    if not report.within_soft_limits:
        missing = getattr(report, "missing_axis_moves", ())
        if missing:   # no offset fixes this one: say so, with the axis and the line
            first = missing[0]
            return f"cannot run on this machine: line {first.line}: {first.message.split(':')[0]}, an axis it does not have"
        hits = getattr(report, "offset_limit_hits", ())
        if hits:   # name the axis and the line: the machinist knows which offset to fix
            first = hits[0]
            more = f" (+{len(hits) - 1} more)" if len(hits) > 1 else ""
            return f"leaves the soft limits: line {first.line}: {first.message.split(' (machine')[0]}{more}"
        return "program leaves the soft limits"
    if not report.ok:
        return "verify refused the program"
    return ""


def _machine_ready(status: Status) -> str:
    if not status.engine_alive:
        return "engine lost: " + (status.fault or "no status")
    if status.state == TaskState.ESTOP:
        return "E-stop is active (F1 resets)"
    if status.state == TaskState.FAULT:
        return f"fault: {status.fault or 'latched'} (F3 resets)"
    if status.state == TaskState.OFF:
        return "machine is off (F2 turns it on)"
    return ""


def _running(status: Status) -> bool:
    return status.state in (TaskState.AUTO, TaskState.MDI, TaskState.HOMING)


def refusal(action: str, status: Status, program: LoadedProgram) -> str | None:
    """None when `action` may run now; otherwise the reason shown to the operator."""
    check = _RULES.get(action)
    return check(status, program) or None if check else None


def _manual(status: Status, _p) -> str:
    ready = _machine_ready(status)
    if ready:
        return ready
    if _running(status):
        return f"busy: {status.state.value.lower()} (Esc stops)"
    return ""


def _run(status: Status, program: LoadedProgram) -> str:
    if status.state == TaskState.AUTO:
        if status.auto_state in (AutoState.HELD, AutoState.STOPPED, AutoState.STEP_WAIT):
            return ""  # R continues, as cycle start does
        return "the program is already running"
    return _start(status, program)


def _start(status: Status, program: LoadedProgram) -> str:
    if program.phase == "none":
        return "no program loaded (O opens one)"
    if program.phase == "verifying":
        return "the program is still being verified"
    if program.phase in ("refused", "failed"):
        return f"program not verified: {program.problem}"
    if not program.in_engine:
        return "the engine has not accepted the program yet"
    ready = _machine_ready(status)
    if ready:
        return ready
    if not all(status.homed):
        missing = ", ".join(a.upper() for a, h in zip("xyz", status.homed) if not h)
        return f"not homed: {missing} (Ctrl-Home or H homes all)"
    if _running(status) or status.state == TaskState.JOG:
        return f"busy: {status.state.value.lower()}"
    return ""


def _step(status: Status, program: LoadedProgram) -> str:
    if status.state == TaskState.AUTO:
        return ""
    return _start(status, program)


def _pause(status: Status, _p) -> str:
    if status.state == TaskState.AUTO and status.auto_state == AutoState.RUNNING:
        return ""
    return "nothing is running"


def _resume(status: Status, _p) -> str:
    if status.state == TaskState.AUTO and status.auto_state in (AutoState.HELD, AutoState.STOPPED,
                                                                AutoState.STEP_WAIT):
        return ""
    return "nothing is paused"


def _load(status: Status, program: LoadedProgram) -> str:
    if status.state == TaskState.AUTO:
        return "a program is running (Esc stops it)"
    if program.phase == "verifying":
        return "a program is being verified"
    return ""


def _reload(status: Status, program: LoadedProgram) -> str:
    if not program.path:
        return "no program to reload (O opens one)"
    return _load(status, program)


def _reset(status: Status, _p) -> str:
    if status.state == TaskState.FAULT:
        return ""
    if status.state == TaskState.ESTOP:
        return "E-stop is latched: F1 resets it (F3 resets faults)"
    return "no fault to reset"


def _predict(status: Status, program: LoadedProgram) -> str:
    if program.phase != "verified":
        return "verify a program first (O opens one)" if program.phase != "verifying" else \
            "the program is still being verified"
    return ""


def _calibrate(status: Status, _p) -> str:
    if _running(status) or status.state == TaskState.JOG:
        return f"busy: {status.state.value.lower()} (Esc stops)"
    return ""


def _latency(status: Status, _p) -> str:
    """The test runs a second engine beside the console's: only with the amps off, so no axis can move."""
    if status.state not in (TaskState.ESTOP, TaskState.OFF, TaskState.FAULT) and status.engine_alive:
        return "the machine is on: F2 turns it off first (the test shares the CPU with the engine)"
    return ""


def _always(_s, _p) -> str:
    return ""


_RULES = {
    "jog": _manual, "jog_rapid": _manual, "home_all": _manual, "home_selected": _manual,
    "mdi": _manual, "touch_off": _manual,
    "run": _run, "step": _step, "pause": _pause, "resume": _resume,
    "open_program": _load, "reload_program": _reload, "reset_fault": _reset, "predict": _predict,
    "calibrate": _calibrate, "latency_test": _latency,
    "stop": _always,
}

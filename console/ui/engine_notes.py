"""Engine events, replies and status changes as messages for the operator: severity, summaries, explanations.

No Textual here. A refused command says why; a state change (run, hold, single
block wait) gets a line, so the newest line never describes a state that passed. Homing reports are gathered into one line when homing ends
(at 80x24 the log shows the newest lines only); a jog that a soft limit stops
says so; loop overruns are explained once and again only when they climb.
"""

from __future__ import annotations

import os

from console.engine.api import AutoState, Status, TaskState
from console.profile import AXES

OVERRUN_NOTE_STEP = 10      # explain again after this many more overruns
REPLY_NOTES = {"machine_on": "machine on: amps enabled; H homes all axes",
               "machine_off": "machine off: amps disabled",
               "estop_reset": "E-stop reset: F2 turns the machine on",
               "reset": "fault reset: F2 turns the machine on"}


class EngineNotes:
    def __init__(self, profile):
        self.profile = profile
        self.homed_reports: list[str] = []
        self.at_limit = [False, False, False]
        self.last_cmd = None
        self.overruns_noted = 0
        self.worst_ferror = 0.0         # largest |following error| of any axis in the traces seen since start

    def on_event(self, event) -> list[tuple[str, str]]:
        severity = {"fault": "error", "warning": "warning"}.get(event.kind, "information")
        if event.kind == "homed":
            self.homed_reports.append(event.text)
        return [(f"{event.kind}: {event.text}", severity)]

    def on_reply(self, reply) -> list[tuple[str, str]]:
        """A refused command says why; the machine commands that succeeded say what they did."""
        if not reply.ack.ok:
            return [(f"{reply.name} refused: {reply.ack.reason}", "error")]
        text = REPLY_NOTES.get(reply.name)
        return [(text, "information")] if text else []

    def on_transition(self, old, new, status: Status, program_path: str) -> list[tuple[str, str]]:
        """(state, auto_state, ...) changed: a message, so the newest line never describes a state that passed."""
        if old is None:
            return []
        was_state, was_auto = old[0], old[1]
        state, auto = new[0], new[1]
        if state == TaskState.AUTO and auto == AutoState.RUNNING and (
                was_state != TaskState.AUTO or was_auto != AutoState.RUNNING):
            return [(f"running {os.path.basename(program_path)} from line {status.line or 1}"
                     + (" (single block: T steps, R runs on)" if status.single_block else ""), "information")]
        if state == TaskState.AUTO and auto == AutoState.HELD and was_auto != AutoState.HELD:
            return [(f"feed hold at line {status.line}: S or R resumes, Esc stops", "warning")]
        if state == TaskState.AUTO and auto == AutoState.STEP_WAIT and was_auto != AutoState.STEP_WAIT:
            return [(f"single block: waiting (line {status.line}); T steps one more, R runs on", "information")]
        return []

    def on_trace(self, trace) -> None:
        """Every sample's following error passes through the trace windows (read several times a second)."""
        if len(trace):
            self.worst_ferror = max(self.worst_ferror, float(abs(trace["ferr"]).max()))

    def on_status(self, status: Status) -> list[tuple[str, str]]:
        out = []
        homing = status.state == TaskState.HOMING
        if not homing and self.homed_reports:
            done = [a.upper() for a, h in zip(AXES, status.homed) if h]
            out.append((f"homing done ({' '.join(done) or 'none'} homed): " + "; ".join(self.homed_reports),
                        "information"))
            self.homed_reports = []
        out += self._soft_limit_stops(status)
        out += self._overruns(status)
        return out

    def _soft_limit_stops(self, status: Status) -> list[tuple[str, str]]:
        """A jogged axis that arrives at its soft limit (one that was already there is not news)."""
        out = []
        near = 2 * self.profile.blu
        last, self.last_cmd = self.last_cmd, tuple(status.commanded_pos)
        for i, axis in enumerate(AXES):
            a = self.profile.axes[axis]
            pos = status.commanded_pos[i]
            side = "+" if pos >= a.soft_max - near else "-" if pos <= a.soft_min + near else ""
            arrived = side and not self.at_limit[i] and last is not None and abs(pos - last[i]) > 0
            if arrived and status.homed[i] and status.state == TaskState.JOG:
                limit = a.soft_max if side == "+" else a.soft_min
                out.append((f"{axis.upper()} jog stopped at the soft limit {limit:+.4f} "
                            f"{self.profile.unit_name} (machine)", "warning"))
            self.at_limit[i] = bool(side)
        return out

    def _overruns(self, status: Status) -> list[tuple[str, str]]:
        count = status.loop.overruns
        if count < self.overruns_noted + (1 if not self.overruns_noted else OVERRUN_NOTE_STEP):
            return []
        self.overruns_noted = count
        return [(overrun_note(count, self.profile) + "; " + self.within_limit(status), "warning")]

    def within_limit(self, status: Status) -> str:
        """Whether the run kept inside its following-error limit (the engine latches a fault when it does not)."""
        p = self.profile
        if status.fault.startswith("following error"):
            return f"NOT within the following-error limit: {status.fault}"
        # the limit grows with speed, min_ferror at rest to ferror at full speed (LinuxCNC's rule)
        return (f"within the following-error limit: worst {self.worst_ferror:.4f} {p.unit_name} seen "
                f"(limit {p.min_ferror:g} at rest .. {p.ferror:g} at full speed)")

    def meaning(self, status: Status) -> str:
        """What the overrun counter means now: how late, how often, and whether the run is within its limit."""
        lp, period_ms = status.loop, 1000.0 / (status.loop.rate_hz or self.profile.sample_hz)
        samples = max(status.heartbeat, 1)
        often = (f"{lp.overruns} of {samples} samples late ({100.0 * lp.overruns / samples:.2g}%)"
                 if lp.overruns else f"no late sample in {samples}")
        late = (f"99 of 100 started within {lp.lateness_p99_us / 1000:.2f} ms of their time, the latest "
                f"{lp.lateness_max_us / 1000:.2f} ms ({lp.lateness_max_us / 1000 / period_ms:.2f} periods of "
                f"{period_ms:.2f} ms)")
        stop = (f"{self.profile.max_overruns} late in a row, or one {self.profile.max_lateness_periods:g} periods "
                "late, stop the machine")
        how = f" The engine runs {lp.policy}." if lp.policy else ""
        return f"{often}; {late}; {self.within_limit(status)}; {stop}.{how}"


def overrun_note(count: int, profile) -> str:
    """One line for the log; the help screen (?) and the latency screen (L) explain it with the figures."""
    return f"engine: {count} late samples (ovr): each still checked; {profile.max_overruns} in a row stop; L explains"


OVERRUN_HELP = (
    "Status line 'late p99' and 'ovr': the engine closes the servo loops once a sample period. 'late p99' is "
    "how late 99 of 100 samples started; 'ovr' counts samples that missed their deadline (the PC was busy). "
    "During a missed sample the DAC holds its last output. Following error is still checked every sample and "
    "the profile's max_overruns in a row stop the machine, so a run that goes on stayed within the FERROR "
    "limit; many overruns mean a rougher surface: close other programs. 'gap' is the longest time between two "
    "frames the engine sent its card since it started (one period when all is well); a serial card's "
    "watchdog stops the machine after 5 periods (at least 20 ms) without a frame, and the engine warns "
    "at half of that.")

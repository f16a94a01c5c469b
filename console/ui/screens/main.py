"""The main screen: status line and DRO always, plot, listing, preview, report; polls the engine link."""

from __future__ import annotations

import os

from textual import events, work
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical
from textual.message import Message
from textual.screen import Screen
from textual.widgets import Footer, RichLog

from console.engine.api import TaskState
from console.ui.jog_settings import JogSettings
from console.ui.keys import main_bindings
from console.ui.loader import LoadResult, load_and_verify, verify_in_subprocess
from console.ui.rules import LoadedProgram
from console.ui.screens.main_actions import MainActions
from console.ui.widgets.dro import Dro
from console.ui.widgets.ferror_plot import FerrorPlot
from console.ui.widgets.listing import ProgramListing
from console.ui.widgets.report import VerifyReport
from console.ui.widgets.status_line import StatusLine

STATUS_POLL_S = 0.04      # 25 Hz: the DRO goal is 20 refreshes a second
TRACE_EVERY = 2           # SyncLink reads the trace every 2nd poll; the plot redraws on each new trace


class MessageLog(RichLog):
    """Messages, newest last; never takes focus (the arrows belong to jog)."""

    can_focus = False


class MainScreen(MainActions, Screen):
    """Everything the machinist needs at the machine on one screen."""

    BINDINGS = main_bindings()
    AUTO_FOCUS = ""  # nothing focused: arrows and PgUp/PgDn jog; Tab reaches the error table

    class Loaded(Message):
        def __init__(self, result: LoadResult) -> None:
            super().__init__()
            self.result = result

    def __init__(self, link, profile, *, verifier, dialect=None, program_path: str | None = None,
                 poll: bool = True):
        super().__init__()
        self.link = link
        self.profile = profile
        self.verifier = verifier
        self.dialect = dialect
        self.program = LoadedProgram()
        self.jog = JogSettings.for_profile(profile)
        self._preload = program_path
        self._poll = poll
        self._polls = 0
        self._generation = -1
        self._trace_generation = -1
        self._last_state = None
        self._blocks = None
        self.mdi_history: list[str] = []
        self.mdi_session = None

    def compose(self) -> ComposeResult:
        p = self.profile
        decimals = 4 if p.units == "inch" else 3
        from console.ui.widgets.toolpath import ToolpathView
        yield StatusLine(id="status")
        with Horizontal(id="body"):
            with Vertical(id="left"):
                yield Dro(p.unit_name, decimals, id="dro")
                yield FerrorPlot(p.ferror, id="plot")
            with Vertical(id="right"):
                yield ProgramListing(id="listing")
                yield ToolpathView([p.axes[a].soft_min for a in "xyz"], [p.axes[a].soft_max for a in "xyz"],
                                   id="preview")
                yield VerifyReport(id="report")
        yield MessageLog(id="log", max_lines=500, markup=False, wrap=False)
        yield Footer(compact=True)

    def on_mount(self) -> None:
        self.query_one("#report").display = False
        self.set_focus(None)
        self._update_jog_text()
        self.say(f"{self.profile.name} ({self.profile.units}); F1 E-stop reset, F2 machine on, "
                 "Ctrl-Home/H home all, O open")
        if self._poll:
            self.set_interval(STATUS_POLL_S, self.poll_engine)
        self.poll_engine()
        if self._preload:
            self.load_program(self._preload)

    # --- engine polling (UI thread; reads the link's snapshot, never the client) ---

    def poll_engine(self) -> None:
        self._polls += 1
        with_trace = self._polls % TRACE_EVERY == 0
        self.link.poll(with_trace=with_trace)
        snap = self.link.snapshot
        events_, replies = self.link.drain()
        for event in events_:
            self._on_engine_event(event)
        for reply in replies:
            if not reply.ack.ok:
                self.say(f"{reply.name} refused: {reply.ack.reason}", "error")
            elif reply.name == "load_program":
                self.program.in_engine = True
                self.say(f"engine accepted {os.path.basename(self.program.path)}")
                self.refresh_bindings()
        if snap.generation == self._generation:
            return
        self._generation = snap.generation
        status = snap.status
        self.query_one(StatusLine).show(status, os.path.basename(self.program.path))
        self.query_one(Dro).show(status)
        listing = self.query_one(ProgramListing)
        if status.state == TaskState.AUTO or status.line:
            listing.set_exec_line(status.line)
        moving = status.state in (TaskState.AUTO, TaskState.MDI, TaskState.JOG, TaskState.HOMING)
        self.query_one("#preview").move_tool(status.commanded_pos if self.query_one(Dro).commanded
                                             else status.machine_pos, trail=moving, force=not moving)
        if snap.trace_generation != self._trace_generation:
            self._trace_generation = snap.trace_generation
            self.query_one(FerrorPlot).show(snap.trace)
        key = (status.state, status.auto_state, status.homed, status.engine_alive)
        if key != self._last_state:
            self._last_state = key
            self._update_jog_text()
            self.refresh_bindings()

    def _on_engine_event(self, event) -> None:
        severity = {"fault": "error", "warning": "warning"}.get(event.kind, "information")
        if event.kind in ("block", "ack"):
            return  # the status line shows the block; acks arrive as replies
        self.say(f"{event.kind}: {event.text}", severity)

    def say(self, text: str, severity: str = "information") -> None:
        style = {"error": "bold red", "warning": "yellow"}.get(severity, "")
        from rich.text import Text
        log = self.query_one(RichLog)
        log.write(Text(text, style))

    # --- program load and verify (worker thread, results as messages) ---

    def load_program(self, path: str) -> None:
        path = os.path.abspath(os.path.expanduser(path))
        self.program = LoadedProgram(path=path, phase="verifying")
        report = self.query_one(VerifyReport)
        report.display = True
        report.verifying(os.path.basename(path))
        self.refresh_bindings()
        self._verify(path)

    @work(thread=True, exclusive=True, group="verify")
    def _verify(self, path: str) -> None:
        last = [0.0]
        import time

        def progress(done: int, total: int) -> None:
            now = time.monotonic()
            if now - last[0] > 0.05 or done >= total:  # at most 20 progress updates a second
                last[0] = now
                self.app.call_from_thread(self.query_one(VerifyReport).progress, done, total)

        status = self.link.snapshot.status
        context = {"work_offset": status.work_offset, "start": status.machine_pos}
        run = verify_in_subprocess if self.app.verify_in_process else load_and_verify
        result = run(path, self.profile, self.dialect, self.verifier, progress, context)
        self.post_message(self.Loaded(result))

    def on_main_screen_loaded(self, message: "MainScreen.Loaded") -> None:
        result = message.result
        report_pane = self.query_one(VerifyReport)
        listing = self.query_one(ProgramListing)
        if result.failure:
            self.program = LoadedProgram(path=result.path, lines=result.lines, phase="failed",
                                         problem=result.failure)
            listing.set_program(result.lines, set())
            report_pane.failed(result.failure)
            self.say(result.failure, "error")
            self.refresh_bindings()
            return
        report = result.report
        errors = {e.line for e in report.program.errors}
        phase = "refused" if result.problem else "verified"
        self.program = LoadedProgram(result.path, result.lines, report, phase, result.problem)
        listing.set_program(result.lines, errors)
        report_pane.show_report(report, result.problem, self.profile.unit_name)
        preview = self.query_one("#preview")
        preview.set_toolpath(result.toolpath)
        name = os.path.basename(result.path)
        if result.problem:
            self.say(f"{name}: {result.problem}", "error")
            if errors:
                listing.select_line(min(errors))
        else:
            self.say(f"{name}: verified, {len(report.program.blocks)} blocks; sending to the engine")
            self.link.send("load_program", blocks=report.program.blocks, name=name)
        self.refresh_bindings()

    def on_verify_report_jump_to_line(self, message: VerifyReport.JumpToLine) -> None:
        self.query_one(ProgramListing).select_line(message.line)
        self.set_focus(None)  # back to jog keys
        self.say(f"line {message.line}")

    # --- a forbidden key says why (check_action already disabled its binding) ---

    def on_key(self, event: events.Key) -> None:
        if self._taken_by_focus(event.key):
            return  # the focused widget's own binding (e.g. the error table's arrows) comes first
        for binding in self._bindings.key_to_bindings.get(event.key, ()):
            action = binding.action.split("(")[0]
            reason = self.refusal_for(action)
            if reason:
                self.say(f"{binding.description}: {reason}", "warning")
                event.stop()
                return

    def _taken_by_focus(self, key: str) -> bool:
        node = self.focused
        while node is not None and node is not self:
            if key in node._bindings.key_to_bindings or node.check_consume_key(key, None):
                return True
            node = node.parent
        return False

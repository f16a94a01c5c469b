"""The main screen: status line and DRO always, plot, listing, preview, report; polls the engine link."""

from __future__ import annotations

import os

from textual import events
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical
from textual.screen import Screen
from textual.widgets import Footer, RichLog

from console.engine.api import AutoState, TaskState
from console.ui.engine_notes import EngineNotes
from console.ui.jog_settings import JogSettings
from console.ui.keys import main_bindings
from console.ui.rules import LoadedProgram
from console.ui.screens.main_actions import MainActions
from console.ui.screens.main_program import MainProgram
from console.ui.session_state import SessionState, load_state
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


class MainScreen(MainActions, MainProgram, Screen):
    """Everything the machinist needs at the machine on one screen."""

    BINDINGS = main_bindings()
    AUTO_FOCUS = ""  # nothing focused: arrows and PgUp/PgDn jog; Tab reaches the error table

    def __init__(self, link, profile, *, verifier, dialect=None, program_path: str | None = None,
                 poll: bool = True, persist: bool = True, predict: bool = True):
        super().__init__()
        self.link = link
        self.profile = profile
        self.verifier = verifier
        self.dialect = dialect
        self.program = LoadedProgram()
        self.jog = JogSettings.for_profile(profile)
        self.persist = persist
        self.session = load_state(profile.name) if persist else SessionState()
        self.predict_enabled = predict
        self.prediction = None
        self._preload = program_path
        self._poll = poll
        self._polls = 0
        self._generation = -1
        self._trace_generation = -1
        self._last_state = None
        self.notes = EngineNotes(profile)
        self.mdi_history: list[str] = []
        self.mdi_session = None
        self._offset_pending = self.session.work_offset is not None
        self._verified_offset = None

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
        yield Footer(compact=True, show_command_palette=False)

    def on_mount(self) -> None:
        self.query_one("#report").display = False
        self.set_focus(None)
        self._update_jog_text()
        self.say(f"{self.profile.name} ({self.profile.units}): F1 resets E-stop, F2 machine on, H homes, "
                 "O opens, ? help")
        if self.session.problem:
            self.say(self.session.problem, "warning")
        if self._poll:
            self.set_interval(STATUS_POLL_S, self.poll_engine)
        self.poll_engine()
        preload = self._preload or self.session.last_program
        if preload and (self._preload or os.path.isfile(preload)):
            if not self._preload:
                self.say(f"reopening the last program {preload}")
            self.load_program(preload)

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
            self._on_reply(reply)
        if snap.generation == self._generation:
            return
        self._generation = snap.generation
        status = snap.status
        self._sync_engine_program(status)
        self._restore_offset(status)
        self._reverify_on_offset_change(status)
        self.query_one(StatusLine).show(status, self.program_label(status))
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
        for text, severity in self.notes.on_status(status):
            self.say(text, severity)
        key = (status.state, status.auto_state, status.homed, status.engine_alive, status.line)
        if key != self._last_state:
            self._on_state_change(self._last_state, key, status)
            self._last_state = key
            self._update_jog_text()
            self.refresh_bindings()

    def _on_state_change(self, old, new, status) -> None:
        """Transitions get a message, so the newest line never describes a state that has passed."""
        if old is None:
            return
        was_state, was_auto = old[0], old[1]
        state, auto = new[0], new[1]
        resumed = state == TaskState.AUTO and auto == AutoState.RUNNING and (
            was_state != TaskState.AUTO or was_auto != AutoState.RUNNING)
        if resumed:
            self.say(f"running {os.path.basename(self.program.path)} from line {status.line or 1}"
                     + (" (single block: T steps, R runs on)" if status.single_block else ""))
        elif state == TaskState.AUTO and auto == AutoState.HELD and was_auto != AutoState.HELD:
            self.say(f"feed hold at line {status.line}: S or R resumes, Esc stops", "warning")
        elif state == TaskState.AUTO and auto == AutoState.STEP_WAIT and was_auto != AutoState.STEP_WAIT:
            self.say(f"single block: waiting (line {status.line}); T steps one more, R runs on")

    def _on_engine_event(self, event) -> None:
        if event.kind in ("block", "ack"):
            return  # the status line shows the block; acks arrive as replies
        if event.kind == "message" and "tool" in event.data:
            self.show_tool_change(event)
            return
        for text, severity in self.notes.on_event(event):
            self.say(text, severity)

    def _on_reply(self, reply) -> None:
        if not reply.ack.ok:
            self.say(f"{reply.name} refused: {reply.ack.reason}", "error")
            return
        text = {"machine_on": "machine on: amps enabled; H homes all axes",
                "machine_off": "machine off: amps disabled",
                "estop_reset": "E-stop reset: F2 turns the machine on",
                "reset": "fault reset: F2 turns the machine on"}.get(reply.name)
        if text:
            self.say(text)
        if reply.name == "load_program":
            self.program.in_engine = True
            self.say(f"engine accepted {os.path.basename(self.program.path)}")
            self.refresh_bindings()

    def say(self, text: str, severity: str = "information") -> None:
        style = {"error": "bold red", "warning": "yellow"}.get(severity, "")
        from rich.text import Text
        log = self.query_one(RichLog)
        log.write(Text(text, style))

    # --- a forbidden key says why (check_action already disabled its binding) ---

    def on_key(self, event: events.Key) -> None:
        if self._taken_by_focus(event.key):
            if event.key == "escape":       # Esc stops the machine whatever has focus, and hands the arrows back
                self.set_focus(None)
                self.action_stop()
                self.say("focus back on the machine: arrows jog")
                event.stop()
            return  # the focused widget's own binding (e.g. the error table's arrows) comes first
        for binding in self._bindings.key_to_bindings.get(event.key, ()):
            action = binding.action.split("(")[0]
            reason = self.refusal_for(action)
            if reason:
                self.say(f"{binding.description}: {reason}", "warning")
                event.stop()
                return

    def on_descendant_focus(self, event: events.DescendantFocus) -> None:
        if event.widget.id == "report-errors":
            self.say("error table has the keys: \u2191\u2193 choose, Enter jumps to the line, Esc back to jog")

    def _taken_by_focus(self, key: str) -> bool:
        node = self.focused
        while node is not None and node is not self:
            if key in node._bindings.key_to_bindings or node.check_consume_key(key, None) or key == "escape":
                return True
            node = node.parent
        return False

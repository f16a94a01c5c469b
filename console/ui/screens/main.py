"""The main screen: status line and DRO always, plot, listing, preview, report; polls the engine link.

One screen with helpers that each have one job: machine_commands.py (what a
machine key sends), program_keeper.py (the part program: load, verify, the
engine's copy, prediction), session_keeper.py (offsets and recent files across
restarts), main_dialogs.py (the dialogs and their answers), rules.py (whether a
key may act now, and why not), key_gate.py (when the footer and a refusal are
refreshed). The action_* methods below are the key table's
targets; each hands over to its helper.
"""

from __future__ import annotations

import os

from textual import events
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical
from textual.screen import Screen
from textual.widgets import Footer, RichLog

from console.engine.api import TaskState
from console.ui.engine_notes import EngineNotes
from console.ui.jog_settings import JogSettings, jog_line
from console.ui.key_gate import FooterGate, RefusalVoice
from console.ui.keys import by_key, main_bindings
from console.ui.machine_commands import MachineCommands
from console.ui.program_keeper import Loaded, Predicted, ProgramKeeper
from console.ui.rules import refusal
from console.ui.screens import main_dialogs as dialogs
from console.ui.session_keeper import SessionKeeper
from console.ui.widgets.dro import Dro
from console.ui.widgets.ferror_plot import FerrorPlot
from console.ui.widgets.listing import ProgramListing
from console.ui.widgets.report import VerifyReport
from console.ui.widgets.status_line import StatusLine

STATUS_POLL_S = 0.04      # 25 Hz: the DRO goal is 20 refreshes a second
TRACE_EVERY = 2           # SyncLink reads the trace every 2nd poll; the plot redraws on each new trace
HIDDEN_WHEN_REFUSED = ("pause", "resume", "reset_fault")   # not in the footer when they cannot act
MOVING = (TaskState.AUTO, TaskState.MDI, TaskState.JOG, TaskState.HOMING)
GATED = tuple(dict.fromkeys(b.action.split("(")[0] for b in main_bindings()))   # each action of the keys once


class MessageLog(RichLog):
    """Messages, newest last; never takes focus (the arrows belong to jog)."""

    can_focus = False


class MainScreen(Screen):
    """Everything the machinist needs at the machine on one screen."""

    BINDINGS = main_bindings()
    KEYS = by_key(BINDINGS)
    AUTO_FOCUS = ""  # nothing focused: arrows and PgUp/PgDn jog; Tab reaches the error table

    def __init__(self, link, profile, *, verifier, dialect=None, program_path: str | None = None,
                 poll: bool = True, persist: bool = True, predict: bool = True):
        super().__init__()
        self.link = link
        self.profile = profile
        self.verifier = verifier
        self.dialect = dialect
        self.jog = JogSettings.for_profile(profile)
        self.session = SessionKeeper(profile, link, self.say, persist)
        self.programs = ProgramKeeper(self, self.session, predict=predict)
        self.machine = MachineCommands(link, profile, self.jog, self.say)
        self.notes = EngineNotes(profile)
        self.mdi_history: list[str] = []
        self.mdi_session = None
        self._preload = program_path
        self._poll = poll
        self._polls = 0
        self._generation = -1
        self._trace_generation = -1
        self._last_state = None
        self._from_calibrate = False
        self.footer = FooterGate()
        self.refusals = RefusalVoice()

    @property
    def status(self):
        return self.link.snapshot.status

    @property
    def program(self):
        return self.programs.program

    @property
    def mdi_dialect(self) -> str:
        """Typed lines are read as LinuxCNC reads them (decimal points), whatever the programs' dialect."""
        return "ngc"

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
        self.update_jog_text()
        self.say(f"{self.profile.name} ({self.profile.units}): F1 resets E-stop, F2 machine on, H homes, "
                 "O opens, ? help")
        if self.session.state.problem:
            self.say(self.session.state.problem, "warning")
        if self._poll:
            self.set_interval(STATUS_POLL_S, self.poll_engine)
        self.poll_engine()
        preload = self._preload or self.session.state.last_program
        if preload and (self._preload or os.path.isfile(preload)):
            if not self._preload:
                self.say(f"reopening the last program {preload}")
            self.load_program(preload)

    def say(self, text: str, severity: str = "information") -> None:
        from rich.text import Text
        style = {"error": "bold red", "warning": "yellow"}.get(severity, "")
        self.query_one(RichLog).write(Text(text, style))

    # --- engine polling (UI thread; reads the link's snapshot, never the client) ---

    def poll_engine(self) -> None:
        self._polls += 1
        self.link.poll(with_trace=self._polls % TRACE_EVERY == 0)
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
        if self.programs.sync_engine_copy(status):
            self.refresh_bindings()
        self.session.restore_offsets(status)
        self.session.note_offsets(status)
        self.programs.reverify_on_offset_change(status)
        self._show(snap, status)
        for text, severity in self.notes.on_status(status):
            self.say(text, severity)
        key = (status.state, status.auto_state, status.homed, status.engine_alive, status.line)
        if key != self._last_state:
            for text, severity in self.notes.on_transition(self._last_state, key, status, self.program.path):
                self.say(text, severity)
            self._last_state = key
            self.update_jog_text()
            self._refresh_gates()

    def _show(self, snap, status) -> None:
        self.query_one(StatusLine).show(status, self.programs.label(status))
        dro = self.query_one(Dro)
        dro.show(status)
        if status.state == TaskState.AUTO or status.line:
            self.query_one(ProgramListing).set_exec_line(status.line)
        moving = status.state in MOVING
        self.query_one("#preview").move_tool(status.commanded_pos if dro.commanded else status.machine_pos,
                                             trail=moving, force=not moving)
        if snap.trace_generation != self._trace_generation:
            self._trace_generation = snap.trace_generation
            self.query_one(FerrorPlot).show(snap.trace)
            self.notes.on_trace(snap.trace)

    def _on_engine_event(self, event) -> None:
        if event.kind in ("block", "ack"):
            return  # the status line shows the block; acks arrive as replies
        if event.kind == "message" and "tool" in event.data:
            dialogs.tool_change(self, event)
            return
        for text, severity in self.notes.on_event(event):
            self.say(text, severity)

    def _on_reply(self, reply) -> None:
        for text, severity in self.notes.on_reply(reply):
            self.say(text, severity)
        if reply.ack.ok and reply.name == "load_program":
            self.programs.accepted()
            self.refresh_bindings()

    # --- the program's messages (posted from its worker threads) ---

    def load_program(self, path: str) -> None:
        self.programs.load(path)

    def stop_prediction(self) -> None:
        self.programs.stop_prediction()

    def on_loaded(self, message: Loaded) -> None:
        self.programs.on_loaded(message)
        self.refresh_bindings()

    def on_predicted(self, message: Predicted) -> None:
        self.programs.on_predicted(message)

    def on_verify_report_jump_to_line(self, message: VerifyReport.JumpToLine) -> None:
        self.query_one(ProgramListing).select_line(message.line)
        self.set_focus(None)  # back to jog keys
        self.say(f"line {message.line}")

    def on_screen_resume(self) -> None:
        if not self._from_calibrate:
            return
        self._from_calibrate = False
        # a wizard sets its own jog speed and loads its own program: neither may outlive it
        self.link.send("set_jog_feed", feed=self.jog.speed_per_min)
        self.programs.after_wizard()
        self.update_jog_text()
        self.refresh_bindings()

    # --- the DRO's jog and modal lines ---

    def update_jog_text(self) -> None:
        dro = self.query_one(Dro)
        dro.jog_text = jog_line(self.jog, self.profile, self.status.homed)
        dro.modal_text = self.modal_line()
        dro.refresh_text()

    def modal_line(self) -> str:
        """The running program's codes at its line while it runs; the MDI session's otherwise."""
        from console.ui.modal_text import modal_codes
        status = self.status
        timeline = self.program.modal
        if status.state == TaskState.AUTO and timeline is not None and status.line:
            return timeline.at(status.line)
        return modal_codes(getattr(getattr(self.mdi_session, "interp", None), "state", None), self.profile)

    # --- gating: check_action dims (or hides) a key; a forbidden key says why ---

    def refusal_for(self, action: str) -> str | None:
        return refusal(action, self.status, self.program)

    def check_action(self, action: str, parameters) -> bool | None:
        if action in HIDDEN_WHEN_REFUSED:
            return False if self.refusal_for(action) else True   # hide: not applicable now
        return None if self.refusal_for(action) else True        # dim: forbidden now, reason on press

    def _refresh_gates(self) -> None:
        """The footer follows the keys' states, held back by key_gate.FooterGate."""
        wait = self.footer.decide(tuple(self.check_action(action, ()) for action in GATED))
        if wait == 0.0:
            self.refresh_bindings()
        elif wait:
            self.set_timer(wait, self._look_again)

    def _look_again(self) -> None:
        self.footer.looked_again()
        self._refresh_gates()

    def on_key(self, event: events.Key) -> None:
        if self._taken_by_focus(event.key):
            if event.key == "escape":       # Esc stops the machine whatever has focus, and hands the arrows back
                self.set_focus(None)
                self.action_stop()
                self.say("focus back on the machine: arrows jog")
                event.stop()
            return  # the focused widget's own binding (e.g. the error table's arrows) comes first
        for binding in self.KEYS.get(event.key, ()):
            reason = self.refusal_for(binding.action.split("(")[0])
            if reason:
                text = f"{binding.description}: {reason}"
                if self.refusals.should_say(text):
                    self.say(text, "warning")
                event.stop()
                return

    def _taken_by_focus(self, key: str) -> bool:
        """A focused widget has the key: one of its bindings (first in the active chain), or it types it."""
        focused = self.focused
        if focused is None:
            return False
        if key == "escape":
            return True
        active = self.active_bindings.get(key)
        if active is not None and active.node not in (self, self.app):
            return True
        return any(node.check_consume_key(key, None) for node in focused.ancestors_with_self
                   if node is not self and node is not self.app)

    def on_descendant_focus(self, event: events.DescendantFocus) -> None:
        if event.widget.id == "report-errors":
            self.say("error table has the keys: \u2191\u2193 choose, Enter jumps to the line, Esc back to jog")

    # --- actions: the key table's targets ---

    def action_jog(self, axis: str, direction: int) -> None:
        self.machine.jog_axis(axis, direction)

    def action_jog_rapid(self, axis: str, direction: int) -> None:
        self.machine.jog_rapid(axis, direction)

    def action_jog_faster(self) -> None:
        self.machine.jog_speed(faster=True)
        self.update_jog_text()

    def action_jog_slower(self) -> None:
        self.machine.jog_speed(faster=False)
        self.update_jog_text()

    def action_cycle_increment(self) -> None:
        self.jog.cycle_increment()
        self.update_jog_text()

    def action_continuous(self) -> None:
        self.jog.set_continuous()
        self.update_jog_text()

    def action_select_axis(self, axis: str) -> None:
        self.jog.axis = axis
        self.update_jog_text()

    def action_home_all(self) -> None:
        self.machine.home_all()

    def action_home_selected(self) -> None:
        self.machine.home_selected()

    def action_run(self) -> None:
        if self.status.state != TaskState.AUTO:
            self.query_one("#preview").clear_backplot()   # a new run draws its own backplot
        self.machine.run()

    def action_step(self) -> None:
        self.machine.step()

    def action_pause(self) -> None:
        self.machine.hold()

    def action_resume(self) -> None:
        self.machine.resume()

    def action_stop(self) -> None:
        self.machine.stop()

    def action_reset_fault(self) -> None:
        self.machine.reset_fault()

    def action_feed_override(self, value: float) -> None:
        self.machine.feed_override(value)

    def action_override_up(self) -> None:
        self.machine.override_step(up=True)

    def action_override_down(self) -> None:
        self.machine.override_step(up=False)

    def action_open_program(self) -> None:
        dialogs.open_program(self)

    def action_reload_program(self) -> None:
        self.load_program(self.program.path)

    def action_predict(self) -> None:
        self.say("predicting: the program runs on the simulated mill in the background")
        self.programs.start_prediction()

    def action_mdi(self) -> None:
        dialogs.mdi(self)

    def action_touch_off(self) -> None:
        dialogs.touch_off(self)

    def action_calibrate(self) -> None:
        # on return: the jog speed and the part program go back to the engine
        self._from_calibrate = dialogs.calibrate(self)

    def action_latency(self) -> None:
        dialogs.latency_test(self)

    def action_help(self) -> None:
        dialogs.help_keys(self)

    def action_cycle_view(self) -> None:
        self.say(f"preview view {self.query_one('#preview').cycle_view()}")

    def action_toggle_coords(self) -> None:
        dro = self.query_one(Dro)
        dro.work_first = not dro.work_first
        dro.refresh_text()

    def action_toggle_commanded(self) -> None:
        dro = self.query_one(Dro)
        dro.commanded = not dro.commanded
        dro.refresh_text()

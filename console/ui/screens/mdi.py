"""MDI: one G-code line at a time, decoded in a worker with the session's modal state; Up/Down recall history."""

from __future__ import annotations

from textual import work
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import Input, Label, OptionList


class MdiScreen(ModalScreen[None]):
    """History lives on the main screen, so it survives closing and reopening MDI."""

    BINDINGS = [Binding("escape", "close", "Close"), Binding("up", "recall(-1)", "Older", show=False),
                Binding("down", "recall(1)", "Newer", show=False)]

    def __init__(self, main):
        super().__init__()
        self.main = main
        self._cursor = len(main.mdi_history)

    def compose(self) -> ComposeResult:
        with Vertical(id="dialog"):
            yield Label(f"MDI ({self.main.mdi_dialect} dialect: decimal points, X1 = 1 {self.main.profile.unit_name})")
            yield Label("Enter sends the line; \u2191\u2193 history; Esc closes", id="hint")
            yield Input(placeholder="G1 X1 F10", id="mdi-line")
            yield Label("", id="problem")
            yield OptionList(*self.main.mdi_history[-50:], id="history")

    def action_recall(self, delta: int) -> None:
        history = self.main.mdi_history
        if not history:
            return
        self._cursor = max(0, min(len(history), self._cursor + delta))
        line = history[self._cursor] if self._cursor < len(history) else ""
        self.query_one(Input).value = line
        self.query_one(Input).cursor_position = len(line)

    def on_input_submitted(self, event: Input.Submitted) -> None:
        text = event.value.strip()
        if not text:
            return
        reason = self.main.refusal_for("mdi")
        if reason:
            self.query_one("#problem", Label).update(f"refused: {reason}")
            return
        self._decode(text)

    @work(thread=True, exclusive=True, group="mdi")
    def _decode(self, text: str) -> None:
        try:
            session = self.main.mdi_session
            if session is None:
                from console.commands.machine_files import machine_data
                from console.gcode import MdiSession
                session = self.main.mdi_session = MdiSession(
                    self.main.profile, self.main.mdi_dialect, work_offsets=[self.main.status.work_offset],
                    machine=machine_data(self.main.profile))
            program = session.execute(text, self.main.status.commanded_pos)
        except Exception as exc:  # a decoder problem is shown, never raised
            self.app.call_from_thread(self._problem, f"MDI unavailable: {type(exc).__name__}: {exc}")
            return
        self.app.call_from_thread(self._decoded, text, program)

    def _problem(self, text: str) -> None:
        self.query_one("#problem", Label).update(text)

    def _decoded(self, text: str, program) -> None:
        if program.errors:
            e = program.errors[0]
            self._problem(f"col {e.col}: {e.code} {e.message}")
            return
        history = self.main.mdi_history
        if not history or history[-1] != text:
            history.append(text)
        self._cursor = len(history)
        self.query_one(OptionList).add_option(text)
        self.query_one(Input).value = ""
        self._problem("")
        self.main.link.send("mdi", blocks=program.blocks)
        self.main.say(f"MDI: {text}")
        self.main.update_jog_text()  # the modal codes shown under the DRO

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        self.query_one(Input).value = str(event.option.prompt)
        self.query_one(Input).focus()

    def action_close(self) -> None:
        self.dismiss(None)

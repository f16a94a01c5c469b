"""Touch-off dialog: the value the selected axis should read now (sets G54)."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import Input, Label


class TouchOffScreen(ModalScreen[float | None]):
    BINDINGS = [Binding("escape", "cancel", "Cancel")]

    def __init__(self, axis: str, unit_name: str):
        super().__init__()
        self.axis = axis
        self.unit_name = unit_name

    def compose(self) -> ComposeResult:
        with Vertical(id="dialog"):
            yield Label(f"Touch off {self.axis.upper()}: the work position it reads now ({self.unit_name})")
            yield Label("Enter sets G54; Esc cancels; X Y Z in the main screen pick the axis", id="hint")
            yield Input(value="0", id="value")
            yield Label("", id="problem")

    def on_input_submitted(self, event: Input.Submitted) -> None:
        try:
            value = float(event.value)
        except ValueError:
            self.query_one("#problem", Label).update(f"not a number: {event.value!r}")
            return
        self.dismiss(value)

    def action_cancel(self) -> None:
        self.dismiss(None)

"""M6 tool change prompt: the tool number and its comment; Cycle Start (R or S) goes on, Esc waits."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import Label


class ToolChangeScreen(ModalScreen[bool]):
    BINDINGS = [Binding("r,s", "answer(True)", "Cycle start"), Binding("escape", "answer(False)", "Not yet")]

    def __init__(self, tool, comment: str = "", line: int = 0):
        super().__init__()
        self.tool = tool
        self.comment = comment
        self.line = line

    def compose(self) -> ComposeResult:
        where = f" (line {self.line})" if self.line else ""
        with Vertical(id="dialog"):
            yield Label(f"Tool change{where}: load T{self.tool}", id="tool")
            yield Label(self.comment or "(no comment in the program)", id="tool-comment")
            yield Label("The spindle is where the program stopped it. Change the tool, then:")
            yield Label("R or S: cycle start, the program goes on.  Esc: not yet (R later)", id="hint")

    def action_answer(self, go: bool) -> None:
        self.dismiss(go)

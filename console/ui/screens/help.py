"""Help: every key of the console by its printed name, grouped by what it does; Esc or ? closes."""

from __future__ import annotations

from rich.table import Table
from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import VerticalScroll
from textual.screen import ModalScreen
from textual.widgets import Static

from console.ui.engine_notes import OVERRUN_HELP
from console.ui.key_names import help_rows

INTRO = ("Keys as in LinuxCNC AXIS. A refused key says why in the message line. "
         "Ctrl-P opens the command palette (every action, searchable). Esc or ? closes this.")


class HelpScreen(ModalScreen[None]):
    BINDINGS = [Binding("escape,question_mark,q", "close", "Close")]

    def __init__(self, bindings, loop_now: str = ""):
        super().__init__()
        self.bindings = list(bindings)
        self.loop_now = loop_now          # the overrun counter's meaning with today's figures (L has it live)

    def compose(self) -> ComposeResult:
        with VerticalScroll(id="help"):
            yield Static(Text(INTRO, "dim"), id="help-intro")
            self.table = help_table(self.bindings)
            yield Static(self.table, id="help-keys")
            yield Static(Text(OVERRUN_HELP), id="help-overruns")
            if self.loop_now:
                yield Static(Text("Now: " + self.loop_now, "bold"), id="help-loop-now")

    def action_close(self) -> None:
        self.dismiss(None)


def help_table(bindings) -> Table:
    table = Table.grid(padding=(0, 2))
    table.add_column(style="bold cyan", no_wrap=True)
    table.add_column()
    for group, rows in help_rows(bindings):
        table.add_row(Text(group, "bold underline"), "")
        for keys, description in rows:
            table.add_row(keys, description)
    return table

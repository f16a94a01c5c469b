"""Open a part program: a path field, recent files and a directory browser (Enter on a directory opens it)."""

from __future__ import annotations

import os
from pathlib import Path

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import DirectoryTree, Input, Label, OptionList
from textual.widgets.option_list import Option

from console.ui.loader import not_a_program

PROGRAM_SUFFIXES = {".nc", ".ngc", ".tap", ".gcode", ".cnc", ".txt", ""}


class ProgramTree(DirectoryTree):
    def filter_paths(self, paths):
        return [p for p in paths if not p.name.startswith(".")
                and (p.is_dir() or p.suffix.lower() in PROGRAM_SUFFIXES)]


class OpenFileScreen(ModalScreen[str | None]):
    """Type a path (a directory browses into it) or pick a recent file or one from the tree; Esc cancels."""

    BINDINGS = [Binding("escape", "cancel", "Cancel"), Binding("backspace", "up_dir", "Up", show=False)]
    AUTO_FOCUS = "#path"

    def __init__(self, start: str, recent: list[str] | None = None):
        super().__init__()
        start_path = Path(start)
        self.start_dir = str(start_path if start_path.is_dir() else start_path.parent)
        self.start_file = "" if start_path.is_dir() else str(start_path)
        self.recent = [p for p in (recent or []) if os.path.isfile(p)]

    def compose(self) -> ComposeResult:
        with Vertical(id="dialog"):
            yield Label("Open program: Enter opens a file or browses a directory; Tab moves; Esc cancels")
            yield Input(value=self.start_file or self.start_dir + os.sep, id="path")
            if self.recent:
                yield Label("Recent:", classes="dim")
                yield OptionList(*[Option(p, id=p) for p in self.recent], id="recent")
            yield Label(self.start_dir, id="tree-root")
            yield ProgramTree(self.start_dir, id="tree")
            yield Label("", id="problem")

    def on_mount(self) -> None:
        self._focus_path()

    def on_screen_resume(self) -> None:
        # typing a path is the first thing most people do; after the first refresh as well, because the
        # tree (loading in its worker) may take the focus when it finishes on a busy machine
        self._focus_path()
        self.call_after_refresh(self._focus_path)

    def _focus_path(self) -> None:
        if not isinstance(self.focused, (Input, OptionList)) or self.focused is None:
            self.query_one("#path", Input).focus()

    def on_input_submitted(self, event: Input.Submitted) -> None:
        self._choose(event.value.strip())

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        self._choose(str(event.option.id))

    def on_directory_tree_file_selected(self, event: DirectoryTree.FileSelected) -> None:
        self._choose(str(event.path))

    def _choose(self, path: str) -> None:
        path = os.path.abspath(os.path.expanduser(path)) if path else self.start_dir
        if os.path.isdir(path):
            self._browse(path)
            return
        problem = not_a_program(path)
        if problem:
            self.query_one("#problem", Label).update(problem)
            return
        self.dismiss(path)

    def _browse(self, directory: str) -> None:
        tree = self.query_one(ProgramTree)
        tree.path = directory
        self.query_one("#tree-root", Label).update(directory)
        self.query_one("#path", Input).value = directory.rstrip(os.sep) + os.sep
        self.query_one("#problem", Label).update("")   # the focus stays: typing goes on where it was

    def action_up_dir(self) -> None:
        if not isinstance(self.focused, Input):
            self._browse(str(Path(str(self.query_one(ProgramTree).path)).parent))

    def action_cancel(self) -> None:
        self.dismiss(None)

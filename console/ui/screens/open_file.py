"""File picker for part programs: a path field and a directory tree (Enter or select opens)."""

from __future__ import annotations

import os
from pathlib import Path

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import DirectoryTree, Input, Label

PROGRAM_SUFFIXES = {".nc", ".ngc", ".tap", ".gcode", ".cnc", ".txt", ""}


class ProgramTree(DirectoryTree):
    def filter_paths(self, paths):
        return [p for p in paths if not p.name.startswith(".")
                and (p.is_dir() or p.suffix.lower() in PROGRAM_SUFFIXES)]


class OpenFileScreen(ModalScreen[str | None]):
    """Type a path or pick one; Esc cancels."""

    BINDINGS = [Binding("escape", "cancel", "Cancel")]

    def __init__(self, start: str):
        super().__init__()
        start_path = Path(start)
        self.start_dir = str(start_path if start_path.is_dir() else start_path.parent)
        self.start_file = "" if start_path.is_dir() else str(start_path)

    def compose(self) -> ComposeResult:
        with Vertical(id="dialog"):
            yield Label("Open program: type a path and Enter, or pick below (Tab moves, Esc cancels)")
            yield Input(value=self.start_file or self.start_dir + os.sep, id="path")
            yield ProgramTree(self.start_dir, id="tree")
            yield Label("", id="problem")

    def on_input_submitted(self, event: Input.Submitted) -> None:
        self._choose(event.value.strip())

    def on_directory_tree_file_selected(self, event: DirectoryTree.FileSelected) -> None:
        self._choose(str(event.path))

    def _choose(self, path: str) -> None:
        path = os.path.expanduser(path)
        if os.path.isfile(path):
            self.dismiss(path)
        else:
            self.query_one("#problem", Label).update(f"not a file: {path}")

    def action_cancel(self) -> None:
        self.dismiss(None)

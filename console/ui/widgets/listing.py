"""The program listing: every source line, the executing line highlighted and kept in view, a selection."""

from __future__ import annotations

from rich.segment import Segment
from rich.style import Style
from textual import events
from textual.geometry import Size
from textual.message import Message
from textual.scroll_view import ScrollView
from textual.strip import Strip

_EXEC = Style(color="black", bgcolor="green", bold=True)
_SELECTED = Style(reverse=True)
_ERROR = Style(color="red", bold=True)
_NUMBER = Style(dim=True)


class ProgramListing(ScrollView):
    """Renders only the visible lines, so a million-line file costs nothing to show."""

    can_focus = False  # arrows jog; lines are selected with the mouse or from the verify report

    class LineSelected(Message):
        def __init__(self, line: int) -> None:
            super().__init__()
            self.line = line

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.lines: list[str] = []
        self.exec_line = 0          # 1-based; 0 = none
        self.selected_line = 0
        self.error_lines: set[int] = set()

    def set_program(self, lines: list[str], error_lines: set[int]) -> None:
        self.lines = lines
        self.error_lines = error_lines
        self.exec_line = 0
        self.selected_line = 0
        width = max((len(s) for s in lines[:5000]), default=0) + 8
        self.virtual_size = Size(width, len(lines))
        self.scroll_home(animate=False)
        self.refresh()

    def set_exec_line(self, line: int) -> None:
        if line == self.exec_line:
            return
        self.exec_line = line
        if line:
            self._keep_in_view(line)
        self.refresh()

    def select_line(self, line: int) -> None:
        self.selected_line = line
        self._keep_in_view(line)
        self.refresh()

    def _keep_in_view(self, line: int) -> None:
        top, height = int(self.scroll_offset.y), self.scrollable_content_region.height
        if height <= 0:
            return
        if not top <= line - 1 < top + height:
            self.scroll_to(y=max(0, line - 1 - height // 3), animate=False)

    def render_line(self, y: int) -> Strip:
        index = int(self.scroll_offset.y) + y
        width = self.scrollable_content_region.width
        if index >= len(self.lines):
            return Strip.blank(width)
        number = index + 1
        style = Style()
        if number in self.error_lines:
            style = _ERROR
        if number == self.selected_line:
            style = style + _SELECTED
        if number == self.exec_line:
            style = _EXEC
        text = self.lines[index].expandtabs(4)[int(self.scroll_offset.x):]
        marker = ">" if number == self.exec_line else " "
        segments = [Segment(f"{marker}{number:>5} ", _NUMBER if number != self.exec_line else _EXEC),
                    Segment(text, style)]
        return Strip(segments).adjust_cell_length(width, style if number == self.exec_line else None)

    def on_click(self, event: events.Click) -> None:
        line = int(self.scroll_offset.y) + event.y + 1
        if 1 <= line <= len(self.lines):
            self.select_line(line)
            self.post_message(self.LineSelected(line))

"""Base for the braille plots: a header line plus canvas rows, drawn as strips (Textual's line API)."""

from __future__ import annotations

from functools import lru_cache

from rich.segment import Segment
from rich.style import Style
from rich.text import Text
from textual.strip import Strip
from textual.widget import Widget


@lru_cache(maxsize=64)
def _style(name: str) -> Style:
    return Style.parse(name) if name else Style()


class CanvasWidget(Widget):
    """Subclasses build (header Text, canvas rows); a repaint happens only if they differ from the last."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._picture = None
        self._picture_size = None
        self._strips: list[Strip] = []
        self.redraws = 0

    def build(self) -> tuple[Text, list]:
        raise NotImplementedError

    def update_picture(self, force: bool = False) -> None:
        if not self.is_mounted:
            return
        picture = self.build()
        if force or picture != self._picture:
            self._set(picture)
            self.refresh()

    def _set(self, picture) -> None:
        header, rows = picture
        self._picture, self._picture_size = picture, self.size
        width = self.size.width
        head = [seg for seg in header.render(self.app.console) if seg.text != "\n"]
        strips = [Strip(head).crop_extend(0, width, None)]
        strips += [Strip([Segment(text, _style(style)) for text, style in runs]).crop_extend(0, width, None)
                   for runs in rows]
        self._strips = strips

    def render_line(self, y: int) -> Strip:
        if y == 0:
            self.redraws += 1
        if self._picture is None or self._picture_size != self.size:
            self._set(self.build())
        return self._strips[y] if y < len(self._strips) else Strip.blank(self.size.width)

"""The DRO: work and machine position (# swaps), actual or commanded (@), following error, feeds."""

from __future__ import annotations

from rich.text import Text
from textual.widget import Widget

from console.engine.api import Status


class Dro(Widget):
    """Position readout; `renders` counts repaints so the bench can report the refresh rate."""

    DEFAULT_CSS = "Dro { height: 8; }"

    def __init__(self, unit_name: str, decimals: int, **kwargs):
        super().__init__(**kwargs)
        self.unit_name = unit_name
        self.decimals = decimals
        self.work_first = True        # '#' toggles which coordinate system leads
        self.commanded = False        # '@' toggles actual / commanded
        self.jog_text = ""
        self.modal_text = ""
        self.renders = 0
        self._status = Status()
        self._text: Text | None = None

    def show(self, status: Status) -> None:
        """Repaint only when what the DRO shows changed (an idle machine costs nothing)."""
        self._status = status
        text = self._build_text()
        if text != self._text:
            self._text = text
            self.refresh()

    def refresh_text(self) -> None:
        self._text = None
        self.show(self._status)

    def render(self) -> Text:
        self.renders += 1
        if self._text is None:
            self._text = self._build_text()
        return self._text

    def _build_text(self) -> Text:
        s = self._status
        pos = s.commanded_pos if self.commanded else s.machine_pos
        work = tuple(p - o for p, o in zip(pos, s.work_offset))
        first, second = (work, pos) if self.work_first else (pos, work)
        names = ("WORK", "MACH") if self.work_first else ("MACH", "WORK")
        w = self.decimals + 6
        out = Text(no_wrap=True, overflow="crop")
        kind = "CMD" if self.commanded else "ACT"
        out.append(f"    {names[0] + ' ' + kind:>{w}} {names[1]:>{w}} {'FERR':>{w - 1}}\n", "dim")
        for i, axis in enumerate("XYZ"):
            homed = s.homed[i]
            out.append(f" {axis}{'*' if homed else ' '} ", "bold green" if homed else "bold red")
            out.append(f"{first[i]:>{w}.{self.decimals}f}", "bold")
            out.append(f" {second[i]:>{w}.{self.decimals}f}", "")
            out.append(f" {s.ferror[i]:>+{w - 1}.{self.decimals}f}\n", "yellow")
        out.append(f" F {s.feed_cmd:.1f}/{s.feed_actual:.1f} {self.unit_name}/min"
                   f"  DTG {s.distance_to_go:.{self.decimals}f}\n")
        spin = {1: "CW", -1: "CCW"}.get(s.spindle_dir, "off")
        out.append(f" S {s.spindle_rpm:.0f} rpm {spin}  {self.modal_text}\n")
        out.append(f" {self.jog_text}", "cyan")
        return out

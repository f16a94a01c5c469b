"""The status line: machine state, mode, homed flags, fault, program line, overrides, loop, frame gap, card."""

from __future__ import annotations

from rich.text import Text
from textual.widget import Widget

from console.engine.api import AutoState, Status, TaskState

PROGRAM_COLUMNS = 34       # the most the line/block/program part takes on a wide screen
GAP_WARN_PERIODS = 2.0     # a gap this many sample periods long means at least one period went without a frame
_MODE = {TaskState.AUTO: "AUTO", TaskState.MDI: "MDI", TaskState.HOMING: "MANUAL:HOMING",
         TaskState.JOG: "MANUAL:JOG"}


def state_badge(status: Status) -> tuple[str, str]:
    if not status.engine_alive:
        return "ENGINE LOST", "bold white on red"
    if status.state == TaskState.ESTOP:
        return "E-STOP", "bold white on red"
    if status.state == TaskState.FAULT:
        return "FAULT", "bold white on red"
    if status.state == TaskState.OFF:
        return "MACHINE OFF", "bold black on yellow"
    return "MACHINE ON", "bold black on green"


class StatusLine(Widget):
    """Two lines, always on screen; the second carries the fault reason when there is one."""

    DEFAULT_CSS = "StatusLine { height: 2; }"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._status = Status()
        self._program = ""
        self._counted = True
        self._text: Text | None = None

    def show(self, status: Status, program: tuple[str, bool] | str) -> None:
        """program: (name, whether the engine's block counts are this program's) or just the name."""
        name, counted = (program, True) if isinstance(program, str) else program
        self._status, self._program, self._counted = status, name, counted
        text = self._build_text()
        if text != self._text:
            self._text = text
            self.refresh()

    def render(self) -> Text:
        if self._text is None:
            self._text = self._build_text()
        return self._text

    def _build_text(self) -> Text:
        s = self._status
        badge, style = state_badge(s)
        line = Text(no_wrap=True, overflow="ellipsis")
        line.append(f" {badge} ", style)
        mode = _MODE.get(s.state, "MANUAL")
        if s.state == TaskState.AUTO and s.auto_state != AutoState.NONE:
            mode += f":{s.auto_state.value}"
        line.append(f" {mode}", "bold")
        line.append("  homed ")
        for axis, homed in zip("XYZ", s.homed):
            line.append(axis + ("*" if homed else "-"), "green" if homed else "red")
        if s.homing_axis:
            line.append(f" ({s.homing_axis.upper()} {s.homing_phase})", "yellow")
        line.append(f"  FO {s.feed_override * 100:.0f}% RO {s.rapid_override * 100:.0f}%")
        if s.single_block:
            line.append("  SB", "yellow")
        limits = getattr(s, "limits", ())
        if limits:
            line.append(f"  LIMIT {' '.join(limits)}", "bold white on red")
        if getattr(s, "estop_input", False):
            line.append("  E-STOP INPUT OPEN", "bold white on red")
        line.append("\n")
        if s.fault or not s.engine_alive:
            fix = {TaskState.ESTOP: " (F1 resets)", TaskState.FAULT: " (F3 resets)"}.get(s.state, "")
            line.append(f" {s.fault or 'engine not answering'}{fix}", "bold red")
        else:
            where = f"line {s.line}" if s.line else "line -"
            if s.blocks_total and self._counted:   # another program's counts (a wizard's) are not shown
                where += f" blk {s.block_index}/{s.blocks_total}"
            tail = self._loop_text(s)
            # the program's name gives way first: the loop, the gap and the card always fit at 80 columns
            room = max(len(where) + 1, min(PROGRAM_COLUMNS, (self.size.width or 80) - tail.cell_len))
            line.append(_cut(f" {where} {self._program}", room), "cyan")
            line.append_text(tail)
        return line

    @staticmethod
    def _loop_text(s: Status) -> Text:
        lp = s.loop
        tail = Text(f"  {lp.rate_hz:.0f} Hz")
        tail.append(f" late p99 {lp.lateness_p99_us / 1000:.1f}ms ovr {lp.overruns}",
                    "yellow" if lp.overruns else "")
        # the longest the card went without a frame since the engine started (its watchdog's concern)
        missed = lp.rate_hz and s.max_frame_gap_ms * lp.rate_hz / 1000.0 >= GAP_WARN_PERIODS
        tail.append(f" gap {s.max_frame_gap_ms:.1f}ms", "yellow" if missed else "")
        tail.append(f"  card {s.card or '?'}")
        return tail


def _cut(text: str, columns: int) -> str:
    """text in at most columns characters, an ellipsis marking a cut."""
    return text if len(text) <= columns else text[:columns - 1] + "…"

"""Verify report: verdict, extents against soft limits, time estimate, and the errors (select -> jump)."""

from __future__ import annotations

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Vertical
from textual.message import Message
from textual.widgets import DataTable, ProgressBar, Static


def format_duration(seconds: float | None) -> str:
    if seconds is None:
        return "?"
    minutes, sec = divmod(int(round(seconds)), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}h{minutes:02d}m{sec:02d}s" if hours else f"{minutes}m{sec:02d}s"


def summary_text(report, problem: str, unit: str) -> Text:
    """Three short lines, each cut at the pane's edge (the error table below has the details)."""
    out = Text(no_wrap=True, overflow="ellipsis")
    prog = report.program
    if problem:
        out.append("REFUSED ", "bold white on red")
        out.append(problem, "red")
    else:
        out.append("VERIFIED ", "bold black on green")
        out.append(f"{len(prog.blocks)} blocks", "green")
    dialect = getattr(prog, "dialect", "")
    out.append(f"\n{dialect + ' ' if dialect else ''}est. {format_duration(report.estimated_time_s)}")
    if prog.warnings:
        out.append(f"  {len(prog.warnings)} warning(s)", "yellow")
    limits = "within soft limits" if report.within_soft_limits else "OUTSIDE soft limits"
    out.append("  ")
    out.append(limits, "green" if report.within_soft_limits else "bold red")
    lo = " ".join(f"{v:.4f}" for v in report.extents_min)
    hi = " ".join(f"{v:.4f}" for v in report.extents_max)
    out.append(f"\nextents [{lo}]..[{hi}] {unit}", "dim")
    return out


def prediction_text(pred, unit: str) -> Text:
    out = Text(no_wrap=True, overflow="ellipsis")
    if pred is None:
        out.append("predicting: the program runs on the simulated mill (E runs it again)...", "dim")
        return out
    if pred.failure:
        out.append(f"prediction failed: {pred.failure}", "yellow")
        return out
    over = pred.lines_over
    out.append("PREDICTED ", "bold black on yellow" if over else "bold black on green")
    out.append(f"max contour error {pred.max_error:.4f} {unit} (tol {pred.tolerance:g})")
    if over:
        out.append(f"; over tol: line {', '.join(map(str, over[:12]))}" + (" ..." if len(over) > 12 else ""),
                   "yellow")
    return out


class VerifyReport(Vertical):
    """Hidden until a load starts; the error table is focusable (Tab), Enter or click jumps to the line."""

    class JumpToLine(Message):
        def __init__(self, line: int) -> None:
            super().__init__()
            self.line = line

    def compose(self) -> ComposeResult:
        yield Static("", id="report-summary")
        yield Static("", id="report-predict")
        yield ProgressBar(total=100, show_eta=False, id="verify-progress")
        yield DataTable(id="report-errors", cursor_type="row", zebra_stripes=False)

    def on_mount(self) -> None:
        table = self.query_one(DataTable)
        table.add_columns("line", "col", "code", "message")
        table.display = False
        self.query_one(ProgressBar).display = False

    def verifying(self, path: str) -> None:
        self.query_one("#report-summary", Static).update(f"verifying {path} ...")
        bar = self.query_one(ProgressBar)
        bar.display = True
        bar.update(total=100, progress=0)
        self.query_one(DataTable).display = False
        self.query_one("#report-predict", Static).update("")

    def predicting(self) -> None:
        self.query_one("#report-predict", Static).update(prediction_text(None, ""))

    def show_prediction(self, pred, unit: str) -> None:
        self.query_one("#report-predict", Static).update(prediction_text(pred, unit))

    def progress(self, done: int, total: int) -> None:
        self.query_one(ProgressBar).update(total=max(total, 1), progress=done)

    def failed(self, message: str) -> None:
        self.query_one(ProgressBar).display = False
        self.query_one("#report-summary", Static).update(Text(message, "bold red"))

    def show_report(self, report, problem: str, unit: str) -> None:
        self.query_one(ProgressBar).display = False
        self.query_one("#report-summary", Static).update(summary_text(report, problem, unit))
        table = self.query_one(DataTable)
        table.clear()
        items = [(e, "error") for e in report.program.errors] + [(w, "warning") for w in report.program.warnings]
        for item, kind in items:
            style = "red" if kind == "error" else "yellow"
            table.add_row(str(item.line), str(item.col), Text(item.code, style), item.message,
                          key=f"{kind}:{item.line}:{item.col}:{table.row_count}")
        table.display = bool(items)

    def on_data_table_row_selected(self, event: DataTable.RowSelected) -> None:
        line = int(str(event.data_table.get_row(event.row_key)[0]))
        self.post_message(self.JumpToLine(line))

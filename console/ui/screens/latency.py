"""Latency: what the loop figures on the status line mean now, and the latency test's verdict (L, or the palette).

The test runs `mill-console latency-test` in a child process from a worker
thread; the UI shows its progress and stays live. Enter runs it again, Esc
closes (and stops a test that is still running).
"""

from __future__ import annotations

import time

from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import VerticalScroll
from textual.message import Message
from textual.screen import ModalScreen
from textual.widgets import Label, ProgressBar, Static

from console.ui.engine_notes import OVERRUN_HELP
from console.ui.latency_job import LatencyJob

REFRESH_S = 0.5


class TestDone(Message):
    def __init__(self, job, result) -> None:
        super().__init__()
        self.job = job
        self.result = result


class LatencyScreen(ModalScreen[None]):
    BINDINGS = [Binding("escape,q", "close", "Close"), Binding("enter", "run_test", "Run again")]

    def __init__(self, main):
        super().__init__()
        self.main = main                      # the MainScreen: its status and its notes' figures
        self.job = None
        self.result = None
        self._started = 0.0

    def compose(self) -> ComposeResult:
        with VerticalScroll(id="help"):
            yield Label("Loop now (status line 'late p99', 'ovr', 'gap')", classes="title")
            yield Static("", id="latency-now")
            yield Static(Text(OVERRUN_HELP, "dim"), id="latency-help")
            yield Label("Latency test (after LinuxCNC's latency-test): the bare clock, then the full cycle "
                        "on the simulated card", classes="title")
            yield ProgressBar(show_eta=False, id="latency-progress")
            yield Label("", id="latency-state")
            yield Static("", id="latency-result")
            yield Label("Enter: run again   Esc: close", id="hint")

    def on_mount(self) -> None:
        self.query_one(ProgressBar).display = False      # shown while a test runs (idle, it would animate)
        self._show_now()
        self.set_interval(REFRESH_S, self._tick)
        self.action_run_test()

    def _show_now(self) -> None:
        self.query_one("#latency-now", Static).update(self.main.notes.meaning(self.main.status))

    def _tick(self) -> None:
        self._show_now()
        if self.job is not None:
            elapsed = time.monotonic() - self._started
            self.query_one(ProgressBar).update(progress=min(elapsed, self.job.expected_s))
            self.query_one("#latency-state", Label).update(
                f"measuring: {elapsed:.0f} s of about {self.job.expected_s:.0f} s (the console stays usable)")

    def action_run_test(self) -> None:
        if self.job is not None:
            return
        reason = self.main.refusal_for("latency_test")
        if reason:
            self.query_one("#latency-state", Label).update(f"not now: {reason}")
            return
        job = self.job = LatencyJob(self.main.profile)
        self._started = time.monotonic()
        bar = self.query_one(ProgressBar)
        bar.display = True
        bar.update(total=job.expected_s, progress=0)
        self.query_one("#latency-result", Static).update("")
        self._tick()
        # posted, not called: a message to a screen already closed is dropped, never an error
        self.run_worker(lambda: self.post_message(TestDone(job, job.run())), thread=True, group="latency")

    def on_test_done(self, message: TestDone) -> None:
        job, result = message.job, message.result
        if job is not self.job:
            return
        self.job = None
        if result is None:
            return                      # cancelled
        self.result = result
        self.query_one(ProgressBar).update(progress=job.expected_s)
        self.query_one("#latency-state", Label).update("done" if not result.failure else "failed")
        self.query_one("#latency-result", Static).update(Text("\n".join(result.lines())))
        self.main.say(f"latency test: {result.data['verdict']}" if not result.failure else
                      result.lines()[0], "information" if not result.failure else "warning")

    def action_close(self) -> None:
        job, self.job = self.job, None
        if job is not None:
            job.cancel()
        self.dismiss(None)

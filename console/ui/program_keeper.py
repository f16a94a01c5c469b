"""The main screen's part program: loaded and verified off the UI thread, the engine's copy kept current
(a wizard loads its own programs), verified again when the work offset changes, predicted in the background.

Composed into MainScreen (`screen.programs`); the screen's message handlers hand
Loaded and Predicted to it. Widgets are the screen's: listing, report, preview.
"""

from __future__ import annotations

import os
import time

from textual.message import Message

from console.engine.api import TaskState
from console.ui.loader import LoadResult, load_and_verify, not_a_program, verify_in_subprocess
from console.ui.rules import LoadedProgram
from console.ui.session_keeper import same_offset
from console.ui.widgets.listing import ProgramListing
from console.ui.widgets.report import VerifyReport

RUNNING = (TaskState.AUTO, TaskState.MDI)


class Loaded(Message):
    def __init__(self, result: LoadResult, offset) -> None:
        super().__init__()
        self.result = result
        self.offset = offset


class Predicted(Message):
    def __init__(self, path: str, prediction) -> None:
        super().__init__()
        self.path = path
        self.prediction = prediction


class ProgramKeeper:
    def __init__(self, screen, session, *, predict: bool = True):
        self.screen = screen
        self.session = session
        self.predict_enabled = predict
        self.program = LoadedProgram()
        self.prediction = None            # the running PredictionJob, if any
        self._sent_name = ""
        self._verified_offset = None

    @property
    def link(self):
        return self.screen.link

    @property
    def profile(self):
        return self.screen.profile

    def say(self, text: str, severity: str = "information") -> None:
        self.screen.say(text, severity)

    # --- load and verify ---
    def load(self, path: str) -> None:
        path = os.path.abspath(os.path.expanduser(path))
        self.stop_prediction()
        self.program = LoadedProgram(path=path, phase="verifying")
        report = self.screen.query_one(VerifyReport)
        report.display = True
        report.verifying(os.path.basename(path))
        self.screen.query_one("#preview").set_prediction(None)
        self.screen.refresh_bindings()
        refused = not_a_program(path)
        if refused:   # a directory or a binary: one line, the previous listing is not replaced
            self.screen.post_message(Loaded(LoadResult(path, [], failure=refused), None))
            return
        self.screen.run_worker(lambda: self._verify(path), thread=True, exclusive=True, group="verify")

    def _verify(self, path: str) -> None:
        """Worker thread: verify in a child process (or in this thread for the tests' fake verifier)."""
        last = [0.0]
        app, report = self.screen.app, self.screen.query_one(VerifyReport)

        def progress(done: int, total: int) -> None:
            now = time.monotonic()
            if now - last[0] > 0.05 or done >= total:  # at most 20 progress updates a second
                last[0] = now
                app.call_from_thread(report.progress, done, total)

        status = self.link.snapshot.status
        context = {"work_offset": status.work_offset, "start": status.machine_pos}
        run = verify_in_subprocess if app.verify_in_process else load_and_verify
        result = run(path, self.profile, self.screen.dialect, self.screen.verifier, progress, context)
        self.screen.post_message(Loaded(result, status.work_offset))

    def on_loaded(self, message: Loaded) -> None:
        result = message.result
        self._verified_offset = message.offset
        report_pane = self.screen.query_one(VerifyReport)
        listing = self.screen.query_one(ProgramListing)
        self.session.remember(result.path)
        if result.failure:
            self.program = LoadedProgram(path=result.path, lines=result.lines, phase="failed",
                                         problem=result.failure)
            listing.set_program(result.lines, set())
            report_pane.failed(result.failure)
            self.say(result.failure, "error")
            return
        report = result.report
        errors = {e.line for e in report.program.errors}
        phase = "refused" if result.problem else "verified"
        self.program = LoadedProgram(result.path, result.lines, report, phase, result.problem,
                                     modal=result.modal)
        listing.set_program(result.lines, errors)
        report_pane.show_report(report, result.problem, self.profile.unit_name)
        self.screen.query_one("#preview").set_toolpath(result.toolpath)
        name = os.path.basename(result.path)
        if result.problem:
            self.say(f"{name}: {result.problem}", "error")
            if errors:
                listing.select_line(min(errors))
        else:
            self.say(f"{name}: verified, {len(report.program.blocks)} blocks; sending to the engine")
            self._send()
            if self.predict_enabled:
                self.start_prediction()

    def _send(self) -> None:
        self._sent_name = os.path.basename(self.program.path)
        program = self.program.report.program
        self.link.send("load_program", blocks=program.blocks, name=self._sent_name,
                       tools=getattr(program, "tool_comments", None))   # the M6 event names the tool

    def accepted(self) -> None:
        """The engine acknowledged load_program."""
        self.program.in_engine = True
        self.say(f"engine accepted {os.path.basename(self.program.path)}")

    # --- the engine's copy: a wizard loads its own programs ---
    def label(self, status) -> tuple[str, bool]:
        """(name for the status line, whether the engine's block counts are this program's)."""
        name = os.path.basename(self.program.path)
        return name, bool(self.program.in_engine and status.program_name == self._sent_name)

    def sync_engine_copy(self, status) -> bool:
        """Send the program again when the engine holds another one; True when it was sent."""
        if not self.program.in_engine or status.state in RUNNING or not status.program_name:
            return False
        if status.program_name == self._sent_name:
            return False
        self.program.in_engine = False
        self.say(f"the engine holds {status.program_name!r} now, not {self._sent_name!r}: sending it again")
        self._send()
        return True

    def after_wizard(self) -> None:
        """Back from Calibrate: whatever the wizard loaded may not outlive it."""
        if self.program.phase == "verified":
            self.program.in_engine = False
            self._send()

    def reverify_on_offset_change(self, status) -> None:
        """A verify holds for the work offset it was made with (soft limits are in machine coordinates)."""
        if status.state in RUNNING or self.program.phase not in ("verified", "refused"):
            return
        if self._verified_offset is not None and not same_offset(tuple(status.work_offset), self._verified_offset):
            self.say("work offset changed: verifying the program again")
            self.load(self.program.path)

    # --- prediction: the program on the simulated mill, in a child process ---
    def start_prediction(self) -> None:
        self.stop_prediction()
        from console.ui.prediction import PredictionJob
        status = self.link.snapshot.status
        job = self.prediction = PredictionJob(self.profile, self.program.report.program.blocks,
                                              status.machine_pos, self.screen.dialect)
        self.screen.query_one(VerifyReport).predicting()
        path = self.program.path
        self.screen.run_worker(lambda: self.screen.post_message(Predicted(path, job.run())), thread=True,
                               group="predict")

    def stop_prediction(self) -> None:
        job, self.prediction = self.prediction, None
        if job is not None:
            job.cancel()

    def on_predicted(self, message: Predicted) -> None:
        pred = message.prediction
        if message.path != self.program.path or pred is None:
            return      # superseded by a newer load, or cancelled
        self.screen.query_one(VerifyReport).show_prediction(pred, self.profile.unit_name)
        if pred.failure:
            self.say(f"prediction failed: {pred.failure}", "warning")
            return
        self.screen.query_one("#preview").set_prediction(pred)
        over, unit = pred.lines_over, self.profile.unit_name
        self.say(f"prediction: max contour error {pred.max_error:.4f} {unit}"
                 + (f"; {len(over)} line(s) over {pred.tolerance:g}: {', '.join(map(str, over[:8]))}"
                    if over else f", within {pred.tolerance:g}"), "warning" if over else "information")

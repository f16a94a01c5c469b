"""Main-screen program handling: load and verify off the UI thread, keep the engine's copy current,
re-verify when the work offset changes, restore and save the session, tool change prompts, prediction."""

from __future__ import annotations

import os
import time

from textual import work
from textual.message import Message

from console.engine.api import TaskState
from console.ui.loader import LoadResult, load_and_verify, not_a_program, verify_in_subprocess
from console.ui.rules import LoadedProgram
from console.ui.session_state import save_state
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


def _same(a, b) -> bool:
    return a is not None and b is not None and all(abs(x - y) < 1e-9 for x, y in zip(a, b))


class MainProgram:
    """Mixed into MainScreen."""

    _sent_name = ""
    _from_calibrate = False

    # --- load and verify ---

    def load_program(self, path: str) -> None:
        path = os.path.abspath(os.path.expanduser(path))
        self.stop_prediction()
        self.program = LoadedProgram(path=path, phase="verifying")
        report = self.query_one(VerifyReport)
        report.display = True
        report.verifying(os.path.basename(path))
        self.query_one("#preview").set_prediction(None)
        self.refresh_bindings()
        refused = not_a_program(path)
        if refused:   # a directory or a binary: one line, the previous listing is not replaced
            self.post_message(Loaded(LoadResult(path, [], failure=refused), None))
            return
        self._verify(path)

    @work(thread=True, exclusive=True, group="verify")
    def _verify(self, path: str) -> None:
        last = [0.0]

        def progress(done: int, total: int) -> None:
            now = time.monotonic()
            if now - last[0] > 0.05 or done >= total:  # at most 20 progress updates a second
                last[0] = now
                self.app.call_from_thread(self.query_one(VerifyReport).progress, done, total)

        status = self.link.snapshot.status
        context = {"work_offset": status.work_offset, "start": status.machine_pos}
        run = verify_in_subprocess if self.app.verify_in_process else load_and_verify
        result = run(path, self.profile, self.dialect, self.verifier, progress, context)
        self.post_message(Loaded(result, status.work_offset))

    def on_loaded(self, message: Loaded) -> None:
        result = message.result
        self._verified_offset = message.offset
        report_pane = self.query_one(VerifyReport)
        listing = self.query_one(ProgramListing)
        self._remember(result.path)
        if result.failure:
            self.program = LoadedProgram(path=result.path, lines=result.lines, phase="failed",
                                         problem=result.failure)
            listing.set_program(result.lines, set())
            report_pane.failed(result.failure)
            self.say(result.failure, "error")
            self.refresh_bindings()
            return
        report = result.report
        errors = {e.line for e in report.program.errors}
        phase = "refused" if result.problem else "verified"
        self.program = LoadedProgram(result.path, result.lines, report, phase, result.problem,
                                     modal=result.modal)
        listing.set_program(result.lines, errors)
        report_pane.show_report(report, result.problem, self.profile.unit_name)
        self.query_one("#preview").set_toolpath(result.toolpath)
        name = os.path.basename(result.path)
        if result.problem:
            self.say(f"{name}: {result.problem}", "error")
            if errors:
                listing.select_line(min(errors))
        else:
            self.say(f"{name}: verified, {len(report.program.blocks)} blocks; sending to the engine")
            self._send_program()
            if self.predict_enabled:
                self.start_prediction()
        self.refresh_bindings()

    def _send_program(self) -> None:
        self._sent_name = os.path.basename(self.program.path)
        program = self.program.report.program
        self.link.send("load_program", blocks=program.blocks, name=self._sent_name,
                       tools=getattr(program, "tool_comments", None))   # the M6 event names the tool

    def on_verify_report_jump_to_line(self, message: VerifyReport.JumpToLine) -> None:
        self.query_one(ProgramListing).select_line(message.line)
        self.set_focus(None)  # back to jog keys
        self.say(f"line {message.line}")

    # --- the engine's copy: a wizard loads its own programs ---

    def program_label(self, status) -> tuple[str, bool]:
        """(name for the status line, whether the engine's block counts are this program's)."""
        name = os.path.basename(self.program.path)
        return name, bool(self.program.in_engine and status.program_name == self._sent_name)

    def _sync_engine_program(self, status) -> None:
        if not self.program.in_engine or status.state in RUNNING or not status.program_name:
            return
        if status.program_name != self._sent_name:
            self.program.in_engine = False
            self.say(f"the engine holds {status.program_name!r} now, not {self._sent_name!r}: sending it again")
            self._send_program()
            self.refresh_bindings()

    def on_screen_resume(self) -> None:
        if not self._from_calibrate:
            return
        self._from_calibrate = False
        # a wizard sets its own jog speed and loads its own program: neither may outlive it
        self.link.send("set_jog_feed", feed=self.jog.speed_per_min)
        if self.program.phase == "verified":
            self.program.in_engine = False
            self._send_program()
        self._update_jog_text()
        self.refresh_bindings()

    # --- work offsets: restored at start, saved on change, the program re-verified ---

    def _restore_offset(self, status) -> None:
        if not self._offset_pending or status.state not in (TaskState.OFF, TaskState.IDLE):
            return
        self._offset_pending = False
        stored = self.session.work_offset
        for i, axis in enumerate("xyz"):
            self.link.send("touch_off", axis=axis, value=status.machine_pos[i] - stored[i])
        self.say("work offsets restored: " + " ".join(f"{a.upper()}{v:+.4f}" for a, v in zip("xyz", stored)))

    def _reverify_on_offset_change(self, status) -> None:
        offset = tuple(status.work_offset)
        if self.persist and not self._offset_pending and not _same(offset, self.session.work_offset):
            self.session.work_offset = offset
            self._save_session()
        if status.state in RUNNING or self.program.phase not in ("verified", "refused"):
            return
        if self._verified_offset is not None and not _same(offset, self._verified_offset):
            self.say("work offset changed: verifying the program again")
            self.load_program(self.program.path)

    def _remember(self, path: str) -> None:
        if self.persist and path:
            self.session.remember(path)
            self._save_session()

    def _save_session(self) -> None:
        problem = save_state(self.profile.name, self.session)
        if problem:
            self.say(problem, "warning")

    # --- M6: the program waits at the tool change ---

    def show_tool_change(self, event) -> None:
        from console.ui.screens.tool_change import ToolChangeScreen
        tool, comment = event.data.get("tool"), event.data.get("comment", "")
        self.say(f"tool change: T{tool} {comment}".rstrip() + " - R or S continues", "warning")

        def done(go: bool | None) -> None:
            if go:
                self.link.send("resume")
        self.app.push_screen(ToolChangeScreen(tool, comment, event.data.get("line", 0)), done)

    # --- prediction: the program on the simulated mill, in a child process ---

    def start_prediction(self) -> None:
        self.stop_prediction()
        from console.ui.prediction import PredictionJob
        status = self.link.snapshot.status
        self.prediction = PredictionJob(self.profile, self.program.report.program.blocks, status.machine_pos,
                                        self.dialect)
        self.query_one(VerifyReport).predicting()
        self._predict(self.prediction, self.program.path)

    def stop_prediction(self) -> None:
        job, self.prediction = self.prediction, None
        if job is not None:
            job.cancel()

    @work(thread=True, group="predict")
    def _predict(self, job, path: str) -> None:
        self.post_message(Predicted(path, job.run()))

    def on_predicted(self, message: Predicted) -> None:
        pred = message.prediction
        if message.path != self.program.path or pred is None:
            return      # superseded by a newer load, or cancelled
        self.query_one(VerifyReport).show_prediction(pred, self.profile.unit_name)
        if pred.failure:
            self.say(f"prediction failed: {pred.failure}", "warning")
            return
        self.query_one("#preview").set_prediction(pred)
        over = pred.lines_over
        self.say(f"prediction: max contour error {pred.max_error:.4f} {self.profile.unit_name}"
                 + (f"; {len(over)} line(s) over {pred.tolerance:g}: {', '.join(map(str, over[:8]))}"
                    if over else f", within {pred.tolerance:g}"), "warning" if over else "information")

"""Main-screen actions: jog, home, run/step/pause/resume/stop, overrides, views; check_action gates them."""

from __future__ import annotations

from console.engine.api import TaskState
from console.ui.jog_settings import CONTINUOUS, override_down, override_up
from console.ui.keys import ACTION_RULES
from console.ui.rules import refusal


class MainActions:
    """Mixed into MainScreen: every action goes out through self.link.send (queued, non-blocking)."""

    # --- gating ---

    def refusal_for(self, action: str) -> str | None:
        rule = ACTION_RULES.get(action)
        if rule is None:
            return None
        return refusal(rule, self.link.snapshot.status, self.program)

    def check_action(self, action: str, parameters) -> bool | None:
        if action in ("pause", "resume", "reset_fault"):
            return False if self.refusal_for(action) else True   # hide: not applicable now
        return None if self.refusal_for(action) else True        # dim: forbidden now, reason on press

    @property
    def status(self):
        return self.link.snapshot.status

    # --- jog ---

    def action_jog(self, axis: str, direction: int) -> None:
        step = self.jog.increment
        if step == CONTINUOUS:
            # every key repeat renews the engine's keep-alive; the engine stops the axis when they stop
            self.link.send("jog", axis=axis, direction=direction, rapid=False)
        else:
            self.link.send("jog_increment", axis=axis, step=direction * step)

    def action_jog_rapid(self, axis: str, direction: int) -> None:
        self.link.send("jog", axis=axis, direction=direction, rapid=True)

    def action_cycle_increment(self) -> None:
        self.jog.cycle_increment()
        self._update_jog_text()

    def action_continuous(self) -> None:
        self.jog.set_continuous()
        self._update_jog_text()

    def action_jog_faster(self) -> None:
        self.link.send("set_jog_feed", feed=self.jog.faster())
        self._update_jog_text()

    def action_jog_slower(self) -> None:
        self.link.send("set_jog_feed", feed=self.jog.slower())
        self._update_jog_text()

    def action_select_axis(self, axis: str) -> None:
        self.jog.axis = axis
        self._update_jog_text()

    def _update_jog_text(self) -> None:
        dro = self.query_one("#dro")
        unhomed = f" (unhomed \u2264{self.profile.jog_unhomed_feed:g})" if not all(self.status.homed) else ""
        unit = self.profile.unit_name
        dro.jog_text = (f"[{self.jog.axis.upper()}] jog {self.jog.increment_label(unit)}"
                        f" @{self.jog.speed_per_min:g} {unit}/min{unhomed}")
        dro.modal_text = self.modal_line()
        dro.refresh_text()

    def modal_line(self) -> str:
        """The running program's codes at its line while it runs; the MDI session's otherwise."""
        from console.ui.modal_text import modal_codes
        status = self.status
        timeline = self.program.modal
        if status.state == TaskState.AUTO and timeline is not None and status.line:
            return timeline.at(status.line)
        session = self.mdi_session
        return modal_codes(getattr(getattr(session, "interp", None), "state", None), self.profile)

    @property
    def mdi_dialect(self) -> str:
        """Typed lines are read as LinuxCNC reads them (decimal points), whatever the programs' dialect."""
        return "ngc"

    # --- homing ---

    def action_home_all(self) -> None:
        self.say(f"homing all axes in order {' '.join(a.upper() for a in self.profile.homing_order)}")
        self.link.send("home", axis=None)

    def action_home_selected(self) -> None:
        self.say(f"homing {self.jog.axis.upper()}")
        self.link.send("home", axis=self.jog.axis)

    # --- program ---

    def action_run(self) -> None:
        if self.status.state == TaskState.AUTO:
            # R is cycle start: the program runs on; T is the key for one block at a time
            if self.status.single_block:
                self.link.send("set_single_block", on=False)
            self.link.send("resume")
            return
        self.query_one("#preview").clear_backplot()
        self.link.send("run", from_line=0)

    def action_step(self) -> None:
        self.link.send("step")

    def action_pause(self) -> None:
        self.link.send("hold")

    def action_resume(self) -> None:
        self.link.send("resume")

    def action_stop(self) -> None:
        state = self.status.state
        if state in (TaskState.AUTO, TaskState.MDI, TaskState.HOMING):
            self.link.send("abort")
        self.link.send("jog_stop", axis=None)

    def action_reset_fault(self) -> None:
        self.link.send("reset")

    def action_feed_override(self, value: float) -> None:
        self.link.send("set_feed_override", value=float(value))

    def action_override_up(self) -> None:
        self.link.send("set_feed_override", value=override_up(self.status.feed_override))

    def action_override_down(self) -> None:
        self.link.send("set_feed_override", value=override_down(self.status.feed_override))

    def action_open_program(self) -> None:
        from console.ui.screens.open_file import OpenFileScreen

        def chosen(path: str | None) -> None:
            if path:
                self.load_program(path)
        start = self.program.path or self.app.start_dir
        self.app.push_screen(OpenFileScreen(start, self.session.recent), chosen)

    def action_predict(self) -> None:
        self.say("predicting: the program runs on the simulated mill in the background")
        self.start_prediction()

    def action_help(self) -> None:
        from console.ui.screens.help import HelpScreen
        self.app.push_screen(HelpScreen(self.app.all_bindings()))

    def action_reload_program(self) -> None:
        self.load_program(self.program.path)

    # --- dialogs ---

    def action_mdi(self) -> None:
        from console.ui.screens.mdi import MdiScreen
        self.app.push_screen(MdiScreen(self))

    def action_touch_off(self) -> None:
        from console.ui.screens.touch_off import TouchOffScreen

        def chosen(value: float | None) -> None:
            if value is not None:
                self.link.send("touch_off", axis=self.jog.axis, value=value)
                self.mdi_session = None  # MDI restarts from the new offset
                self.say(f"touch off {self.jog.axis.upper()} = {value:g}")  # a loaded program is verified again
        self.app.push_screen(TouchOffScreen(self.jog.axis, self.profile.unit_name), chosen)

    def action_calibrate(self) -> None:
        try:
            from console.ui.calibrate import CalibrateScreen
        except Exception as exc:  # not built yet, or broken: say so, never crash
            self.say(f"calibration not available: {type(exc).__name__}: {exc}", "warning")
            return
        self._from_calibrate = True     # on return: the jog speed and the part program go back to the engine
        self.app.push_screen(CalibrateScreen(self.link.shared_client(), self.profile))

    # --- views ---

    def action_cycle_view(self) -> None:
        self.say(f"preview view {self.query_one('#preview').cycle_view()}")

    def action_toggle_coords(self) -> None:
        dro = self.query_one("#dro")
        dro.work_first = not dro.work_first
        dro.refresh_text()

    def action_toggle_commanded(self) -> None:
        dro = self.query_one("#dro")
        dro.commanded = not dro.commanded
        dro.refresh_text()

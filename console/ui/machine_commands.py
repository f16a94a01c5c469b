"""What the machine keys send to the engine: jog, home, cycle start, step, hold, resume, stop, resets, overrides.

No Textual. The main screen's actions call these after rules.py allowed the
key; every command goes out through link.send (queued, never blocking the UI).
"""

from __future__ import annotations

from console.engine.api import TaskState
from console.ui.jog_settings import CONTINUOUS, JogSettings, override_down, override_up


class MachineCommands:
    def __init__(self, link, profile, jog: JogSettings, say):
        self.link = link
        self.profile = profile
        self.jog = jog
        self.say = say

    @property
    def status(self):
        return self.link.snapshot.status

    # --- jog ---
    def jog_axis(self, axis: str, direction: int) -> None:
        step = self.jog.increment
        if step == CONTINUOUS:
            # every key repeat renews the engine's keep-alive; the engine stops the axis when they stop
            self.link.send("jog", axis=axis, direction=direction, rapid=False)
        else:
            self.link.send("jog_increment", axis=axis, step=direction * step)

    def jog_rapid(self, axis: str, direction: int) -> None:
        self.link.send("jog", axis=axis, direction=direction, rapid=True)

    def jog_speed(self, faster: bool) -> None:
        self.link.send("set_jog_feed", feed=self.jog.faster() if faster else self.jog.slower())

    def touch_off(self, value: float) -> None:
        self.link.send("touch_off", axis=self.jog.axis, value=value)
        self.say(f"touch off {self.jog.axis.upper()} = {value:g}")   # a loaded program is verified again

    # --- homing ---
    def home_all(self) -> None:
        self.say(f"homing all axes in order {' '.join(a.upper() for a in self.profile.homing_order)}")
        self.link.send("home", axis=None)

    def home_selected(self) -> None:
        self.say(f"homing {self.jog.axis.upper()}")
        self.link.send("home", axis=self.jog.axis)

    # --- program ---
    def run(self) -> bool:
        """Cycle start; True when a new run begins (False: a held or stopped program goes on)."""
        if self.status.state == TaskState.AUTO:
            # R runs on, as cycle start does; T is the key for one block at a time
            if self.status.single_block:
                self.link.send("set_single_block", on=False)
            self.link.send("resume")
            return False
        self.link.send("run", from_line=0)
        return True

    def step(self) -> None:
        self.link.send("step")

    def hold(self) -> None:
        self.link.send("hold")

    def resume(self) -> None:
        self.link.send("resume")

    def stop(self) -> None:
        if self.status.state in (TaskState.AUTO, TaskState.MDI, TaskState.HOMING):
            self.link.send("abort")
        self.link.send("jog_stop", axis=None)

    def reset_fault(self) -> None:
        self.link.send("reset")

    # --- feed override ---
    def feed_override(self, value: float) -> None:
        self.link.send("set_feed_override", value=float(value))

    def override_step(self, up: bool) -> None:
        current = self.status.feed_override
        self.feed_override(override_up(current) if up else override_down(current))

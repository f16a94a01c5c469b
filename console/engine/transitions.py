"""The engine's task-state transitions: state changes, the fault and E-stop latches, amps off, homing's re-seat."""

from __future__ import annotations

import numpy as np

from console.engine.api import AutoState, TaskState
from console.profile import AXES

ZERO3 = (0.0, 0.0, 0.0)
ZERO_DAC = (0, 0, 0)


class Transitions:
    """Mixed into cycle.Engine: what changes the task state, from a command, a source or the cycle."""

    def set_state(self, state: TaskState, auto_state: AutoState = AutoState.NONE) -> None:
        if state != self.state or auto_state != self.auto_state:
            self.state = state
            self.auto_state = auto_state
            self.touch_text()

    def keep_takeup(self) -> None:
        """A program or MDI left the motor ahead of the path by its backlash takeup: it stays there."""
        ref, path = self.ref, self.path_ref
        self.comp[:] = (ref[0] - path[0], ref[1] - path[1], ref[2] - path[2])
        for i in range(3):
            self.mech_dir[i] = -1 if self.comp[i] < -0.5 * self.profile.axes[AXES[i]].backlash else 1

    def drop_amps(self) -> None:
        if self.source is not None and self.source.name in ("program", "mdi"):
            self.keep_takeup()               # else the DRO jumps by the takeup when amps go off mid-run
        self.enabled = False
        self.source = None
        self.vel[:] = ZERO3
        self.acc[:] = ZERO3
        self.dac[:] = ZERO_DAC
        self.spindle_rpm, self.spindle_dir = 0.0, 0   # the spindle's relay drops with the amps: show it off

    def enter_fault(self, reason: str) -> None:
        if self.state in (TaskState.FAULT, TaskState.ESTOP):
            return      # E-stop is the stronger latch: the fault shows again once it is reset
        self.drop_amps()
        self.fault = reason
        self.set_state(TaskState.FAULT)
        self.emit("fault", reason, sample=self.sample)

    def enter_estop(self, reason: str) -> None:
        self.drop_amps()
        if self.state != TaskState.ESTOP:
            self.fault = reason
            self.set_state(TaskState.ESTOP)
            self.emit("fault", reason, sample=self.sample)

    def _lost_card(self, reason: str) -> None:
        self.homed = [False, False, False]   # counts may have been missed: homing is no longer valid
        self.enter_fault(f"card lost: {reason}")
        try:
            self.card.write([0, 0, 0], False)
        except Exception:
            pass

    def rehome_axis(self, axis: int, counts: int) -> None:
        """Homing: from this sample on, this axis's current raw counter means `counts`."""
        raw = self.raw
        old = self.unwrap[axis].counts
        self.unwrap[axis].reset(raw[axis], counts)
        self.counts[axis] = int(counts)      # this sample's CLU already sees the new count
        all_counts = np.array([u.counts for u in self.unwrap], dtype=float)
        self.clu.reset(raw, all_counts)
        delta = (counts - old) * self._upc[axis]
        self.actual[axis] += delta
        self.actual_prev[axis] += delta
        self.ref[axis] += delta              # no jump in following error
        self.servo_ref[axis] += delta
        self.path_ref[axis] += delta
        # The index defines where the motor is; a takeup an earlier program left (comp) is not
        # carried into the new coordinates, as on the first homing (else the DRO reads the backlash).
        self.comp[axis] = 0.0
        self.pitch.shift(axis, delta)
        if self.source is not None and hasattr(self.source, "shift"):
            self.source.shift(axis, delta)

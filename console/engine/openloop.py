"""Open-loop source for calibration: a fixed DAC value on one axis for a time, the other axes held."""

from __future__ import annotations


class OpenLoopSource:
    """The axis's reference follows its actual position (no loop error), its DAC is set by the cycle."""

    name = "open_loop"

    def __init__(self, eng, axis: int, dac_counts: int, duration_s: float):
        self.axis = axis
        self.dac_counts = dac_counts
        self.until_s = eng.time_s + duration_s
        eng.emit("message", f"open loop: {'xyz'[axis]} DAC {dac_counts} for {duration_s:g} s",
                 axis="xyz"[axis], dac_counts=dac_counts, duration_s=duration_s)

    def tick(self, eng) -> bool:
        i = self.axis
        eng.ref[i] = eng.actual[i]
        eng.vel[:] = 0.0
        eng.acc[:] = 0.0
        return eng.time_s < self.until_s

    def stop(self) -> None:
        self.until_s = 0.0

    def shift(self, axis: int, delta: float) -> None:
        pass

    def finished(self, eng) -> None:
        eng.ref[self.axis] = eng.actual[self.axis]     # hold where the step left the axis
        eng.emit("message", "open loop done", axis="xyz"[self.axis])

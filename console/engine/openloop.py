"""Open-loop source for calibration: a fixed DAC value on one axis for a time, a coast to rest, the other axes held."""

from __future__ import annotations

REST_WINDOW_S = 0.05      # at rest: the axis moved at most REST_COUNTS over this long
REST_COUNTS = 1.0
COAST_TIMEOUT_S = 10.0    # a drive still moving this long after the step is a fault


class OpenLoopSource:
    """The axis's reference follows its actual position (no loop error), its DAC is set by the cycle.

    Phases: "step" (the DAC value for the duration), then "coast" (DAC 0, amps
    on) until the axis is at rest, so the loop never closes on a moving axis
    (a drive that cannot brake inside MIN_FERROR would trip a following-error
    fault). At rest the reference is re-seated at the actual position.
    """

    name = "open_loop"

    def __init__(self, eng, axis: int, dac_counts: int, duration_s: float):
        self.axis = axis
        self.dac_counts = dac_counts
        self.until_s = eng.time_s + duration_s
        self.phase = "step"
        self.window = max(2, int(round(REST_WINDOW_S / eng.period_s)))
        self.rest_tol = REST_COUNTS * eng.upc[axis] * (1.0 + 1e-9)
        self.history: list[float] = []
        self.coast_until_s = 0.0
        self.failed = ""
        eng.emit("message", f"open loop: {'xyz'[axis]} DAC {dac_counts} for {duration_s:g} s",
                 axis="xyz"[axis], dac_counts=dac_counts, duration_s=duration_s)

    def _hold_at_actual(self, eng) -> None:
        i = self.axis
        eng.ref[i] = eng.actual[i] - eng.pitch.trim[i]   # the servo reference (ref + trim) is the axis itself
        eng.vel[:] = (0.0, 0.0, 0.0)
        eng.acc[:] = (0.0, 0.0, 0.0)

    def tick(self, eng) -> bool:
        self._hold_at_actual(eng)
        if self.phase == "step":
            if eng.time_s < self.until_s:
                return True
            self.phase = "coast"
            self.dac_counts = 0
            self.coast_until_s = eng.time_s + COAST_TIMEOUT_S
        return self._coasting(eng)

    def _coasting(self, eng) -> bool:
        hist = self.history
        hist.append(float(eng.actual[self.axis]))
        if len(hist) > self.window + 1:
            del hist[0]
        if len(hist) > self.window and max(hist) - min(hist) <= self.rest_tol:
            return False
        if eng.time_s >= self.coast_until_s:
            speed = abs(hist[-1] - hist[0]) / (eng.period_s * max(1, len(hist) - 1)) * 60.0
            self.failed = (f"open loop: {'xyz'[self.axis]} still moving {COAST_TIMEOUT_S:g} s after the step "
                           f"({speed:.4g} units/min): drive not at rest")
            return False
        return True

    def stop(self) -> None:
        """An abort ends the step at once; the axis still coasts to rest before the loop closes."""
        self.until_s = 0.0

    def shift(self, axis: int, delta: float) -> None:
        pass

    def finished(self, eng) -> None:
        if self.failed:
            eng.enter_fault(self.failed)
            return
        self._hold_at_actual(eng)                          # hold where the axis came to rest
        eng.emit("message", "open loop done", axis="xyz"[self.axis])

"""Fault checks of one sample: card link, limit switches, following error (LinuxCNC FERROR/MIN_FERROR), overruns."""

from __future__ import annotations

from console.profile import AXES


def axis_max_feed(profile, axis) -> float:
    """units/min; an axis max_feed of 0 means the machine's."""
    return axis.max_feed or profile.max_feed


class FaultMonitor:
    """Returns the reason of the first fault found in a sample ("" when none); the engine latches it."""

    def __init__(self, profile):
        self.ferror = profile.ferror
        self.min_ferror = profile.min_ferror
        self.max_vel_per_s = [axis_max_feed(profile, a) / 60.0 for a in profile.axes.values()]
        self.max_overruns = profile.max_overruns
        self.max_late_s = profile.max_lateness_periods * profile.period_s
        self.overruns_in_row = 0
        self.overruns_total = 0
        self.limits_before = [[False, False] for _ in range(3)]
        self.any_before = False

    def ferror_limit(self, axis: int, vel_per_s: float) -> float:
        """LinuxCNC: FERROR scaled by speed / max speed, never below MIN_FERROR (units)."""
        scaled = self.ferror * abs(vel_per_s) / self.max_vel_per_s[axis]
        return scaled if scaled > self.min_ferror else self.min_ferror

    def check_card(self, reading, error: str) -> str:
        if error:
            return f"card lost: {error}"
        if not reading.status.ok:
            return f"card lost: {reading.status.reason or 'card reports a fault'}"
        return ""

    def check_limits(self, reading, vel) -> str:
        """A limit trips when it becomes active, or while the axis is driven further into it.

        So after a reset the operator can jog off a switch that is still made.
        """
        lows, highs = reading.limit_min, reading.limit_max
        if not (lows[0] or lows[1] or lows[2] or highs[0] or highs[1] or highs[2]):
            if self.any_before:
                self.limits_before = [[False, False] for _ in range(3)]
                self.any_before = False
            return ""
        self.any_before = True
        for i in range(3):
            lo, hi = lows[i], highs[i]
            was_lo, was_hi = self.limits_before[i]
            self.limits_before[i] = [lo, hi]
            if lo and (not was_lo or vel[i] < 0.0):
                return f"limit switch {AXES[i]}- tripped"
            if hi and (not was_hi or vel[i] > 0.0):
                return f"limit switch {AXES[i]}+ tripped"
        return ""

    def check_ferror(self, ferr, vel, skip_axis: int = -1) -> str:
        min_ferror = self.min_ferror
        for i in range(3):
            e = ferr[i]
            if -min_ferror <= e <= min_ferror or i == skip_axis:
                continue                       # under MIN_FERROR: fine at any speed
            limit = self.ferror_limit(i, vel[i])
            if abs(e) > limit:
                return (f"following error {AXES[i]}: {abs(ferr[i]):.5f} over the limit {limit:.5f} "
                        f"at {abs(vel[i]) * 60.0:.2f}/min")
        return ""

    def check_overrun(self, overrun: bool, late_s: float = 0.0) -> str:
        """K overruns in a row, or one sample that started too late (the loop was blind that long).

        On time, with none in a row, it changes nothing and finds nothing: the cycle asks only otherwise.
        """
        self.overruns_in_row = self.overruns_in_row + 1 if overrun else 0
        self.overruns_total += overrun
        if self.overruns_in_row >= self.max_overruns:
            return f"loop overruns: {self.overruns_in_row} samples in a row missed their deadline"
        if late_s > self.max_late_s:
            return (f"loop lateness: a sample started {late_s * 1e3:.1f} ms after its deadline "
                    f"(limit {self.max_late_s * 1e3:.1f} ms, safety.max_lateness_periods)")
        return ""

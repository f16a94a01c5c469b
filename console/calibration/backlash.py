"""Backlash wizard (§3.4.3): approach in one direction, reverse slowly, count counts until the table moves."""

from __future__ import annotations

from typing import Any, Iterator

from console.calibration.backlash_stats import BacklashStats, backlash_stats, lost_motion
from console.calibration.machine import (axis_index, command, move_by, power_on, settle, table_reading)
from console.calibration.wizard import Step, Wizard, WizardError

SENSE_UNITS_INCH = 0.0001     # the table "moved" once the sensor reads this far off (a dial division)


class BacklashWizard(Wizard):
    """Measure one axis's backlash N times, propose the mean, check the residual with compensation on.

    auto=True watches the table-side sensor (linear encoder or the simulated
    dial gauge); auto=False leaves it to the operator, who calls mark() when
    the dial gauge needle moves. Either way the table's own travel at the
    moment of detection is taken off, so a late mark costs no accuracy.
    """

    name = "backlash"

    def __init__(self, client, profile, axis: str, *, repeats: int = 5, auto: bool = True, **kw):
        self.axis = axis
        self.i = axis_index(axis)
        self.repeats = repeats
        self.auto = auto
        self.unit = 25.4 if profile.units == "mm" else 1.0
        ax = profile.axes[axis]
        self.blu = ax.units_per_count
        # Reverse far enough to be sure of crossing the gap, slowly enough to see it.
        self.reverse = max(3.0 * ax.backlash, 0.02 * self.unit)
        self.approach = self.reverse
        self.slow_feed = 1.0 * self.unit                  # units/min
        self.move_feed = min(profile.jog_unhomed_feed, profile.jog_feed)
        self.threshold = SENSE_UNITS_INCH * self.unit
        self.samples: list[float] = []
        self.residuals: list[float] = []
        self.stats: BacklashStats | None = None
        self.gauge = 0.0              # the live dial-gauge reading relative to the reversal (for the UI)
        self._marked = False
        super().__init__(client, profile, **kw)

    def build_steps(self) -> list[Step]:
        a = self.axis.upper()
        u = self.profile.unit_name
        return [
            Step("Measure backlash",
                 f"{a} moves +{self.approach:.4f} {u} to take up the gap, then back -{self.reverse:.4f} {u} "
                 f"slowly at {self.slow_feed:g} {u}/min, {self.repeats} times"
                 + ("" if self.auto else "; press M when the dial gauge needle moves"),
                 self._measure),
            Step("Check with compensation on",
                 f"{a} is compensated with the proposed backlash and approaches one point from both sides, "
                 f"{self.repeats} times (moves of {self.approach:.4f} {u})",
                 self._residual),
        ]

    def mark(self) -> None:
        """The operator saw the dial gauge needle move."""
        self._marked = True

    # --- steps ---
    def _measure(self) -> Iterator[float]:
        yield from power_on(self.client)
        self._set_comp(False, self.profile.axes[self.axis].backlash)
        for n in range(self.repeats):
            yield from move_by(self.client, self.axis, self.approach, self.move_feed)
            value = yield from self._one_reversal()
            self.samples.append(value)
            self.note(f"reversal {n + 1}: {value:.5f}")
            yield from move_by(self.client, self.axis, self.reverse, self.move_feed)
        self.stats = backlash_stats(self.samples, self.blu)

    def _one_reversal(self) -> Iterator[float]:
        status = self.client.status()
        m0, t0 = status.machine_pos[self.i], table_reading(status, self.axis)
        self._marked = False
        command(self.client, "set_jog_feed", feed=self.slow_feed)
        command(self.client, "jog_increment", axis=self.axis, step=-self.reverse)
        period = self.profile.period_s
        limit_s = self.reverse / (self.slow_feed / 60.0) + 5.0
        waited = 0.0
        while waited < limit_s:
            yield period if self.auto else max(period, 0.02)
            waited += period
            status = self.client.status()
            if status.fault:
                raise WizardError(f"fault while reversing: {status.fault}")
            m, t = status.machine_pos[self.i], table_reading(status, self.axis)
            self.gauge = t - t0
            if (abs(t - t0) >= self.threshold) if self.auto else self._marked:
                command(self.client, "jog_stop", axis=self.axis)
                yield from settle(self.client, 0.2)
                return lost_motion(m0 - m, t0 - t)
        raise WizardError(f"the table did not move within {self.reverse:.4f} of reversal")

    def _residual(self) -> Iterator[float]:
        if self.stats is None:
            raise WizardError("measure first")
        self._set_comp(True, self.stats.proposal)
        d, f = self.approach, self.move_feed
        for _ in range(self.repeats):
            yield from move_by(self.client, self.axis, -d, f)
            yield from move_by(self.client, self.axis, d, f)       # arrive moving +
            up = table_reading(self.client.status(), self.axis)
            yield from move_by(self.client, self.axis, d, f)
            yield from move_by(self.client, self.axis, -d, f)      # arrive moving -
            down = table_reading(self.client.status(), self.axis)
            self.residuals.append(abs(up - down))
        self.note(f"residual lost motion {max(self.residuals):.5f}")

    def _set_comp(self, enabled: bool, backlash: float) -> None:
        """Runtime backlash settings for a step; cancel puts the profile's back."""
        command(self.client, "set_axis", axis=self.axis, backlash=backlash)
        command(self.client, "set_backlash_comp", enabled=enabled)
        original = self.profile.axes[self.axis].backlash
        comp_on = self.profile.backlash_mode != "none"
        self.on_cancel(lambda: (self.client.command("set_axis", axis=self.axis, backlash=original),
                                self.client.command("set_backlash_comp", enabled=comp_on)))

    # --- results ---
    def updates(self) -> dict[str, Any]:
        return {f"axes.{self.axis}.backlash": self.stats.proposal} if self.stats else {}

    def result(self) -> dict[str, Any]:
        s = self.stats
        return {
            "axis": self.axis,
            "backlash": round(s.proposal, 6) if s else None,
            "spread": round(s.spread, 6) if s else None,
            "samples": s.samples if s else 0,
            "residual": round(max(self.residuals), 6) if self.residuals else None,
        }

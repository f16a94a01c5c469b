"""Encoder check: a small open-loop push on each axis; direction and counts per unit against the table sensor.

Runs first when commissioning: a drive or encoder wired the wrong way round
turns the position loop into positive feedback, so the check drives each axis
open loop (no loop to run away) and refuses to go on when the counts go the
wrong way, switching the machine off.
"""

from __future__ import annotations

from typing import Any, Iterator

import numpy as np

from console.calibration.machine import at_rest, axis_index, command, power_on, settle, wait_until
from console.calibration.wizard import Step, Wizard, WizardError
from console.profile import AXES

PUSH_DAC_FRACTION = 24 / 127     # about 1.9 V on a +-10 V DAC: a few in/min
PUSH_S = 0.5
PUSHES = 3                       # the first may only take up the backlash
TOLERANCE_PCT = 2.0              # counts per unit this far off the profile's: wrong ppr, gear or pitch
MIN_MOVING = 20                  # samples with the table moving needed for the counts-per-unit slope


class EncoderCheckWizard(Wizard):
    """Per axis: + pushes until the table has moved; sign of counts and table; counts per unit."""

    name = "encoder"

    def __init__(self, client, profile, axes: tuple[str, ...] = AXES, *, tolerance_pct: float = TOLERANCE_PCT,
                 **kw):
        self.axes = axes
        self.tolerance_pct = tolerance_pct
        self.dac = max(1, round(PUSH_DAC_FRACTION * profile.dac_max_counts))
        self.checks: dict[str, dict[str, Any]] = {}
        super().__init__(client, profile, **kw)

    def build_steps(self) -> list[Step]:
        volts = self.dac * self.profile.kdac_v_per_count
        names = ", ".join(a.upper() for a in self.axes)
        return [Step("Check encoder direction and counts per unit",
                     f"each of {names} runs open loop in +: up to {PUSHES} pushes of {volts:.2f} V for {PUSH_S:g} s "
                     f"(about {self._push_travel():.3f} {self.profile.unit_name} each at the profile's drive gain); "
                     "the loop is not closed on an axis until its direction is known", self._check_all)]

    def _push_travel(self) -> float:
        ax = self.profile.axes[self.axes[0]]
        km = ax.drive.rpm_at_full_scale / 60.0 * ax.pitch / ax.gear_ratio / self.profile.dac_full_scale_v
        return km * self.dac * self.profile.kdac_v_per_count * PUSH_S

    def _check_all(self) -> Iterator[float]:
        yield from power_on(self.client)
        for axis in self.axes:
            yield from self._check(axis)

    def _check(self, axis: str) -> Iterator[float]:
        i = axis_index(axis)
        ax = self.profile.axes[axis]
        for n in range(PUSHES):
            self.progress = f"{axis.upper()}: open-loop push {n + 1}"
            motor, table = yield from self._push(axis, i)
            counts = (motor[-1] - motor[0]) * ax.counts_per_unit
            moved = np.flatnonzero(np.abs(np.diff(table)) > 0) + 1
            if counts < 0 or (len(moved) and table[-1] < table[0]):
                yield from self._refuse(axis, counts, table[-1] - table[0])
            if len(moved) >= MIN_MOVING:
                break
        else:
            raise WizardError(f"{axis.upper()}: the table did not move with {PUSHES} pushes: "
                              "is the sensor on this axis, or the axis clamped?")
        start = moved[0] + 5                    # the table has caught up with the screw
        slope = float(np.polyfit(table[start:], motor[start:] * ax.counts_per_unit, 1)[0])
        error_pct = 100.0 * (slope - ax.counts_per_unit) / ax.counts_per_unit
        self.checks[axis] = {"direction_ok": True, "counts_per_unit": round(slope, 3),
                             "profile_counts_per_unit": round(ax.counts_per_unit, 3),
                             "error_pct": round(error_pct, 3)}
        self.note(f"{axis}: + drive counts up; {slope:.1f} counts per {self.profile.unit_name} "
                  f"(profile {ax.counts_per_unit:.1f}, {error_pct:+.2f}%)")
        if abs(error_pct) > self.tolerance_pct:
            raise WizardError(f"{axis.upper()}: the encoder counts {slope:.1f} per {self.profile.unit_name} where the "
                              f"profile says {ax.counts_per_unit:.1f} ({error_pct:+.1f}%): correct encoder.ppr, "
                              "encoder.quadrature, gear_ratio or pitch before going on")

    def _push(self, axis: str, i: int) -> Iterator[float]:
        """One open-loop push in +, recording encoder and table every sample until the axis rests."""
        motor, table = [], []
        command(self.client, "open_loop", axis=axis, dac_counts=self.dac, duration_s=PUSH_S)
        waited, period = 0.0, self.profile.period_s
        while True:
            status = self.client.status()
            if status.fault:
                raise WizardError(f"fault during the {axis} encoder check: {status.fault}")
            value = status.table_pos[i]
            if value is None:
                raise WizardError(f"the card has no table-side sensor on {axis}: "
                                  "the counts per unit cannot be checked")
            motor.append(status.machine_pos[i])
            table.append(float(value))
            if waited > PUSH_S and at_rest(status):
                break
            if waited > PUSH_S + 15.0:
                raise WizardError(f"{axis} did not come to rest after the push")
            yield period
            waited += period
        yield from settle(self.client, 0.1)
        return np.array(motor), np.array(table)

    def _refuse(self, axis: str, counts: float, table_travel: float) -> Iterator[float]:
        """Wrong direction: the machine goes off before any loop closes on this axis."""
        self.client.command("machine_off")
        yield from wait_until(self.client, lambda s: not s.enabled, 2.0, "switching the machine off")
        if table_travel < 0:
            why = "the table moved - for a + drive: the motor turns the wrong way (swap the motor leads)"
        else:
            why = "the encoder counted down while the table moved +: swap the encoder's A and B channels"
        self.checks[axis] = {"direction_ok": False, "counts": round(counts, 1), "table_travel": round(table_travel, 6)}
        raise WizardError(f"{axis.upper()} polarity wrong: {why}. The machine is off; nothing closed the loop")

    # --- results ---
    def updates(self) -> dict[str, Any]:
        return {}               # a check: nothing in the profile to change when it passes

    def result(self) -> dict[str, Any]:
        return dict(self.checks)

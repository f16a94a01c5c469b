"""Homing margin: home each axis and measure how far the index pulse is from the home switch's release.

The engine latches the first index pulse after the switch releases. When the
release falls close to an index mark, a little switch repeatability picks the
mark one motor revolution away and the machine's zero moves by a revolution.
The margin is the distance from the release to the nearer index mark; half a
revolution is ideal. Nothing in the profile fixes a poor margin: the switch
(or its dog) has to move, and the wizard says by how much and which way.
"""

from __future__ import annotations

import math
from typing import Any, Iterator

from console.calibration.machine import axis_index, command, power_on, wait_until
from console.calibration.wizard import Step, Wizard, WizardError

GOOD_MARGIN_REV = 0.25       # the engine warns below a quarter revolution (engine/homing.py)
HOMES = 2                    # twice: the second shows the reading repeats


class HomingMarginWizard(Wizard):
    """Home every axis (in the profile's order) HOMES times; release-to-index distance, margin, advice."""

    name = "homing"

    def __init__(self, client, profile, axes: tuple[str, ...] | None = None, **kw):
        self.axes = tuple(a for a in profile.homing_order if axes is None or a in axes)
        self.readings: dict[str, list[float]] = {a: [] for a in self.axes}
        self.card_name = ""
        super().__init__(client, profile, **kw)

    def build_steps(self) -> list[Step]:
        u = self.profile.unit_name
        speeds = ", ".join(f"{a.upper()} {self.profile.axes[a].homing.search_vel:+g} {u}/min" for a in self.axes)
        return [Step("Home each axis and measure the index margin",
                     f"{', '.join(a.upper() for a in self.axes)} home {HOMES} times each, one axis at a time, "
                     f"toward their switches ({speeds}), then go to their home positions", self._measure)]

    def rev_units(self, axis: str) -> float:
        ax = self.profile.axes[axis]
        return ax.units_per_count * ax.counts_per_motor_rev

    def _measure(self) -> Iterator[float]:
        yield from power_on(self.client)
        self.card_name = self.client.status().card
        self.client.events()                          # only the homing events of this step count
        for axis in self.axes:
            i = axis_index(axis)
            for n in range(HOMES):
                self.progress = f"homing {axis.upper()} ({n + 1} of {HOMES})"
                command(self.client, "home", axis=axis)
                yield from wait_until(self.client, lambda s: s.homed[i] and s.state != "HOMING", 600.0,
                                      f"homing {axis}")
                gap = self._homed_gap(axis)
                self.readings[axis].append(gap)
            self.note(f"{axis}: index {self.readings[axis][-1]:.5f} {self.profile.unit_name} after the switch "
                      f"released ({self.margin_rev(axis):.2f} rev margin)")

    def _homed_gap(self, axis: str) -> float:
        for event in self.client.events():
            if event.kind == "homed" and event.data.get("axis") == axis:
                return float(event.data["release_to_index"])
        raise WizardError(f"{axis} homed but the engine sent no release-to-index reading")

    # --- figures ---
    def fraction(self, axis: str) -> float:
        """Release-to-index distance as a fraction of a motor revolution (0..1)."""
        rev = self.rev_units(axis)
        return (self.readings[axis][-1] % rev) / rev

    def margin_rev(self, axis: str) -> float:
        f = self.fraction(axis)
        return min(f, 1.0 - f)

    def advice(self, axis: str) -> str:
        if self.margin_rev(axis) >= GOOD_MARGIN_REV:
            return "good: leave the switch where it is"
        shift = (0.5 - self.fraction(axis)) * self.rev_units(axis)
        search_sign = 1.0 if self.profile.axes[axis].homing.search_vel > 0 else -1.0
        toward = "toward" if shift * -search_sign > 0 else "away from"
        return (f"move the switch (or its dog) {abs(shift):.4f} {self.profile.unit_name} {toward} the end of "
                "travel it is at, to put the release half a revolution from the index")

    # --- results ---
    def updates(self) -> dict[str, Any]:
        return {}

    def result(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for axis in self.axes:
            values = self.readings[axis]
            if not values:
                continue
            entry = {"release_to_index": round(values[-1], 6), "rev": round(self.rev_units(axis), 6),
                     "margin_rev": round(self.margin_rev(axis), 3),
                     "repeat_spread": round(max(values) - min(values), 6),
                     "ok": self.margin_rev(axis) >= GOOD_MARGIN_REV, "advice": self.advice(axis)}
            truth = self._sim_gap(axis)
            if truth is not None:
                entry["sim_release_to_index"] = round(truth, 6)
            out[axis] = entry
        return out

    def _sim_gap(self, axis: str) -> float | None:
        """On the simulated card: where the index marks really are from the switch (motor side)."""
        sim = self.profile.sim.axes.get(axis) if self.profile.sim and self.card_name == "sim" else None
        if sim is None:
            return None
        rev = self.rev_units(axis)
        search_neg = self.profile.axes[axis].homing.search_vel < 0
        # backing off + the nut pushes the table (table = screw); backing off - it pulls (table = screw + gap)
        release = sim.home_switch if search_neg else sim.home_switch - sim.backlash
        k = 2.0 * math.pi / sim.pitch_error_period
        for _ in range(30):                # the motor position whose screw puts the table at the release
            release = (sim.home_switch if search_neg else sim.home_switch - sim.backlash) \
                - sim.pitch_error_amplitude * math.sin(k * release)
        return (math.ceil(release / rev) * rev - release) if search_neg else (release - math.floor(release / rev) * rev)

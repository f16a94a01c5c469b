"""Gain-matching wizard: measure each axis's velocity gain at constant speed, set gain factors, predict contours."""

from __future__ import annotations

from typing import Any, Iterator

from console.calibration.contour_model import predict_contours
from console.calibration.gain_match import constant_speed_gain, matching_factors, mismatch_pct
from console.calibration.machine import axis_index, command, home, move_by, power_on, units_per_inch
from console.calibration.wizard import Step, Wizard, WizardError
from console.profile import AXES


class GainsWizard(Wizard):
    """Match every axis's velocity-loop gain to the designed Kt*Kp within 0.5% (seed §5.2)."""

    name = "gains"

    def __init__(self, client, profile, axes: tuple[str, ...] = AXES, **kw):
        self.axes = axes
        self.per_inch = units_per_inch(profile)
        self.length = 1.0 * self.per_inch
        self.feed = profile.max_feed
        self.before: dict[str, float] = {}
        self.after: dict[str, float] = {}
        self.factors_before = {a: profile.axes[a].gain_factor for a in axes}
        self.factors: dict[str, float] = {}
        # One common target: the loop gain the profile was designed for (Kt*Kp at gain factor 1),
        # the smallest of the axes', so no axis is asked for more than it was designed for.
        self.target = min(profile.axis_model(a).kt_per_s * profile.axes[a].pid.kp for a in axes)
        self.contour: dict[str, Any] = {}
        super().__init__(client, profile, **kw)

    def build_steps(self) -> list[Step]:
        u = self.profile.unit_name
        names = ", ".join(a.upper() for a in self.axes)
        moves = (f"{names} home if not homed, then each moves {self.length:g} {u} and back at "
                 f"{self.feed:g} {u}/min, one axis at a time")
        return [Step("Measure velocity gains", moves, lambda: self._measure(self.before, self.factors_before)),
                Step("Apply gain factors and re-measure", moves + ", with the new gain factors", self._apply)]

    def _measure(self, out: dict[str, float], factors: dict[str, float]) -> Iterator[float]:
        yield from power_on(self.client)
        yield from home(self.client, tuple(a for a in self.profile.homing_order if a in self.axes))
        for axis in self.axes:
            ff1 = self.profile.axes[axis].pid.ff1
            if ff1:
                command(self.client, "set_axis", axis=axis, ff1=0.0)   # feedforward hides the loop gain
                self.on_cancel(lambda axis=axis, ff1=ff1: self.client.command("set_axis", axis=axis, ff1=ff1))
            samples = []
            self.progress = f"{axis.upper()}: {self.length:g} {self.profile.unit_name} and back at {self.feed:g}/min"
            for direction in self._directions(axis):
                samples.append((yield from self._one_move(axis, direction * self.length)))
            if ff1:
                command(self.client, "set_axis", axis=axis, ff1=ff1)
            out[axis] = sum(s.gain_per_s for s in samples) / len(samples)
            self.note(f"{axis}: velocity gain {out[axis]:.3f} 1/s (gain factor {factors[axis]:.4f})")

    def _directions(self, axis: str) -> tuple[int, int]:
        ax = self.profile.axes[axis]
        pos = self.client.status().machine_pos[axis_index(axis)]
        return (1, -1) if pos - ax.soft_min < ax.soft_max - pos else (-1, 1)

    def _one_move(self, axis: str, distance: float) -> Iterator[float]:
        yield from move_by(self.client, axis, distance, self.feed, settle_s=0.1)
        seconds = abs(distance) / (self.feed / 60.0) + 1.5
        rows = self.client.trace(seconds)
        i = axis_index(axis)
        try:
            return constant_speed_gain(rows["t"], rows["ref"][:, i], rows["ferr"][:, i], self.target)
        except ValueError as exc:
            raise WizardError(f"{axis}: {exc}") from None

    def _apply(self) -> Iterator[float]:
        if not self.before:
            raise WizardError("measure first")
        self.factors = {a: round(f, 5) for a, f in
                         matching_factors(self.before, self.factors_before, self.target).items()}
        for a in self.axes:
            command(self.client, "set_axis", axis=a, gain_factor=self.factors[a])
            self.on_cancel(lambda a=a: self.client.command("set_axis", axis=a, gain_factor=self.factors_before[a]))
        yield from self._measure(self.after, self.factors)
        self._predict_contours()

    def _predict_contours(self) -> None:
        if not {"x", "y"} <= set(self.axes):
            return
        p = self.profile
        kt_true = {a: self.before[a] / (p.axes[a].pid.kp * self.factors_before[a]) for a in self.axes}
        for label, factors in (("before", self.factors_before), ("after", self.factors)):
            errors = predict_contours(p, kt_true, factors, self.feed, 2.0 * self.per_inch)
            self.contour[label] = {k: round(v, 7) for k, v in errors.items()}

    # --- results ---
    def updates(self) -> dict[str, Any]:
        return {f"axes.{a}.gain_factor": f for a, f in self.factors.items()}

    def result(self) -> dict[str, Any]:
        return {
            "feed_per_min": self.feed,
            "target_gain_per_s": round(self.target, 4),
            "gain_before_per_s": {a: round(g, 4) for a, g in self.before.items()},
            "gain_after_per_s": {a: round(g, 4) for a, g in self.after.items()},
            "mismatch_before_pct": round(mismatch_pct(self.before), 4) if self.before else None,
            "mismatch_after_pct": round(mismatch_pct(self.after), 4) if self.after else None,
            "gain_factor": self.factors,
            "contour_error": self.contour,
        }

"""PID design wizard (§2.3.4, §2.5.2): model from Km and tau_m, Bode, gains, predicted vs measured step."""

from __future__ import annotations

import math
from typing import Any, Iterator

import numpy as np

from console.calibration.machine import axis_index, move_by, power_on, units_per_inch
from console.calibration.pid_design import PidDesign, design_pid, predict_response
from console.calibration.textplot import plot_lines
from console.calibration.wizard import Step, Wizard, WizardError
from console.profile import AXES

STEP_INCH = 0.005        # a short move at full feed is nearly a position step


class PidWizard(Wizard):
    """Design from the profile's drive figures (or measured ones), then try a step on the machine."""

    name = "pid"

    def __init__(self, client, profile, axes: tuple[str, ...] = AXES, *, ff1: bool = False,
                 drive: dict[str, tuple[float, float]] | None = None, measure: bool = True,
                 measure_drive: bool = True, **kw):
        self.axes = axes
        self.use_ff1 = ff1
        self.drive = drive or {}        # axis -> (km_rad_per_s_per_v, tau_s) from a tau run
        self.measure = measure
        # No drive figures given: measure them first (open-loop steps), never design from the datasheet's.
        self.tau = None
        if not self.drive and measure_drive:
            from console.calibration.tau import TauWizard
            self.tau = TauWizard(client, profile, axes, save=False)
        self.designs: dict[str, PidDesign] = {}
        self.steps_seen: dict[str, dict[str, np.ndarray]] = {}
        self.per_inch = units_per_inch(profile)
        super().__init__(client, profile, **kw)

    def build_steps(self) -> list[Step]:
        steps = list(self.tau.steps) if self.tau is not None else []
        steps.append(Step("Design the gains", "", self._design))
        if self.measure:
            u = self.profile.unit_name
            steps.append(Step("Measure a step on the machine",
                              f"each of {', '.join(a.upper() for a in self.axes)} moves "
                              f"{STEP_INCH * self.per_inch:g} {u} and back at {self.profile.max_feed:g} {u}/min",
                              self._measure))
        return steps

    def _model_of(self, axis: str) -> tuple[float, float]:
        if axis in self.drive:
            return self.drive[axis]
        m = self.profile.axis_model(axis)
        return m.km_rad_per_s_per_v, m.tau_s

    def _design(self) -> Iterator[float]:
        if self.tau is not None:
            self.drive = {a: (f.km_rad_per_s_per_v, f.tau_s) for a, f in self.tau.fits.items()}
        for axis in self.axes:
            km, tau = self._model_of(axis)
            m = self.profile.axis_model(axis)
            self.designs[axis] = design_pid(km, tau, m.kdac_v_per_count, m.ke_counts_per_rad,
                                            current_kp=self.profile.axes[axis].pid.kp)
        return
        yield 0.0

    def _measure(self) -> Iterator[float]:
        yield from power_on(self.client)
        p = self.profile
        for axis in self.axes:
            i = axis_index(axis)
            d = self.designs[axis]
            ax = p.axes[axis]
            step = STEP_INCH * self.per_inch
            yield from move_by(self.client, axis, step, p.max_feed, settle_s=0.4)
            rows = self.client.trace(0.4 + abs(step) / (p.max_feed / 60.0) + 0.2)
            yield from move_by(self.client, axis, -step, p.max_feed, settle_s=0.1)
            if len(rows) < 10:
                raise WizardError("the trace is too short for a step response")
            ref = rows["ref"][:, i]
            act = rows["act"][:, i]
            # predicted with the gains the machine ran (the profile's), so the two curves compare
            pred = predict_response(d.kt_per_s, d.tau_s, ax.pid.kp, ax.pid.kd, p.period_s,
                                    ref * ax.counts_per_unit, ax.gain_factor) / ax.counts_per_unit
            pred += act[0] - pred[0]
            self.steps_seen[axis] = {"t": rows["t"] - rows["t"][0], "ref": ref, "act": act, "pred": pred}

    # --- results ---
    def updates(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for axis, d in self.designs.items():
            out[f"axes.{axis}.pid.kp"] = round(d.kp, 4)
            out[f"axes.{axis}.pid.ki"] = 0.0
            out[f"axes.{axis}.pid.kd"] = round(d.kd_s, 5)
            if self.use_ff1:
                out[f"axes.{axis}.pid.ff1"] = round(d.ff1_dac_per_count_per_s, 6)
        return out

    def after_save(self) -> None:
        """The engine runs the new gains from now on, as the file will on the next start."""
        saved = self.updates()                       # the very values written to the file
        for axis in self.designs:
            prefix = f"axes.{axis}.pid."
            gains = {key[len(prefix):]: value for key, value in saved.items() if key.startswith(prefix)}
            ack = self.client.command("set_axis", axis=axis, **gains)
            if not ack.ok:
                self.note(f"saved, but the engine kept its {axis} gains: {ack.reason}")

    def result(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for axis, d in self.designs.items():
            entry = d.to_json()
            entry["model"] = "measured" if axis in self.drive else "profile"
            entry["current_sample_hz"] = self.profile.sample_hz
            seen = self.steps_seen.get(axis)
            if seen is not None:
                err = seen["act"] - seen["pred"]
                entry["step_rms_diff"] = round(float(np.sqrt(np.mean(err ** 2))), 7)
                entry["step_overshoot_measured"] = round(_overshoot(seen["ref"], seen["act"]), 7)
                entry["step_overshoot_predicted"] = round(_overshoot(seen["ref"], seen["pred"]), 7)
            out[axis] = entry
        return out

    def bode_text(self, axis: str, width: int = 60) -> list[str]:
        d = self.designs[axis]
        hz = d.bode_drive.omega_rad_s / (2.0 * math.pi)
        mag = plot_lines(hz, {"drive": d.bode_drive.mag_db, "with PD": d.bode_compensated.mag_db},
                         width=width, height=10, log_x=True, x_label="Hz", y_label="magnitude dB")
        phase = plot_lines(hz, {"drive": d.bode_drive.phase_deg, "with PD": d.bode_compensated.phase_deg},
                           width=width, height=8, log_x=True, x_label="Hz", y_label="phase deg")
        return mag + phase

    def step_text(self, axis: str, width: int = 60) -> list[str]:
        seen = self.steps_seen.get(axis)
        if seen is None:
            return ["(no step measured)"]
        return plot_lines(seen["t"], {"measured": seen["act"], "predicted": seen["pred"], "reference": seen["ref"]},
                          width=width, height=10, x_label="s", y_label=f"position {self.profile.unit_name}")


def _overshoot(ref: np.ndarray, act: np.ndarray) -> float:
    """How far the position passed the final reference, in the direction of the move."""
    final, start = float(ref[-1]), float(ref[0])
    sign = 1.0 if final >= start else -1.0
    return max(0.0, float(np.max(sign * (act - final))))

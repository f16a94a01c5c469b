"""Drive time-constant wizard (§2.3.2, Fig. 2.7): open-loop voltage steps, least-squares tau_m and Km."""

from __future__ import annotations

import math
from typing import Any, Iterator

import numpy as np

from console.calibration.machine import at_rest, axis_index, command, power_on, settle, wait_until
from console.calibration.tau_fit import DriveFit, StepFit, combine_steps, fit_step
from console.calibration.wizard import Step, Wizard, WizardError

STEP_DAC_COUNTS = (8, 16, 24, 32, 48, 64, 96, 127)   # increasing voltage steps, as Fig. 2.7, on an 8-bit DAC
STEP_S = 0.4                                          # > 10 tau: the speed has settled
REST_S = 0.1             # after the engine reports the axis at rest (it coasts with DAC 0 to rest first)
COAST_TIMEOUT_S = 15.0


class TauWizard(Wizard):
    """Open-loop steps on each axis in turn (alternating direction so the axis stays near home)."""

    name = "tau"

    def __init__(self, client, profile, axes: tuple[str, ...] = ("x", "y", "z"), *,
                 steps: tuple[int, ...] = STEP_DAC_COUNTS, **kw):
        self.axes = axes
        # the same fractions of full scale on any DAC width
        scale = profile.dac_max_counts / 127.0
        self.dac_steps = tuple(min(max(1, round(abs(s) * scale)), profile.dac_max_counts) for s in steps)
        self.fits: dict[str, DriveFit] = {}
        self.card_name = ""          # the card the steps ran on: "sim" compares with the true plant
        self.traces: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {}   # per step: (t_s, pos_counts)
        super().__init__(client, profile, **kw)

    def build_steps(self) -> list[Step]:
        steps = []
        for axis in self.axes:
            volts = self.dac_steps[-1] * self.profile.kdac_v_per_count
            steps.append(Step(
                f"Open-loop steps on {axis.upper()}",
                f"{axis.upper()} runs open loop: {len(self.dac_steps)} voltage steps up to {volts:.1f} V, "
                f"{STEP_S:g} s each, alternating direction (up to "
                f"{self._travel(axis):.3f} {self.profile.unit_name} each way)",
                lambda axis=axis: self._measure(axis)))
        return steps

    def _travel(self, axis: str) -> float:
        ax = self.profile.axes[axis]
        km_units = ax.drive.rpm_at_full_scale / 60.0 * ax.pitch / ax.gear_ratio / self.profile.dac_full_scale_v
        return max(self.dac_steps) * self.profile.kdac_v_per_count * km_units * STEP_S

    def _measure(self, axis: str) -> Iterator[float]:
        yield from power_on(self.client)
        self.card_name = self.client.status().card
        i = axis_index(axis)
        ax = self.profile.axes[axis]
        kdac = self.profile.kdac_v_per_count
        fits: list[StepFit] = []
        self.traces[axis] = []
        for n, size in enumerate(self.dac_steps):
            dac = size if n % 2 == 0 else -size
            self.progress = f"{axis.upper()}: voltage step {n + 1} of {len(self.dac_steps)} ({dac:+d} DAC counts)"
            t0 = self.client.status().time_s
            command(self.client, "open_loop", axis=axis, dac_counts=dac, duration_s=STEP_S)
            yield from settle(self.client, STEP_S)
            yield from wait_until(self.client, at_rest, COAST_TIMEOUT_S, f"{axis} coasting to rest")
            yield from settle(self.client, REST_S)
            span_s = self.client.status().time_s - t0 + 0.1
            t, pos = self._step_samples(i, dac, span_s, ax.counts_per_unit)
            tau, speed, res = fit_step(t, pos)
            speed = abs(speed)
            fits.append(StepFit(size, size * kdac, tau, speed, res, len(t), speed / tau))
            self.traces[axis].append((t, pos))
        ke = ax.counts_per_motor_rev / (2.0 * math.pi)
        self.fits[axis] = combine_steps(fits, ke)
        self.note(f"{axis}: tau {self.fits[axis].tau_s:.4f} s, Km {self.fits[axis].km_rad_per_s_per_v:.2f} rad/s/V")

    def _step_samples(self, i: int, dac: int, seconds: float, counts_per_unit: float):
        rows = self.client.trace(seconds)
        on = rows[rows["dac"][:, i] == dac]
        if len(on) < 8:
            raise WizardError(f"the trace shows only {len(on)} samples of the open-loop step")
        on = on[1:]          # the first row may hold the position read before the step took effect
        return on["t"].astype(float), on["act"][:, i] * counts_per_unit

    # --- results ---
    def updates(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for axis, fit in self.fits.items():
            rpm = fit.km_rad_per_s_per_v * 60.0 / (2.0 * math.pi) * self.profile.dac_full_scale_v
            out[f"axes.{axis}.drive.tau_s"] = round(fit.tau_s, 4)
            out[f"axes.{axis}.drive.rpm_at_full_scale"] = round(rpm, 1)
        return out

    def result(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for axis, fit in self.fits.items():
            ax = self.profile.axes[axis]
            ke = ax.counts_per_motor_rev / (2.0 * math.pi)
            entry = {
                "tau_s": round(fit.tau_s, 5),
                "tau_spread_s": round(fit.tau_spread_s, 5),
                "km_rad_per_s_per_v": round(fit.km_rad_per_s_per_v, 4),
                "friction_v": round(fit.friction_v, 4),
                "kt_per_s": round(self.profile.kdac_v_per_count * fit.km_rad_per_s_per_v * ke, 3),
                "linear_steps": fit.linear_steps,
                "steps": [{"dac_counts": s.dac_counts, "volts": round(s.volts, 3), "tau_s": round(s.tau_s, 5),
                           "speed_per_min": round(s.speed_counts_per_s / ax.counts_per_unit * 60.0, 3),
                           "residual_counts": round(s.residual_rms_counts, 3),
                           "current_limited": s.current_limited} for s in fit.steps],
            }
            # the true plant is known only on the simulated card; on a real one there is nothing to compare
            sim = self.profile.sim.axes.get(axis) if self.profile.sim and self.card_name == "sim" else None
            if sim is not None:
                entry["sim_tau_s"] = sim.tau_s
                entry["tau_error_pct"] = round(100.0 * (fit.tau_s - sim.tau_s) / sim.tau_s, 3)
                true_kt = entry["kt_per_s"] / fit.km_rad_per_s_per_v * _km_of(self.profile, axis, sim)
                entry["sim_kt_per_s"] = round(true_kt, 3)
                entry["kt_error_pct"] = round(100.0 * (entry["kt_per_s"] - true_kt) / true_kt, 3)
                entry["sim_friction_v"] = sim.friction_v
            out[axis] = entry
        return out


def _km_of(profile, axis: str, sim) -> float:
    """The simulated drive's true Km, rad/s per volt at the motor."""
    return sim.rpm_at_full_scale * 2.0 * math.pi / 60.0 / profile.dac_full_scale_v

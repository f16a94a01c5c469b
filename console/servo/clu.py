"""The control loops unit (seed §3.4): three axis loops, raw counters in, DAC counts out."""

from __future__ import annotations

import math

import numpy as np

from console.profile import AXES
from console.servo.counter import CounterUnwrapper
from console.servo.pid import Pid, PidGains

ONES = (1.0, 1.0, 1.0)       # counts per count: update_counts is update_units on counts


class Clu:
    """Per sample: unwrap counters, error = reference - actual, PID, quantise and clip for the DAC.

    Timing: the command computed at sample k holds during the period k..k+1
    (zero-order hold), so feedforward must ask for the speed of that coming
    period. The planner's `vel` at sample k is the backward difference
    (ref[k] - ref[k-1])/Ts, the speed of the period just gone, so the CLU
    feeds forward vel + acc*ff_lead_s with ff_lead_s = Ts by default: the
    reference speed one period ahead. (Without it FF1 lags by a whole sample.)

    DAC quantising: with `dac_error_feedback` (default) the rounding error of
    each sample is carried into the next (first-order error feedback, as a
    sigma-delta DAC does), so the mean output equals the controller's command
    and a fractional command does not leave a standing bias of up to half a
    count. False gives plain rounding.
    """

    def __init__(self, profile, *, ff_lead_s: float | None = None, dac_error_feedback: bool = True):
        self.profile = profile
        self.period_s = profile.period_s
        self.ff_lead_s = self.period_s if ff_lead_s is None else float(ff_lead_s)
        self.dac_max_counts = profile.dac_max_counts
        self.counts_per_unit = np.array([profile.axes[a].counts_per_unit for a in AXES], dtype=float)
        self._pids = [Pid(PidGains.of_axis(profile.axes[a]), self.period_s, self.dac_max_counts) for a in AXES]
        self._unwrap = [CounterUnwrapper(profile.counter_bits) for _ in AXES]
        self._lead_s = self.ff_lead_s
        self._actual = [0.0, 0.0, 0.0]
        self._ferror = [0.0, 0.0, 0.0]
        self._dac = [0, 0, 0]
        self.dac_error_feedback = bool(dac_error_feedback)
        self._residual = [0.0, 0.0, 0.0]          # DAC rounding error carried to the next sample

    # --- the per-sample path ---
    def update(self, raw_counters, ref_counts, vel_counts_per_s=None, acc_counts_per_s2=None) -> np.ndarray:
        """One sample; returns the DAC counts (int, clipped to +-dac_max_counts)."""
        return np.array(self.update_list(raw_counters, ref_counts, vel_counts_per_s, acc_counts_per_s2),
                        dtype=np.int64)

    def update_list(self, raw_counters, ref_counts, vel_counts_per_s=None, acc_counts_per_s2=None) -> list[int]:
        """update() returning a plain list: raw counters unwrapped here, then update_counts."""
        unwrap = self._unwrap
        counts = [unwrap[0].update(int(raw_counters[0])), unwrap[1].update(int(raw_counters[1])),
                  unwrap[2].update(int(raw_counters[2]))]
        zero = (0.0, 0.0, 0.0)
        vel = zero if vel_counts_per_s is None else [float(v) for v in vel_counts_per_s]
        acc = zero if acc_counts_per_s2 is None else [float(a) for a in acc_counts_per_s2]
        return list(self.update_counts(counts, [float(r) for r in ref_counts], vel, acc))

    def update_counts(self, actual_counts, ref_counts, vel_counts_per_s, acc_counts_per_s2) -> list[int]:
        """One sample from counts already unwrapped; the DAC list, reused every sample."""
        return self.update_units(actual_counts, ref_counts, vel_counts_per_s, acc_counts_per_s2, ONES)

    def update_units(self, actual_counts, ref, vel_per_s, acc_per_s2, counts_per_unit) -> list[int]:
        """One sample from the engine's numbers: counts unwrapped, the reference, speed and acceleration in
        units, each times counts_per_unit here (the engine's factors; ONES when they are counts already,
        x * 1.0 being x exactly). The DAC list, reused every sample.

        Plain floats and ints in, nothing allocated that outlives the call (the 1 kHz loop's form).
        """
        dac, dmax, lead, residual, pids = self._dac, self.dac_max_counts, self._lead_s, self._residual, self._pids
        act_out, ferr_out = self._actual, self._ferror
        carry = self.dac_error_feedback
        floor = math.floor
        for i in range(3):
            c = counts_per_unit[i]
            actual = actual_counts[i]
            err = ref[i] * c - actual
            act_out[i] = actual
            ferr_out[i] = err
            acc = acc_per_s2[i] * c
            q = pids[i].update(err, vel_per_s[i] * c + acc * lead, acc)
            if carry:
                q += residual[i]
            # quantise: nearest count, halves away from zero, clipped (servo.dac.quantise_dac inlined)
            n = floor(q + 0.5) if q >= 0.0 else -floor(0.5 - q)
            n = dmax if n > dmax else (-dmax if n < -dmax else n)
            dac[i] = n
            if carry:
                r = q - n                          # at the clip the carry is held to one count
                residual[i] = 1.0 if r > 1.0 else (-1.0 if r < -1.0 else r)
        return dac

    # --- status ---
    @property
    def actual_counts(self) -> np.ndarray:
        return np.array(self._actual, dtype=float)

    @property
    def ferror_counts(self) -> np.ndarray:
        return np.array(self._ferror, dtype=float)

    @property
    def dac_counts(self) -> np.ndarray:
        return np.array(self._dac, dtype=np.int64)

    def gains(self, axis: int) -> PidGains:
        return self._pids[axis].gains

    # --- configuration ---
    def set_axis(self, axis: int, **params) -> None:
        """Change gains of one axis (kp, ki, kd, ff1, ff2, i_limit, deadband, gain_factor)."""
        pid = self._pids[axis]
        pid.set_gains(pid.gains.with_(**params))

    def reset(self, raw_counters, counts=None) -> None:
        """Re-seat the unwrappers (raw i now means counts[i], default: keep the present count)."""
        for i in range(3):
            unwrap = self._unwrap[i]
            target = unwrap.counts if counts is None else int(round(float(counts[i])))
            unwrap.reset(int(raw_counters[i]), target)
            self._actual[i] = float(target)
            self._ferror[i] = 0.0
            self._dac[i] = 0
            self._residual[i] = 0.0
            self._pids[i].reset()

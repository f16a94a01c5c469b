"""PD design by pole-zero cancellation (§2.3.4, §2.5.2) with python-control: Bode data, margins, predicted step."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from console.profile.schema import crossover_rad_s

MIN_LOOP_GAIN_PER_S = 33.3     # §2.4: one mil of following error per 2 in/min of speed
SAMPLE_RATE_FACTOR = 20.0      # §2.3.4: sample at 20x the bandwidth


@dataclass(frozen=True)
class Bode:
    omega_rad_s: np.ndarray
    mag_db: np.ndarray
    phase_deg: np.ndarray


@dataclass(frozen=True)
class PidDesign:
    """What `calibrate pid` reports; every number is named with its unit."""

    kt_per_s: float                  # Kdac*Km*Ke, eq. 2.3
    tau_s: float
    kp: float
    ki: float
    kd_s: float                      # Kd = tau_m * Kp: the PD zero cancels the motor pole
    ff1_dac_per_count_per_s: float   # velocity feedforward 1/(Kt*Kp), as console/servo/pid.py takes it
    crossover_rad_s: float           # Kp*drive without the PD zero, asymptotic Bode (Fig. 2.9)
    crossover_exact_rad_s: float     # the same, exact |G| = 1 (python-control)
    bandwidth_hz: float              # eq. 2.6: crossover / 2 pi
    recommended_sample_hz: float     # 20 x bandwidth, rounded up to a whole hertz
    compensated_crossover_rad_s: float
    phase_margin_deg: float          # of the compensated loop
    closed_loop_bandwidth_hz: float  # -3 dB of the compensated closed loop
    bode_drive: Bode                 # Kt/(s(1+tau s))
    bode_compensated: Bode           # with the PD compensator

    def to_json(self) -> dict:
        return {k: round(v, 6) if isinstance(v, float) else v
                for k, v in self.__dict__.items() if not isinstance(v, Bode)}


def kt_per_s(kdac_v_per_count: float, km_rad_per_s_per_v: float, ke_counts_per_rad: float) -> float:
    return kdac_v_per_count * km_rad_per_s_per_v * ke_counts_per_rad


def choose_kp(kt: float, current_kp: float = 1.0) -> float:
    """Keep the present Kp when Kp*Kt meets the following-error gain (§2.5.2: unity on lc30a), else just enough."""
    if current_kp > 0 and kt * current_kp >= MIN_LOOP_GAIN_PER_S:
        return current_kp
    return math.ceil(MIN_LOOP_GAIN_PER_S / kt * 100.0) / 100.0


def models(kt: float, tau_s: float, kp: float, kd_s: float, ki: float = 0.0):
    """(drive, compensator, open loop, closed loop) as python-control transfer functions."""
    import control  # lazy: pulls in scipy and matplotlib, never wanted in the engine process
    drive = control.tf([kt], [tau_s, 1.0, 0.0])                     # eq. 2.3
    if ki:
        comp = control.tf([kd_s, kp, ki], [1.0, 0.0])               # eq. 2.7
    else:
        comp = control.tf([kd_s, kp], [1.0])                        # PD
    open_loop = control.minreal(comp * drive, verbose=False)        # eq. 2.9 / 2.10
    return drive, comp, open_loop, control.feedback(open_loop, 1)


def design_pid(km_rad_per_s_per_v: float, tau_s: float, kdac_v_per_count: float,
               ke_counts_per_rad: float, kp: float | None = None, current_kp: float = 1.0) -> PidDesign:
    """The seed's design; the crossover, bandwidth and rate are those of Kp*Kt/(s(1+tau s)) (Kp = 1: Fig. 2.9)."""
    import control
    kt = kt_per_s(kdac_v_per_count, km_rad_per_s_per_v, ke_counts_per_rad)
    kp = choose_kp(kt, current_kp) if kp is None else kp
    kd = tau_s * kp
    drive, _, open_loop, closed = models(kt, tau_s, kp, kd)
    wc_asym = crossover_rad_s(kp * kt, tau_s)
    bw_hz = wc_asym / (2.0 * math.pi)
    omega = np.logspace(-1, 3, 200)
    _, _, _, _, wgc_drive, _ = control.stability_margins(kp * drive)
    _, pm, _, _, wgc, _ = control.stability_margins(open_loop)
    return PidDesign(
        kt_per_s=kt, tau_s=tau_s, kp=kp, ki=0.0, kd_s=kd,
        ff1_dac_per_count_per_s=1.0 / (kt * kp),
        crossover_rad_s=wc_asym, crossover_exact_rad_s=float(wgc_drive), bandwidth_hz=bw_hz,
        recommended_sample_hz=float(math.ceil(SAMPLE_RATE_FACTOR * bw_hz)),
        compensated_crossover_rad_s=float(wgc), phase_margin_deg=float(pm),
        closed_loop_bandwidth_hz=float(control.bandwidth(closed)) / (2.0 * math.pi),
        bode_drive=bode(drive, omega), bode_compensated=bode(open_loop, omega))


def bode(system, omega: np.ndarray) -> Bode:
    import control
    resp = control.frequency_response(system, omega)
    mag = np.asarray(resp.magnitude).reshape(-1)
    phase = np.unwrap(np.asarray(resp.phase).reshape(-1))
    return Bode(np.asarray(omega), 20.0 * np.log10(mag), np.degrees(phase))


def predict_response(kt: float, tau_s: float, kp: float, kd_s: float, period_s: float,
                     ref: np.ndarray, gain_factor: float = 1.0) -> np.ndarray:
    """Closed-loop position for a sampled reference (any units), the loop discretised with ZOH.

    The derivative acts on the sampled error as eq. 2.8 does, so the drive is
    sampled (ZOH) and the compensator is the difference equation itself.
    """
    import control
    drive_d = control.sample_system(control.tf([kt * gain_factor], [tau_s, 1.0, 0.0]), period_s, method="zoh")
    z = control.tf([1.0, 0.0], [1.0], period_s)
    comp_d = kp + kd_s / period_s * (1 - z ** -1)
    # The engine reads x(n), computes u(n) and writes it at once; u(n) first moves x(n+1)
    # through the ZOH drive, so the loop has unity feedback and no extra delay.
    closed = control.feedback(comp_d * drive_d, 1)
    ref = np.asarray(ref, dtype=float)
    t = np.arange(len(ref)) * period_s
    return np.asarray(control.forced_response(closed, t, ref - ref[0]).outputs).reshape(-1) + ref[0]

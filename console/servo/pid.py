"""One axis's position compensator: seed eq. 2.8 plus FF1/FF2 feedforward, clamp, deadband, limit.

    e'(n)  = e(n) minus the deadband (0 inside it)              [counts]
    I(n)   = clamp(I(n-1) + Ki*Ts*e'(n), +-i_limit)              [DAC counts]
    q(n)   = gain_factor * (Kp*e'(n) + I(n) + Kd/Ts*(e'(n) - e'(n-1))
                            + ff1*v(n) + ff2*a(n))               [DAC counts]
    output = clamp(q(n), +-output_limit)

Errors are in encoder counts, so with Kp = 1 one count of error is one DAC
count (seed §2.5.2). ff1 is DAC counts per count/s (1/Kt for the ideal
drive), ff2 DAC counts per count/s^2 (tau_m/Kt). gain_factor is the
software velocity-gain factor used for gain matching (seed §2.4): it scales
the whole command, as a drive-gain error does. The integrator does not grow
while the output is saturated in the direction it would push (anti-windup,
seed §2.4.1), and i_limit = 0 switches it off.
"""

from __future__ import annotations

from dataclasses import dataclass, replace


@dataclass(frozen=True)
class PidGains:
    kp: float = 1.0
    ki: float = 0.0             # 1/s
    kd: float = 0.0             # s
    ff1: float = 0.0            # DAC counts per count/s
    ff2: float = 0.0            # DAC counts per count/s^2
    i_limit: float = 0.0        # DAC counts; 0 = integrator off
    deadband: float = 0.0       # counts
    gain_factor: float = 1.0

    @classmethod
    def of_axis(cls, axis) -> "PidGains":
        pid = axis.pid
        return cls(pid.kp, pid.ki, pid.kd, pid.ff1, pid.ff2, pid.i_limit, pid.deadband, axis.gain_factor)

    def with_(self, **params) -> "PidGains":
        unknown = set(params) - set(self.__dataclass_fields__)
        if unknown:
            raise ValueError(f"unknown PID parameter(s): {', '.join(sorted(unknown))}")
        return replace(self, **{k: float(v) for k, v in params.items()})


class Pid:
    """Eq. 2.8 for one axis; plain floats because it runs every sample."""

    __slots__ = ("period_s", "output_limit", "gains", "_kp", "_ki_ts", "_kd_over_ts", "_ff1", "_ff2",
                 "_i_limit", "_deadband", "_gain", "integral", "_prev_error", "output")

    def __init__(self, gains: PidGains, period_s: float, output_limit: float):
        self.period_s = period_s
        self.output_limit = float(output_limit)
        self.set_gains(gains)
        self.reset()

    def set_gains(self, gains: PidGains) -> None:
        self.gains = gains
        self._kp = gains.kp
        self._ki_ts = gains.ki * self.period_s
        self._kd_over_ts = gains.kd / self.period_s
        self._ff1, self._ff2 = gains.ff1, gains.ff2
        self._i_limit = abs(gains.i_limit)
        self._deadband = abs(gains.deadband)
        self._gain = gains.gain_factor

    def reset(self) -> None:
        """Zero the integrator and the derivative memory (after homing, enable, a fault)."""
        self.integral = 0.0
        self._prev_error = 0.0
        self.output = 0.0

    def update(self, error_counts: float, vel_counts_per_s: float = 0.0, acc_counts_per_s2: float = 0.0) -> float:
        """One sample: error in counts -> command in DAC counts (limited, not yet quantised)."""
        e = error_counts
        db = self._deadband
        if db:
            e = 0.0 if -db <= e <= db else (e - db if e > 0.0 else e + db)
        q = (self._kp * e + self._kd_over_ts * (e - self._prev_error)
             + self._ff1 * vel_counts_per_s + self._ff2 * acc_counts_per_s2)
        self._prev_error = e
        if self._i_limit:
            integral = self.integral + self._ki_ts * e
            lim = self._i_limit
            integral = lim if integral > lim else (-lim if integral < -lim else integral)
            trial = self._gain * (q + integral)
            # Anti-windup: keep the old integral if it would push further into saturation.
            if not ((trial > self.output_limit and integral > self.integral)
                    or (trial < -self.output_limit and integral < self.integral)):
                self.integral = integral
            q += self.integral
        out = self._gain * q
        lim = self.output_limit
        out = lim if out > lim else (-lim if out < -lim else out)
        self.output = out
        return out

"""One simulated axis: drive Km/(1+tau s) under ZOH with a current limit and a friction deadband, screw, backlash, table.

Motor-side position is kept in machine units of the motor shaft as the
nominal gearing sees it (motor revs * pitch / gear ratio), so the encoder
count is motor_pos * counts_per_unit. The table follows the screw through a
deadband of width `backlash` (the nut's lost motion): the table stays put
until the screw has taken up the gap. Contact convention: the table sits in
[screw, screw + backlash]; it starts with the gap taken up in + (table =
screw), the seed's assumption (§3.4.3). Friction is a deadband on the
drive input: the first `friction_v` volts either way only overcome static
friction, so the steady speed is Km * (|V| - friction_v) in the direction of V.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class PlantParams:
    km_units_per_s_per_v: float   # steady table-side speed per volt (true drive gain)
    tau_s: float                  # mechanical time constant
    accel_limit_per_s2: float     # current limit as an acceleration cap (<= 0: none)
    backlash: float               # units of lost motion between screw and table
    travel_min: float             # hard stops of the table
    travel_max: float
    pitch_error_amplitude: float  # sinusoidal leadscrew error, units
    pitch_error_period: float     # units
    friction_v: float = 0.0       # drive input deadband (static friction), volts

    @classmethod
    def of(cls, profile, name: str) -> "PlantParams":
        """The true plant from profile.sim, or the nominal axis when the profile has no [sim]."""
        axis = profile.axes[name]
        sim = profile.sim.axes.get(name) if profile.sim is not None else None
        rpm = sim.rpm_at_full_scale if sim else axis.drive.rpm_at_full_scale
        km = rpm / 60.0 * axis.pitch / axis.gear_ratio / profile.dac_full_scale_v
        if sim is None:
            return cls(km, axis.drive.tau_s, 0.0, axis.backlash, -math.inf, math.inf, 0.0, 1.0)
        return cls(km, sim.tau_s, sim.accel_limit, sim.backlash, sim.travel_min, sim.travel_max,
                   sim.pitch_error_amplitude, sim.pitch_error_period, sim.friction_v)


class AxisPlant:
    """State: motor speed and position (motor side), table position. step() advances one period."""

    __slots__ = ("p", "period_s", "_a", "_c", "_km", "_tau", "_amax", "_backlash", "_pe_amp", "_pe_k", "_friction",
                 "_amax_tau", "_travel_min", "_travel_max", "motor_vel", "motor_pos", "table_pos", "at_stop")

    def __init__(self, params: PlantParams, period_s: float, start_pos: float):
        self.p = params
        self.period_s = period_s
        self._tau = params.tau_s
        self._a = math.exp(-period_s / params.tau_s) if params.tau_s > 0 else 0.0
        self._c = params.tau_s * (1.0 - self._a)     # ZOH: position gain of the speed transient
        self._km = params.km_units_per_s_per_v
        self._amax = params.accel_limit_per_s2 if params.accel_limit_per_s2 > 0 else math.inf
        self._amax_tau = self._amax * self._tau     # the largest speed gap the linear response covers
        self._backlash = params.backlash
        self._friction = params.friction_v
        self._pe_amp = params.pitch_error_amplitude
        self._travel_min, self._travel_max = params.travel_min, params.travel_max
        self._pe_k = 2.0 * math.pi / params.pitch_error_period if params.pitch_error_period > 0 else 0.0
        self.motor_vel = 0.0
        # The motor starts at the nominal position (the encoder reads it exactly); the table is
        # wherever the screw's pitch error puts it, so a run starting at `start` has no step in it.
        self.motor_pos = start_pos
        self.table_pos = self.screw_pos()
        self.at_stop = False

    def _pitch_error(self, pos: float) -> float:
        return self._pe_amp * math.sin(self._pe_k * pos) if self._pe_amp else 0.0

    def screw_pos(self) -> float:
        """Where the nut would put the table: motor travel plus the leadscrew's pitch error."""
        m = self.motor_pos
        return m + self._pitch_error(m) if self._pe_amp else m

    def step(self, volts: float) -> None:
        """Advance one period with the drive input held at `volts` (zero-order hold).

        One function with the friction deadband and the table's move written in (it runs
        three times a sample): the same float operations, in the same order, as the helpers.
        """
        T = self.period_s
        v0 = self.motor_vel
        width = self._friction
        if width:                                   # static friction: a deadband on the drive input
            volts = volts - width if volts > width else (volts + width if volts < -width else 0.0)
        u = self._km * volts                        # the speed the drive is heading for
        gap = u - v0
        if self._tau <= 0.0:
            self.motor_pos += u * T
            self.motor_vel = u
        elif abs(gap) <= self._amax_tau:            # linear: exact ZOH of Km/(1+tau s)
            self.motor_pos += u * T - gap * self._c
            self.motor_vel = u - gap * self._a
        else:
            self._step_current_limited(u, v0, gap, T)
        # the table follows the screw through the backlash gap
        s = self.motor_pos
        amp = self._pe_amp
        if amp:
            s = s + amp * math.sin(self._pe_k * s)
        t = self.table_pos
        if t < s:                                   # screw pushes the table up
            t = s
        elif t > s + self._backlash:                # screw pulls the table down
            t = s + self._backlash
        self.at_stop = False
        if t > self._travel_max or t < self._travel_min:
            self._hit_stop(t)
            return
        self.table_pos = t

    def _step_current_limited(self, u: float, v0: float, gap: float, T: float) -> None:
        """Constant acceleration at the limit until the linear response needs less, then exponential."""
        acc = self._amax if gap > 0 else -self._amax
        t1 = (abs(gap) - self._amax * self._tau) / self._amax
        if t1 >= T:
            self.motor_pos += v0 * T + 0.5 * acc * T * T
            self.motor_vel = v0 + acc * T
            return
        v1 = v0 + acc * t1
        self.motor_pos += v0 * t1 + 0.5 * acc * t1 * t1
        rest = T - t1
        a_rest = math.exp(-rest / self._tau)
        self.motor_pos += u * rest - (u - v1) * self._tau * (1.0 - a_rest)
        self.motor_vel = u - (u - v1) * a_rest

    def _hit_stop(self, t: float) -> None:
        """A hard stop: table held at the stop, screw and motor held against it, speed zero."""
        stop = self._travel_max if t > self._travel_max else self._travel_min
        self.motor_pos -= t - stop                  # back the screw off by the overtravel (pitch error ~ flat)
        self.motor_vel = 0.0
        self.table_pos = stop
        self.at_stop = True

    def stall(self) -> None:
        """A stalled (locked) axis: nothing moves this period."""
        self.motor_vel = 0.0

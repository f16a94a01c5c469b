"""One axis's acceleration-limited point-to-point reference generator (jog, homing moves)."""

from __future__ import annotations

import math


class AxisMover:
    """Moves a reference toward a target at up to vmax, never over accel/decel, arriving exactly.

    Each tick the speed that could still stop at the target, sqrt(2 * decel *
    distance), caps the speed; the change of speed per sample is capped by the
    acceleration. The last sample lands on the target exactly (so an
    incremental jog moves exactly its step).
    """

    __slots__ = ("pos", "vel", "acc", "target", "vmax", "accel", "decel", "period_s", "_half_adt", "_half_adt_sq",
                 "_two_decel", "_accel_dt", "_decel_dt")

    def __init__(self, pos: float, accel_per_s2: float, decel_per_s2: float, period_s: float):
        self.pos = float(pos)
        self.vel = 0.0            # units/s
        self.acc = 0.0            # units/s^2
        self.target = float(pos)
        self.vmax = 0.0           # units/s
        self.accel = accel_per_s2
        self.decel = decel_per_s2
        self.period_s = period_s
        # tick()'s constants, each the very expression it would compute (so the same floats)
        self._half_adt = 0.5 * decel_per_s2 * period_s
        self._half_adt_sq = self._half_adt * self._half_adt
        self._two_decel = 2.0 * decel_per_s2
        self._accel_dt = accel_per_s2 * period_s
        self._decel_dt = decel_per_s2 * period_s

    @property
    def moving(self) -> bool:
        return self.vel != 0.0 or self.pos != self.target

    def go(self, target: float, vmax_per_s: float) -> None:
        self.target = float(target)
        self.vmax = abs(vmax_per_s)

    def stopping_point(self) -> float:
        """Where the axis comes to rest if it starts decelerating now."""
        if self.vel == 0.0:
            return self.pos
        return self.pos + math.copysign(self.vel * self.vel / (2.0 * self.decel), self.vel)

    def stop(self) -> None:
        """Decelerate to rest as soon as possible (the target becomes the stopping point)."""
        self.target = self.stopping_point()

    def shift(self, delta: float) -> None:
        """Homing re-seated the axis's position: move the reference and its target with it."""
        self.pos += delta
        self.target += delta

    def tick(self) -> float:
        pos, target, v0 = self.pos, self.target, self.vel
        dist = target - pos
        if dist == 0.0 and v0 == 0.0:
            self.acc = 0.0
            return pos
        # fastest speed from which sampled deceleration still stops on the target:
        # d = v^2 / (2 a) + v dt / 2 (the sum of the per-sample steps while braking)
        v_stop = math.sqrt(self._half_adt_sq + self._two_decel * abs(dist)) - self._half_adt
        vmax = self.vmax
        v_want = math.copysign(v_stop if v_stop < vmax else vmax, dist)     # min(vmax, v_stop)
        dv = v_want - v0
        slowing = abs(v_want) < abs(v0) or v_want * v0 < 0.0
        dv_max = self._decel_dt if slowing else self._accel_dt
        if dv > dv_max:
            dv = dv_max
        elif dv < -dv_max:
            dv = -dv_max
        vel = v0 + dv
        dt = self.period_s
        step = vel * dt
        if dist != 0.0 and abs(step) >= abs(dist) and step * dist > 0.0:
            # this sample reaches the target: land on it exactly and rest
            self.acc = -v0 / dt
            self.pos = target
            self.vel = 0.0
            return target
        self.acc = (vel - v0) / dt
        self.vel = vel
        pos += step
        self.pos = pos
        return pos


def tick_into(movers, eng) -> bool:
    """One sample of the three movers into the engine's ref/vel/acc; True while any still moves."""
    ref, vel, acc = eng.ref, eng.vel, eng.acc
    m0, m1, m2 = movers
    ref[0], ref[1], ref[2] = m0.tick(), m1.tick(), m2.tick()
    v0, v1, v2 = m0.vel, m1.vel, m2.vel
    vel[0], vel[1], vel[2] = v0, v1, v2
    acc[0], acc[1], acc[2] = m0.acc, m1.acc, m2.acc
    return (v0 != 0.0 or v1 != 0.0 or v2 != 0.0             # AxisMover.moving of any, written out
            or m0.pos != m0.target or m1.pos != m1.target or m2.pos != m2.target)

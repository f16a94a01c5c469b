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

    __slots__ = ("pos", "vel", "acc", "target", "vmax", "accel", "decel", "period_s")

    def __init__(self, pos: float, accel_per_s2: float, decel_per_s2: float, period_s: float):
        self.pos = float(pos)
        self.vel = 0.0            # units/s
        self.acc = 0.0            # units/s^2
        self.target = float(pos)
        self.vmax = 0.0           # units/s
        self.accel = accel_per_s2
        self.decel = decel_per_s2
        self.period_s = period_s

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
        dt = self.period_s
        dist = self.target - self.pos
        if dist == 0.0 and self.vel == 0.0:
            self.acc = 0.0
            return self.pos
        # fastest speed from which sampled deceleration still stops on the target:
        # d = v^2 / (2 a) + v dt / 2 (the sum of the per-sample steps while braking)
        half_adt = 0.5 * self.decel * dt
        v_stop = math.sqrt(half_adt * half_adt + 2.0 * self.decel * abs(dist)) - half_adt
        v_want = math.copysign(min(self.vmax, v_stop), dist)
        dv = v_want - self.vel
        slowing = abs(v_want) < abs(self.vel) or v_want * self.vel < 0.0
        dv_max = (self.decel if slowing else self.accel) * dt
        if dv > dv_max:
            dv = dv_max
        elif dv < -dv_max:
            dv = -dv_max
        vel = self.vel + dv
        step = vel * dt
        if dist != 0.0 and abs(step) >= abs(dist) and step * dist > 0.0:
            # this sample reaches the target: land on it exactly and rest
            self.acc = -self.vel / dt
            self.pos = self.target
            self.vel = 0.0
            return self.pos
        self.acc = (vel - self.vel) / dt
        self.vel = vel
        self.pos += step
        return self.pos


def tick_into(movers, eng) -> bool:
    """One sample of the three movers into the engine's ref/vel/acc; True while any still moves."""
    ref, vel, acc = eng.ref, eng.vel, eng.acc
    moving = False
    for i, m in enumerate(movers):
        ref[i] = m.tick()
        vel[i] = m.vel
        acc[i] = m.acc
        moving = moving or m.moving
    return moving

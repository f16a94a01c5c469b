"""Jog motion source: continuous jog with an engine-enforced time-to-live, incremental steps, soft limits."""

from __future__ import annotations

from console.engine.mover import AxisMover, tick_into

FAR_UNITS = 1.0e6   # continuous jog target before homing (no soft limits yet)


class JogSource:
    """Three AxisMovers. A continuous jog keeps going only while renewed before its deadline."""

    name = "jog"

    def __init__(self, profile, ref, homed):
        period_s = profile.period_s
        self.profile = profile
        self.homed = homed                          # the engine's list, read live
        self.movers = [AxisMover(ref[i], profile.accel, profile.decel, period_s) for i in range(3)]
        self.deadline_s = [None, None, None]        # continuous jog: stop after this engine time
        self.direction = [0, 0, 0]                  # continuous jog: its direction (renew checks it)
        self.limits = [(a.soft_min, a.soft_max) for a in profile.axes.values()]

    def _clamp(self, axis: int, target: float) -> tuple[float, bool]:
        if not self.homed[axis]:
            return target, False
        lo, hi = self.limits[axis]
        clamped = min(max(target, lo), hi)
        return clamped, clamped != target

    def continuous(self, axis: int, direction: int, speed_per_s: float, now_s: float, ttl_s: float) -> None:
        far = FAR_UNITS if direction > 0 else -FAR_UNITS
        target, _ = self._clamp(axis, far)
        mover = self.movers[axis]
        if (target - mover.pos) * direction < 0.0:
            target = mover.stopping_point()  # already past the limit: never jog further out
        mover.go(target, speed_per_s)
        self.deadline_s[axis] = now_s + ttl_s
        self.direction[axis] = direction

    def renew(self, axis: int, direction: int, speed_per_s: float, now_s: float, ttl_s: float) -> bool:
        """Extend the continuous jog of `axis` if it is still running in `direction` at that speed.

        What continuous() with the same arguments would do to a running jog (its target and speed
        are unchanged); False, changing nothing, when the jog is another one or has ended.
        """
        if self.deadline_s[axis] is None or self.direction[axis] != direction:
            return False
        if self.movers[axis].vmax != abs(speed_per_s):
            return False
        self.deadline_s[axis] = now_s + ttl_s
        return True

    def increment(self, axis: int, step: float, speed_per_s: float) -> bool:
        """Add a step to the axis's target; returns True when a soft limit cut it short."""
        mover = self.movers[axis]
        base = mover.target if self.deadline_s[axis] is None else mover.stopping_point()
        self.deadline_s[axis] = None
        target, clamped = self._clamp(axis, base + step)
        if (target - base) * step < 0.0:
            target = base                    # already past the limit: never jog further out
        mover.go(target, speed_per_s)
        return clamped

    def stop(self, axis: int | None = None) -> None:
        for i in range(3) if axis is None else (axis,):
            self.deadline_s[i] = None
            self.movers[i].stop()

    def shift(self, axis: int, delta: float) -> None:
        """Homing re-seated this axis's position: move the whole reference with it."""
        self.movers[axis].shift(delta)

    @property
    def moving(self) -> bool:
        return any(m.moving for m in self.movers)

    def tick(self, eng) -> bool:
        """Advance one sample into the engine's ref/vel/acc; False once every axis is at rest."""
        deadlines = self.deadline_s
        d0, d1, d2 = deadlines
        renewing = d0 is not None or d1 is not None or d2 is not None
        if renewing:
            now_s = eng.time_s
            if ((d0 is not None and now_s > d0) or (d1 is not None and now_s > d1)
                    or (d2 is not None and now_s > d2)):
                for i, deadline in enumerate(deadlines):
                    if deadline is not None and now_s > deadline:
                        deadlines[i] = None      # renewals stopped: the engine stops the axis
                        self.movers[i].stop()
                renewing = deadlines[0] is not None or deadlines[1] is not None or deadlines[2] is not None
        return tick_into(self.movers, eng) or renewing

    def finished(self, eng) -> None:
        pass

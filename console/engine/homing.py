"""Homing on the index pulse, LinuxCNC style: search the switch, back off it, latch the first index."""

from __future__ import annotations

from console.engine.mover import AxisMover, tick_into
from console.profile import AXES

SEARCH_MARGIN = 1.5      # search at most this many times the soft travel (plus one unit) for the switch
LATCH_REVS = 2.0         # the index must come within this many motor revolutions of the switch release


def _signed(delta: int, bits: int) -> int:
    """A raw counter difference taken into [-2^(bits-1), 2^(bits-1))."""
    mod = 1 << bits
    delta &= mod - 1
    return delta - mod if delta >= mod >> 1 else delta


class HomingSource:
    """Homes the axes of `order` one after the other. Phases per axis:

    search (toward the switch at search speed) -> stop -> backoff (away at latch
    speed until the switch releases; the index latch is armed there) -> latch
    (on at latch speed until the index latches; the position is re-seated so the
    index reads the home offset) -> stop -> final (move to the home offset).
    """

    name = "homing"

    def __init__(self, eng, order: list[int]):
        self.order = list(order)
        self.profile = eng.profile
        self.movers = [AxisMover(eng.ref[i], eng.profile.accel, eng.profile.decel, eng.period_s) for i in range(3)]
        self.axis = -1
        self.phase = ""
        self.release_raw = 0
        self.failed = ""
        self._next_axis(eng)

    # --- helpers ---
    def _ax(self):
        return self.profile.axes[AXES[self.axis]]

    def _set_phase(self, eng, phase: str) -> None:
        self.phase = phase
        eng.touch_text()

    def _next_axis(self, eng) -> None:
        if not self.order:
            self.axis, self.phase = -1, ""
            eng.touch_text()
            return
        self.axis = self.order.pop(0)
        eng.homed[self.axis] = False
        ax = self._ax()
        self.sign = 1.0 if ax.homing.search_vel > 0 else -1.0
        self.search_per_s = abs(ax.homing.search_vel) / 60.0
        self.latch_per_s = abs(ax.homing.latch_vel) / 60.0
        self.rev_units = ax.units_per_count * ax.counts_per_motor_rev
        m = self.movers[self.axis]
        if eng.reading is not None and eng.reading.home_switch[self.axis]:
            self._start_backoff(eng)        # already on the switch: back off first
        else:
            travel = (ax.soft_max - ax.soft_min) * SEARCH_MARGIN + 1.0
            m.go(m.pos + self.sign * travel, self.search_per_s)
            self._set_phase(eng, "search")

    def _start_backoff(self, eng) -> None:
        m = self.movers[self.axis]
        m.go(m.pos - self.sign * (self.rev_units * LATCH_REVS + 1.0), self.latch_per_s)
        self._set_phase(eng, "backoff")

    def _fail(self, eng, reason: str) -> None:
        self.failed = f"homing {AXES[self.axis]}: {reason}"
        for m in self.movers:
            m.stop()
        self.order = []
        self._set_phase(eng, "stopping")

    def shift(self, axis: int, delta: float) -> None:
        self.movers[axis].shift(delta)

    def stop(self) -> None:
        """Abort: decelerate, leave the axis unhomed."""
        self.order = []
        self.failed = self.failed or "aborted"
        for m in self.movers:
            m.stop()
        self.phase = "stopping"

    # --- per sample ---
    def tick(self, eng) -> bool:
        if self.axis >= 0:
            self._step_phase(eng, eng.reading)
        moving = tick_into(self.movers, eng)
        if self.phase == "stopping":
            return moving
        return self.axis >= 0

    def _step_phase(self, eng, rd) -> None:
        i, m = self.axis, self.movers[self.axis]
        phase = self.phase
        if phase == "search":
            if rd.home_switch[i]:
                m.stop()
                self._set_phase(eng, "search_stop")
            elif not m.moving:
                self._fail(eng, "home switch not found")
        elif phase == "search_stop":
            if not m.moving:
                self._start_backoff(eng)
        elif phase == "backoff":
            if not rd.home_switch[i]:
                eng.card.arm_index(i)
                self.release_raw = rd.counters[i]
                m.go(m.pos - self.sign * self.rev_units * LATCH_REVS, self.latch_per_s)
                self._set_phase(eng, "latch")
            elif not m.moving:
                self._fail(eng, "home switch does not release")
        elif phase == "latch":
            if rd.index_latched[i]:
                self._latch(eng, rd)
            elif not m.moving:
                self._fail(eng, "no index pulse after the switch released")
        elif phase == "latch_stop":
            if not m.moving:
                m.go(self._ax().homing.offset, self.search_per_s)
                self._set_phase(eng, "final")
        elif phase == "final":
            if not m.moving:
                self._done(eng)

    def _latch(self, eng, rd) -> None:
        i, ax, bits = self.axis, self._ax(), self.profile.counter_bits
        offset_counts = round(ax.homing.offset * ax.counts_per_unit)
        since_index = _signed(rd.counters[i] - rd.index_counts[i], bits)
        eng.rehome_axis(i, offset_counts + since_index)       # the index now reads the home offset
        gap_counts = abs(_signed(rd.index_counts[i] - self.release_raw, bits))
        cpr = ax.counts_per_motor_rev
        frac = (gap_counts % cpr) / cpr
        self.gap_units = gap_counts * ax.units_per_count
        self.ambiguous = frac < 0.25 or frac > 0.75
        self.movers[i].stop()
        self._set_phase(eng, "latch_stop")

    def _done(self, eng) -> None:
        i = self.axis
        eng.homed[i] = True
        name = AXES[i]
        gap = self.gap_units
        eng.emit("homed", f"{name} homed: index {gap:.5f} from the switch release",
                 axis=name, release_to_index=gap, ambiguous=self.ambiguous)
        if self.ambiguous:
            eng.emit("warning", f"{name}: the switch releases within a quarter revolution of the index "
                     f"({gap:.5f} of {self.rev_units:.5f} per rev); homing may land one revolution off: "
                     f"move the switch or its dog", axis=name)
        self._next_axis(eng)

    def finished(self, eng) -> None:
        if self.failed:
            # a failed search is reported, not latched: nothing is wrong with the machine itself
            eng.emit("message" if self.failed.endswith("aborted") else "warning", self.failed)
        elif all(eng.homed):
            eng.emit("message", "all axes homed")
        self.phase = ""
        eng.touch_text()

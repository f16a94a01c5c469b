"""Backlash wizard (§3.4.3): reverse until the table moves (up to a stated limit), then measure the lost motion."""

from __future__ import annotations

from typing import Any, Iterator

import numpy as np

from console.calibration.backlash_stats import (BacklashStats, backlash_from_runs, backlash_stats,
                                                first_motion, lost_motion)
from console.calibration.machine import (at_rest, axis_index, command, home, move_by, power_on, run_program,
                                         settle, table_reading, units_per_inch)
from console.calibration.wizard import Step, Wizard, WizardError

SENSE_UNITS_INCH = 0.0001     # the table "moved" once the sensor reads this far off (a dial division)
SETTLE_S = 0.3                # after the reference stops, the screw is still closing its following error
MAX_TRAVEL_INCH = 0.25        # default limit of the search for the gap, shown before anything moves
CARRY_INCH = 0.002            # the search stops once the table has come along this far


class BacklashWizard(Wizard):
    """Measure one axis's backlash N times, propose the mean, check the residual with compensation on.

    auto=True watches the table-side sensor (linear encoder or the simulated
    dial gauge) through a slow run in + and one in -; auto=False leaves the -
    run to the operator, who calls mark() when the dial gauge needle moves.
    The check runs a program through the planner, whose takeup moves are the
    engine's backlash compensation (jogs are not compensated).
    """

    name = "backlash"

    def __init__(self, client, profile, axis: str, *, repeats: int = 5, auto: bool = True,
                 max_travel: float | None = None, **kw):
        self.axis = axis
        self.i = axis_index(axis)
        self.repeats = repeats
        self.auto = auto
        self.per_inch = units_per_inch(profile)
        ax = profile.axes[axis]
        self.blu = ax.units_per_count
        # The gap is not known: step 1 reverses until the table moves, never further than this.
        self.max_travel = MAX_TRAVEL_INCH * self.per_inch if max_travel is None else float(max_travel)
        if not self.max_travel > 0:
            raise ValueError(f"the backlash search limit must be positive, got {self.max_travel:g}")
        self.carry = CARRY_INCH * self.per_inch
        self.found_gap: float | None = None   # screw travel from the reversal until the table moved
        self.travel = self.max_travel         # set from the found gap before the measuring runs
        self.run_feed = 1.0 * self.per_inch                       # units/min, the sensor's runs
        self.slow_feed = self.run_feed if auto else 0.2 * self.per_inch  # the reversal a person watches
        self.watching = False                 # a person is watching this run: keep it to wall-clock pace
        self.threshold = SENSE_UNITS_INCH * self.per_inch
        self.samples: list[float] = []
        self.counted: list[float] = []        # the seed's raw count: screw travel until the table moved
        self.residuals: list[float] = []
        self.stats: BacklashStats | None = None
        self.gauge = 0.0                      # live dial reading relative to the reversal (for the UI)
        self.has_sensor = True                # False: a real dial gauge the software cannot read
        self._marked = False
        super().__init__(client, profile, **kw)

    def build_steps(self) -> list[Step]:
        a, u = self.axis.upper(), self.profile.unit_name
        watch = "the sensor watches the table" if self.auto else "press M when the dial gauge needle moves"
        return [
            Step("Measure backlash",
                 f"{self._room_text()}{a} moves slowly + and then - until the table moves each way, at most "
                 f"{self.max_travel:.4f} {u} "
                 f"each way (the search limit); then {self.repeats} times + and back - by the gap found plus a "
                 f"margin ({self.slow_feed:g} {u}/min back); {watch}", self._measure),
            Step("Check with compensation on",
                 f"all axes home if not homed; then {a} runs a program of {2 * self.repeats + 1} slow moves "
                 f"back and forth (the travel of step 1, at most {self.max_travel:.4f} {u}) with the proposed "
                 f"backlash compensated", self._residual),
        ]

    def mark(self) -> None:
        """The operator saw the dial gauge needle move."""
        self._marked = True

    # --- measuring ---
    def _measure(self) -> Iterator[float]:
        yield from power_on(self.client)
        self._set_comp(False, self.profile.axes[self.axis].backlash)
        yield from self._make_room()
        if self.auto:
            yield from self._find_gap()
        for n in range(self.repeats):
            self.progress = f"reversal {n + 1} of {self.repeats}"
            if not self.auto and self.samples:      # the marks so far say how far the gap is
                self.travel = self._travel_for(max(self.samples))
            plus = yield from self._slow_run(+self.travel, self.run_feed)
            minus = yield from self._slow_run(-self.travel, self.slow_feed)
            if self.auto:
                value = self._value(plus, minus)
            else:
                value = self._marked_value(minus)
            self.samples.append(value)
            self.note(f"reversal {n + 1}: {value:.5f}")
        self.stats = backlash_stats(self.samples, self.blu)
        if not self.auto:        # the check's moves: the gap the operator marked, and a margin
            self.travel = self._travel_for(max(self.samples))

    def _slow_run(self, distance: float, feed: float) -> Iterator[float]:
        """Jog slowly by `distance`, recording screw (encoder) and table every sample.

        A run the operator watches (manual mode, the reversal) goes at wall-clock
        pace and stops soon after the mark: the rest of it would teach nothing.
        """
        motor, table, marks = [], [], []
        self._marked = False
        self.watching = not self.auto and distance < 0
        command(self.client, "set_jog_feed", feed=feed)
        command(self.client, "jog_increment", axis=self.axis, step=distance)
        limit = abs(distance) / (feed / 60.0) + 5.0
        stopped = False
        waited, period = 0.0, self.profile.period_s
        rest_left = SETTLE_S
        while True:
            status = self.client.status()
            if status.fault:
                raise WizardError(f"fault while measuring: {status.fault}")
            motor.append(status.machine_pos[self.i])
            table.append(self._table(status))
            marks.append(self._marked)
            self.gauge = table[-1] - table[0] if self.has_sensor else 0.0
            if self.watching and self._marked and not stopped:
                command(self.client, "jog_stop", axis=self.axis)
                stopped = True
            if at_rest(status) and waited > 0.0:
                rest_left -= period           # the screw still closes its following error: keep recording
                if rest_left <= 0.0:
                    break
            if waited > limit:
                raise WizardError(f"{self.axis} did not finish its move")
            yield period
            waited += period
        self.watching = False
        return np.array(motor), np.array(table), np.array(marks)

    def _room_target(self) -> tuple[float, float] | None:
        """(from, to) when a homed axis is too near a soft limit for the search both ways, else None."""
        status = self.client.status()
        if not status.homed[self.i]:
            return None                          # unhomed jogs are not bounded by the soft limits
        ax = self.profile.axes[self.axis]
        room = 1.5 * self.max_travel
        pos = status.machine_pos[self.i]
        target = min(max(pos, ax.soft_min + room), ax.soft_max - room)
        return (pos, target) if abs(target - pos) > 1e-9 else None

    def _room_text(self) -> str:
        move = self._room_target()
        return "" if move is None else f"{self.axis.upper()} first moves to {move[1]:.4f} (room to search); then "

    def _make_room(self) -> Iterator[float]:
        """A homed axis near a soft limit first moves inside by the search limit and a margin, so both runs fit."""
        move = self._room_target()
        if move is not None:
            pos, target = move
            self.note(f"{self.axis} moves to {target:.4f} first: room for the search both ways")
            yield from move_by(self.client, self.axis, target - pos, self.profile.jog_feed)

    def _find_gap(self) -> Iterator[float]:
        """Reverse until the table moves: + first (the gap may be on either side), then - for the gap.

        Sets the travel of the measuring runs: the gap, a margin to carry the
        table (the estimate needs samples with it moving), at most the limit.
        """
        self.progress = "searching for the gap: + until the table moves"
        yield from self._search(+1)
        self.progress = "searching for the gap: - until the table moves"
        gap = yield from self._search(-1)
        self.found_gap = gap
        self.travel = self._travel_for(gap)
        self.note(f"table moved after {gap:.5f} {self.profile.unit_name} of reversal: "
                  f"measuring runs of {self.travel:.5f}")

    def _travel_for(self, gap: float) -> float:
        """Runs long enough to cross the gap and then carry the table a while, within the limit."""
        return min(gap + max(0.02 * self.per_inch, 0.5 * gap), self.max_travel)

    def _search(self, direction: int) -> Iterator[float]:
        """Jog toward `direction` until the table has come along by `carry`; the screw travel before it did."""
        motor, table = [], []
        command(self.client, "set_jog_feed", feed=self.run_feed)
        command(self.client, "jog_increment", axis=self.axis, step=direction * self.max_travel)
        limit = self.max_travel / (self.run_feed / 60.0) + 5.0
        waited, period, stopped_at = 0.0, self.profile.period_s, None
        while True:
            status = self.client.status()
            if status.fault:
                raise WizardError(f"fault while searching for the gap: {status.fault}")
            motor.append(status.machine_pos[self.i])
            table.append(self._table(status))
            if stopped_at is None and (table[-1] - table[0]) * direction >= self.carry:
                command(self.client, "jog_stop", axis=self.axis)
                stopped_at = len(table) - 1
            if at_rest(status) and waited > 0.0:
                break
            if waited > limit:
                raise WizardError(f"{self.axis} did not finish its move")
            yield period
            waited += period
        if stopped_at is None:
            raise WizardError(f"the table did not move within {self.max_travel:.4f} {self.profile.unit_name} of "
                              f"reversing {self.axis.upper()}: the backlash is larger than the search limit "
                              "(raise it), or the sensor is not on this axis")
        yield from settle(self.client, SETTLE_S)
        t = np.array(table)
        start = first_motion(t, self.threshold, direction)
        return max(0.0, lost_motion(motor[start] - motor[0], t[start] - t[0]))

    def _value(self, plus, minus) -> float:
        m, t, _ = minus
        start = first_motion(t, self.threshold, -1)
        if start is not None:
            self.counted.append(lost_motion(m[start] - m[0], t[start] - t[0]))
        try:
            return backlash_from_runs(plus[:2], minus[:2], self.threshold)
        except ValueError as exc:
            raise WizardError(str(exc)) from None

    def _marked_value(self, minus) -> float:
        m, t, marks = minus
        hit = np.flatnonzero(marks)
        if len(hit) == 0:
            raise WizardError("no mark: press M when the dial gauge needle moves")
        k = int(hit[0])
        # a gauge the software cannot read: the seed's plain count from the reversal to the mark
        table_travel = t[k] - t[0] if self.has_sensor else 0.0
        return lost_motion(m[k] - m[0], table_travel)

    def _table(self, status) -> float:
        """The table-side reading; in manual mode a card without one is fine (the operator watches)."""
        value = status.table_pos[self.i]
        if value is None or value != value:
            if self.auto:
                table_reading(status, self.axis)       # raises: auto needs a sensor
            self.has_sensor = False
            return float("nan")
        return float(value)

    # --- checking with compensation on ---
    def _residual(self) -> Iterator[float]:
        if self.stats is None:
            raise WizardError("measure first")
        if not self.has_sensor:
            self.note("no table-side sensor: the residual is not measured (check it on the dial gauge)")
            return
        yield from power_on(self.client)
        self.progress = "homing"
        yield from home(self.client, self.profile.homing_order)
        self.progress = f"{2 * self.repeats + 1} moves with the proposal compensated"
        self._set_comp(True, self.stats.proposal)
        runs = yield from self._program_runs()
        # the first move starts from an unknown side of the gap: leave it out
        plus = [r for d, r in runs[1:] if d > 0]
        minus = [r for d, r in runs[1:] if d < 0]
        for p, m in zip(plus, minus):
            try:
                self.residuals.append(abs(backlash_from_runs(p, m, self.threshold)))
            except ValueError as exc:
                raise WizardError(str(exc)) from None
        self.note(f"residual lost motion {max(self.residuals):.6f}")

    def _program_runs(self) -> Iterator[float]:
        """Run back-and-forth G1 moves through the planner; per move (direction, (dro, table))."""
        status = self.client.status()
        ax = self.profile.axes[self.axis]
        p0 = status.commanded_pos[self.i]
        first = 1 if p0 + self.travel <= ax.soft_max else -1
        lines, dirs, pos = ["G90"], {}, p0
        for k in range(2 * self.repeats + 1):
            d = first if k % 2 == 0 else -first
            pos += d * self.travel
            lines.append(f"G1 {self.axis.upper()}{pos:.6f} F{self.slow_feed:g}")
            dirs[len(lines)] = d
        lines.append("M2")
        timeout = (2 * self.repeats + 1) * (self.travel / (self.slow_feed / 60.0) + 5.0)
        seen = yield from run_program(self.client, self.profile, lines, set(dirs), "backlash check", timeout)
        return [(dirs[line], (np.array([s.machine_pos[self.i] for s in rows]),
                              np.array([table_reading(s, self.axis) for s in rows])))
                for line, rows in sorted(seen.items())]

    def _set_comp(self, enabled: bool, backlash: float) -> None:
        """Runtime backlash settings for a step; cancel puts the profile's back."""
        command(self.client, "set_axis", axis=self.axis, backlash=backlash)
        command(self.client, "set_backlash_comp", enabled=enabled)
        original = self.profile.axes[self.axis].backlash
        comp_on = self.profile.backlash_mode != "none"
        self.on_cancel(lambda: (self.client.command("set_axis", axis=self.axis, backlash=original),
                                self.client.command("set_backlash_comp", enabled=comp_on)))

    # --- results ---
    def updates(self) -> dict[str, Any]:
        return {f"axes.{self.axis}.backlash": self.stats.proposal} if self.stats else {}

    def result(self) -> dict[str, Any]:
        s = self.stats
        return {
            "axis": self.axis,
            "backlash": round(s.proposal, 6) if s else None,
            "spread": round(s.spread, 6) if s else None,
            "samples": s.samples if s else 0,
            "residual": round(max(self.residuals), 6) if self.residuals else None,
        }

    def details(self) -> dict[str, Any]:
        """More than the JSON contract: every sample, the raw counts, the mean."""
        return {"mean": self.stats.mean if self.stats else None, "found_gap": self.found_gap,
                "search_limit": self.max_travel, "values": self.samples,
                "counted": self.counted, "residuals": self.residuals}

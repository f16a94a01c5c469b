"""Leadscrew pitch-map wizard (§4.4): with the linear encoder, traverse both ways, map and re-check the error."""

from __future__ import annotations

import math
from typing import Any, Iterator

import numpy as np

from console.calibration.machine import (axis_index, command, home, power_on, run_program, table_reading,
                                         units_per_inch)
from console.calibration.pitch_table import PitchTable, build_table, peak_error, points
from console.calibration.textplot import plot_lines
from console.calibration.wizard import Step, Wizard, WizardError

DWELL_S = 0.3            # at each point: the loop settles, then the last sample is read
SAFE_Z_INCH = 0.1        # a traverse of X or Y runs with Z at least this far below its top (the soft maximum)


class PitchWizard(Wizard):
    """Rotary-versus-table error at N points in both directions -> forward/reverse trims -> residual."""

    name = "pitch"

    def __init__(self, client, profile, axis: str = "x", *, start: float | None = None, end: float | None = None,
                 spacing: float | None = None, **kw):
        self.axis = axis
        self.i = axis_index(axis)
        per_inch = units_per_inch(profile)
        ax = profile.axes[axis]
        self.margin = max(0.1 * per_inch, 3.0 * ax.backlash)        # approach run before the first point
        self.spacing = 0.1 * per_inch if spacing is None else spacing
        # default span: the soft range less the approach margin, on whole multiples of the spacing
        grid = self.spacing
        self.start = math.ceil((ax.soft_min + self.margin) / grid - 1e-9) * grid if start is None else start
        self.end = math.floor((ax.soft_max - self.margin) / grid + 1e-9) * grid if end is None else end
        self.feed = profile.jog_feed
        # The table traverses its whole travel: a tool left at cut depth would plough through the work.
        # The operator's yes to the step is consent to raise Z first (never lower it).
        self.safe_z = profile.axes["z"].soft_max - SAFE_Z_INCH * per_inch if axis != "z" else None
        if not self.end - self.start >= self.spacing > 0:
            raise ValueError(f"pitch map from {self.start:g} to {self.end:g} every {self.spacing:g}: "
                             "the end must be at least one spacing above the start")
        self.nodes = points(self.start, self.end, self.spacing)
        self.check = points(self.start, self.end, self.spacing / 2.0)   # nodes and the midpoints between
        self.table: PitchTable | None = None
        self.ref_error = 0.0
        self.err_before: tuple[np.ndarray, np.ndarray] | None = None
        self.err_after: tuple[np.ndarray, np.ndarray] | None = None
        super().__init__(client, profile, **kw)

    def build_steps(self) -> list[Step]:
        a, u = self.axis.upper(), self.profile.unit_name
        span = f"{self.start:g}..{self.end:g} {u}"
        raise_z = (f"Z rises to Z{self.safe_z:g} first if it is lower (a safe height above the work), then "
                   if self.safe_z is not None else "")
        return [
            Step("Traverse both ways without a map",
                 f"{raise_z}{a} homes if needed, then moves over {span} in + and back in -, stopping at "
                 f"{len(self.nodes)} points, at {self.feed:g} {u}/min", self._measure),
            Step("Apply the map and re-measure",
                 f"{a} moves over {span} again in both directions with the new map, stopping at "
                 f"{len(self.check)} points (nodes and midpoints)", self._verify),
        ]

    def _traverse(self, where: np.ndarray) -> Iterator[float]:
        """Table-minus-command error at each point, approached in + and then in -, as one program.

        A program (not jogs) so the planner's backlash compensation acts, as it
        will when parts are cut. The targets are the nominal points: whatever
        pitch map the engine holds (none, or the new table) is applied by the
        engine to the servo reference, as it will be when cutting.
        """
        letter = self.axis.upper()
        lines, stops = ["G90"], {}
        if self.safe_z is not None and self.client.status().commanded_pos[2] < self.safe_z - 1e-9:
            lines.append(f"G1 Z{self.safe_z:.6f} F{self.feed:g}")     # up first, alone, before the table moves
        for direction, order in ((1, where), (-1, where[::-1])):
            lines.append(f"G1 {letter}{order[0] - direction * self.margin:.6f} F{self.feed:g}")
            for p in order:
                lines.append(f"G1 {letter}{p:.6f}")
                lines.append(f"G4 P{DWELL_S:g}")
                stops[len(lines)] = (direction, p)
        lines.append("M2")
        timeout = 2.0 * len(where) * (DWELL_S + self.spacing / (self.feed / 60.0) + 1.0) + 60.0
        self.progress = f"traverse over {len(where)} points, + then -"
        seen = yield from run_program(self.client, self.profile, lines, set(stops), "pitch traverse", timeout)
        err = {1: {}, -1: {}}
        for line, (direction, p) in stops.items():
            rows = seen[line]
            if not rows:
                raise WizardError(f"no reading at {p:g}")
            err[direction][p] = table_reading(rows[-1], self.axis) - p   # the last sample of the dwell
        return (np.array([err[1][p] for p in where]), np.array([err[-1][p] for p in where]))

    def _measure(self) -> Iterator[float]:
        yield from power_on(self.client)
        yield from home(self.client, self.profile.homing_order)
        table_reading(self.client.status(), self.axis)             # fails early without a sensor
        command(self.client, "set_axis", axis=self.axis, pitch_map=[])
        original = [[p.pos, p.fwd, p.rev] for p in self.profile.axes[self.axis].pitch_map]
        self.on_cancel(lambda: self.client.command("set_axis", axis=self.axis, pitch_map=original))
        fwd, rev = yield from self._traverse(self.nodes)
        self.err_before = (fwd, rev)
        self.ref_error = float(fwd[0])
        self.table = build_table(self.nodes, fwd, rev)
        self.note(f"peak error without a map {self.peak_before:.5f}")

    def _verify(self) -> Iterator[float]:
        if self.table is None:
            raise WizardError("measure first")
        command(self.client, "set_axis", axis=self.axis, pitch_map=self.table.rows())
        fwd, rev = yield from self._traverse(self.check)
        self.err_after = (fwd, rev)
        self.note(f"peak error with the map {self.peak_after:.5f}")

    @property
    def peak_before(self) -> float | None:
        return None if self.err_before is None else peak_error(np.r_[self.err_before], self.ref_error)

    @property
    def peak_after(self) -> float | None:
        return None if self.err_after is None else peak_error(np.r_[self.err_after], self.ref_error)

    # --- results ---
    def updates(self) -> dict[str, Any]:
        return {f"axes.{self.axis}.pitch_map": self.table.rows()} if self.table else {}

    def result(self) -> dict[str, Any]:
        before, after = self.peak_before, self.peak_after
        return {
            "axis": self.axis,
            "points": len(self.nodes),
            "spacing": self.spacing,
            "peak_error_before": round(before, 7) if before is not None else None,
            "peak_error_after": round(after, 7) if after is not None else None,
            "reduction": round(before / after, 2) if before and after else None,
            "pitch_map": self.table.rows() if self.table else [],
        }

    def error_plots(self, width: int = 60, height: int = 10) -> list[str]:
        """Text plots of the error before and with the map, forward and reverse, less the reference error."""
        out: list[str] = []
        for label, err, where in (("before", self.err_before, self.nodes),
                                  ("with the map", self.err_after, self.check)):
            if err is not None:
                series = {"forward": err[0] - self.ref_error, "reverse": err[1] - self.ref_error}
                out += plot_lines(where, series, width=width, height=height, x_label=self.profile.unit_name,
                                  y_label=f"error {label}")
        return out

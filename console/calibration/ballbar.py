"""Virtual ballbar (ISO 230-4 circular test, as a Renishaw QC20 runs it): a circle CW then CCW, fitted.

The table runs the circle as a program (the planner's backlash compensation
acts, as when cutting), a quarter-circle lead-in and lead-out at feed on the
same circle so the recorded 360 degrees run at constant speed. Every sample of
the full circle is recorded from the table-side sensor (the linear encoder:
what a ballbar sees) or from the encoders (the loop's own view).
"""

from __future__ import annotations

import math
from typing import Any, Iterator

import numpy as np

from console.calibration.ballbar_fit import BallbarReport, RunFit, combine, fit_run
from console.calibration.machine import axis_index, home, power_on, run_program, units_per_inch
from console.calibration.wizard import Step, Wizard, WizardError

PLANES = {"XY": ("x", "y", "G17", "IJ"), "XZ": ("x", "z", "G18", "IK"), "YZ": ("y", "z", "G19", "JK")}
SOURCES = ("linear_encoder", "encoder")
FIXES = {
    "backlash": "calibrate backlash (per axis) and keep backlash compensation on",
    "reversal_spike": "calibrate pid (friction: FF1) or a slower backlash takeup; check the gibs",
    "servo_mismatch_ms": "calibrate gains (match the axes' velocity gains)",
    "scale_mismatch": "calibrate pitch (leadscrew pitch map) on the longer-reading axis",
    "squareness": "no wizard: a mechanical alignment (gibs, column, saddle)",
    "circularity": "the sum of the above: fix the largest first",
}


class BallbarWizard(Wizard):
    """Two circles of `radius` about `centre` in `plane` at `feed`: clockwise, then counter-clockwise."""

    name = "ballbar"

    def __init__(self, client, profile, *, plane: str = "XY", radius: float | None = None,
                 feed_per_min: float | None = None, centre: tuple[float, float] | None = None,
                 source: str = "linear_encoder", **kw):
        plane = plane.upper()
        if plane not in PLANES:
            raise ValueError(f"plane {plane!r}: expected one of {', '.join(PLANES)}")
        if source not in SOURCES:
            raise ValueError(f"source {source!r}: expected one of {', '.join(SOURCES)}")
        self.plane = plane
        self.a1, self.a2, self.gplane, self.letters = PLANES[plane]
        per_inch = units_per_inch(profile)
        self.radius = 1.0 * per_inch if radius is None else float(radius)
        self.feed = 0.5 * profile.max_feed if feed_per_min is None else float(feed_per_min)
        self.source = source
        axes = [profile.axes[a] for a in (self.a1, self.a2)]
        self.centre = tuple(0.5 * (ax.soft_min + ax.soft_max) for ax in axes) if centre is None else \
            (float(centre[0]), float(centre[1]))
        self._check_fits(axes)
        self.runs: dict[str, RunFit] = {}
        self.report: BallbarReport | None = None
        super().__init__(client, profile, save=False, **{k: v for k, v in kw.items() if k != "save"})

    def _check_fits(self, axes) -> None:
        if not self.radius > 0 or not self.feed > 0:
            raise ValueError("the radius and the feed must be positive")
        if self.feed > self.profile_max_feed(axes):
            raise ValueError(f"feed {self.feed:g} is above the machine's {self.profile_max_feed(axes):g}/min")
        for ax, c in zip(axes, self.centre):
            if c - self.radius < ax.soft_min or c + self.radius > ax.soft_max:
                raise ValueError(f"a circle of radius {self.radius:g} about {c:g} leaves {ax.name.upper()}'s soft "
                                 f"limits {ax.soft_min:g}..{ax.soft_max:g}")

    @staticmethod
    def profile_max_feed(axes) -> float:
        limits = [ax.max_feed for ax in axes if ax.max_feed > 0]
        return min(limits) if limits else math.inf

    def build_steps(self) -> list[Step]:
        u = self.profile.unit_name
        where = (f"{self.a1.upper()}{self.a2.upper()} circle of radius {self.radius:g} {u} about "
                 f"{self.a1.upper()}{self.centre[0]:g} {self.a2.upper()}{self.centre[1]:g} at {self.feed:g} {u}/min")
        first = f"all axes home if not homed; the table moves to the circle and runs a {where}"
        return [Step("Clockwise circle", f"{first}, clockwise (with a quarter turn in and out)",
                     lambda: self._circle("cw")),
                Step("Counter-clockwise circle", f"the same {where}, counter-clockwise", lambda: self._circle("ccw"))]

    # --- measuring ---
    def _circle(self, label: str) -> Iterator[float]:
        yield from power_on(self.client)
        self.progress = "homing"
        yield from home(self.client, self.profile.homing_order)
        self.progress = f"{label.upper()} circle"
        lines, watch = self._program(label)
        seconds = 1.5 * 2.0 * math.pi * self.radius / (self.feed / 60.0) + 120.0
        seen = yield from run_program(self.client, self.profile, lines, {watch}, f"ballbar {label}", seconds)
        rows = seen[watch]
        if len(rows) < 50:
            raise WizardError(f"the {label} circle gave only {len(rows)} samples")
        i1, i2 = axis_index(self.a1), axis_index(self.a2)
        p1, p2 = self._points(rows, i1), self._points(rows, i2)
        fit = fit_run(p1, p2, self.centre, self.radius)
        self.runs["ccw" if fit.direction > 0 else "cw"] = fit     # by the sense seen in the plane's coordinates
        if len(self.runs) == 2:
            self.report = combine(self.runs["ccw"], self.runs["cw"], self.radius, self.feed)
        self.note(f"{label}: circularity {fit.circularity:.6f} {self.profile.unit_name}")

    def _points(self, rows, i: int) -> np.ndarray:
        if self.source == "encoder":
            return np.array([s.machine_pos[i] for s in rows])
        values = [s.table_pos[i] for s in rows]
        if any(v is None for v in values):
            raise WizardError(f"no linear encoder on {'xyz'[i].upper()}: use the encoder source")
        return np.array(values, float)

    def _program(self, label: str) -> tuple[list[str], int]:
        """G-code for one run and the line of its full circle: lead-in quarter, 360 degrees, lead-out quarter."""
        c1, c2 = self.centre
        r, l1, l2 = self.radius, self.a1.upper(), self.a2.upper()
        i_word, j_word = self.letters
        arc = "G2" if label == "cw" else "G3"
        # the sense in the (first, second) axis coordinates: G18 arcs turn as seen from +Y, in Z-X
        sense = (1.0 if label == "ccw" else -1.0) * (-1.0 if self.gplane == "G18" else 1.0)
        before = (c1 + r * math.cos(-sense * math.pi / 2), c2 + r * math.sin(-sense * math.pi / 2))
        after = (c1 + r * math.cos(sense * math.pi / 2), c2 + r * math.sin(sense * math.pi / 2))
        start = (c1 + r, c2)
        f = f"F{self.feed:g}"

        def to(p):
            return f"{l1}{p[0]:.6f} {l2}{p[1]:.6f}"

        def centre_from(p):
            return f"{i_word}{c1 - p[0]:.6f} {j_word}{c2 - p[1]:.6f}"
        lines = ["G90 G21" if self.profile.units == "mm" else "G90 G20", self.gplane,
                 f"G1 {to(before)} {f}",
                 f"{arc} {to(start)} {centre_from(before)} {f}",
                 f"{arc} {to(start)} {centre_from(start)} {f}",
                 f"{arc} {to(after)} {centre_from(start)} {f}",
                 "M2"]
        return lines, 5

    # --- results ---
    def result(self) -> dict[str, Any]:
        rep = self.report
        if rep is None:
            return {}
        a1, a2 = self.a1, self.a2
        return {
            "plane": self.plane, "radius": self.radius, "feed_per_min": self.feed,
            "circularity": round(rep.circularity, 7),
            "backlash": {a1: round(rep.backlash[0], 7), a2: round(rep.backlash[1], 7)},
            "reversal_spike": {a1: round(rep.reversal_spike[0], 7), a2: round(rep.reversal_spike[1], 7)},
            "servo_mismatch_ms": round(rep.servo_mismatch_ms, 4),
            "squareness": round(rep.squareness_urad, 2),
            "scale_mismatch": {a1: round(rep.scale_mismatch_ppm[0], 1), a2: round(rep.scale_mismatch_ppm[1], 1)},
            "source": self.source,
        }

    def findings(self) -> list[tuple[str, str, str]]:
        """(finding, value text, the wizard that fixes it) for the text report and the screen."""
        rep = self.report
        if rep is None:
            return []
        u = self.profile.unit_name
        a1, a2 = self.a1.upper(), self.a2.upper()
        return [
            ("circularity", f"{rep.circularity:.5f} {u}", FIXES["circularity"]),
            ("radial deviation", f"{rep.radial_deviation[0]:+.5f} .. {rep.radial_deviation[1]:+.5f} {u}",
             FIXES["circularity"]),
            ("backlash", f"{a1} {rep.backlash[0]:+.5f}  {a2} {rep.backlash[1]:+.5f} {u}", FIXES["backlash"]),
            ("reversal spike", f"{a1} {rep.reversal_spike[0]:+.5f}  {a2} {rep.reversal_spike[1]:+.5f} {u}",
             FIXES["reversal_spike"]),
            ("servo mismatch", f"{rep.servo_mismatch_ms:+.3f} ms ({a1} lags {a2} when > 0)",
             FIXES["servo_mismatch_ms"]),
            ("squareness", f"{rep.squareness_urad:+.1f} um/m", FIXES["squareness"]),
            ("scale mismatch", f"{a1} {rep.scale_mismatch_ppm[0]:+.1f}  {a2} {rep.scale_mismatch_ppm[1]:+.1f} ppm",
             FIXES["scale_mismatch"]),
        ]

    def polar_text(self, width: int = 61, height: int = 25) -> list[str]:
        from console.calibration.textplot import polar_plot
        series = {label: (run.theta, run.dr) for label, run in sorted(self.runs.items())}
        return polar_plot(series, width=width, height=height, unit=self.profile.unit_name)

"""The seed's chapter 4 accuracy tests (Tables 4.1-4.8) repeated on the simulated mill.

Each test is one program on a fresh simulated mill at rest: a single-axis
line (following error, overshoot), a line at an angle in a plane (linear
contour error), or a full circle (circular contour error). As in the seed's
software test (§4.3) the controller alone is judged: the planner runs with
backlash compensation off and contour errors and overshoot are taken on the
true motor-side position (the template test the seed likens its software
test to), so neither the plant's backlash nor the encoder's one-count
quantising of the measurement enters them. The worst encoder-based values
(the seed's own measurement) are kept beside them. Following error is the
controller's own: reference minus encoder count. All figures are in 1e-4 in,
whatever the profile's units.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from console.gcode.canon import Block, Kind, Plane, blocks_to_array
from console.offline import seed_tables as seed
from console.offline.contour import radial_error, signed_line_error
from console.offline.runner import make_planner, simulate
from console.profile import AXES

PLANE_PAIRS = {"XY": (0, 1), "XZ": (0, 2), "YZ": (1, 2)}
PLANE_CODES = {"XY": Plane.XY, "XZ": Plane.XZ, "YZ": Plane.YZ}
LINE_IN = 0.6              # test move length: reaches 24 in/min with 1.1 s at constant speed
STEADY_AFTER_S = 0.15      # skip ~5 closed-loop time constants after reaching speed
SETTLE_S = 0.4


@dataclass
class AccuracyReport:
    ff: bool
    dac_error_feedback: bool = True
    following_error: list[dict] = field(default_factory=list)   # + per-axis "axes" for the text table
    overshoot: list[dict] = field(default_factory=list)
    linear: dict = field(default_factory=dict)
    circular: dict = field(default_factory=dict)
    circular_mean: dict = field(default_factory=dict)   # plane -> speed -> radius -> mean radial error
    encoder_worst: dict = field(default_factory=dict)   # "linear"/"circular" -> plane -> [min, max] from encoders

    def to_json(self) -> dict:
        """Exactly the `accuracy --json` object of issue 5 (every number in 1e-4 in)."""
        return {"following_error": [{k: r[k] for k in ("speed_ipm", "theory", "measured", "seed")}
                                    for r in self.following_error],
                "overshoot": [{k: r[k] for k in ("speed_ipm", "measured", "seed")} for r in self.overshoot],
                "linear": self.linear, "circular": self.circular}


class Bench:
    """Runs one test program on a fresh mill and returns its trace, in 1e-4 in where it matters."""

    def __init__(self, profile, ff: bool, planner_factory=None, dac_error_feedback=True):
        self.profile = dataclasses.replace(profile, backlash_mode="none")
        self.ff = ff
        self.dac_error_feedback = dac_error_feedback
        self.planner_factory = planner_factory or make_planner
        self.units_per_in = 25.4 if profile.units == "mm" else 1.0
        self.to_e4 = 1e4 / self.units_per_in
        self.middle = np.array([0.5 * (profile.axes[a].soft_min + profile.axes[a].soft_max) for a in AXES])

    def run(self, blocks, start):
        planner = self.planner_factory(self.profile, blocks, tuple(start))
        res = simulate(self.profile, blocks, start=tuple(start), ff=self.ff, trace=True, planner=planner,
                       settle_s=SETTLE_S, contour_source="motor", estimate=False,
                       dac_error_feedback=self.dac_error_feedback)
        return res.trace

    def feed(self, speed_ipm: float) -> float:
        return speed_ipm * self.units_per_in


def run_accuracy(profile, *, ff=False, speeds=seed.SPEEDS_IPM, angles=seed.ANGLES_DEG, radii=seed.RADII_IN,
                 planes=seed.PLANES, planner_factory=None, progress=None, dac_error_feedback=True) -> AccuracyReport:
    bench = Bench(profile, ff, planner_factory, dac_error_feedback)
    report = AccuracyReport(ff, dac_error_feedback)
    for speed in speeds:
        fe, over = following_and_overshoot(bench, speed)
        report.following_error.append(fe)
        report.overshoot.append(over)
        _tick(progress, f"following error {speed} in/min")
    for plane in planes:
        cells = {str(s): {str(a): linear_range(bench, plane, s, a) for a in angles} for s in speeds}
        report.linear[plane] = {s: {a: c[0] for a, c in row.items()} for s, row in cells.items()}
        report.encoder_worst.setdefault("linear", {})[plane] = _worst(c[1] for row in cells.values()
                                                                      for c in row.values())
        _tick(progress, f"linear {plane}")
    for plane in planes:
        report.circular[plane], report.circular_mean[plane] = {}, {}
        for s in speeds:
            cells = {_radius_key(r): circular_range(bench, plane, s, r) for r in radii}
            report.circular[plane][str(s)] = {k: c[0] for k, c in cells.items()}
            report.circular_mean[plane][str(s)] = {k: c[1] for k, c in cells.items()}
            enc = report.encoder_worst.setdefault("circular", {})
            enc[plane] = _worst([enc.get(plane, [0.0, 0.0])] + [c[2] for c in cells.values()])
        _tick(progress, f"circular {plane}")
    return report


def following_and_overshoot(bench: Bench, speed_ipm: float) -> tuple[dict, dict]:
    """Table 4.1 and 4.2 for one speed: a +LINE_IN move of each axis alone."""
    prof = bench.profile
    v = bench.feed(speed_ipm) / 60.0
    per_axis, overshoot = {}, {}
    for i, a in enumerate(AXES):
        start = bench.middle.copy()
        end = start.copy()
        end[i] += LINE_IN * bench.units_per_in
        tr = bench.run(_line(end, bench.feed(speed_ipm)), start)
        ferr = tr.following_error[:, i]
        per_axis[a] = round(float(ferr[_steady(tr.ref[:, i], v, prof.sample_hz)].mean()) * bench.to_e4, 2)
        done = np.flatnonzero(tr.ref[:, i] == end[i])
        past = tr.motor[done, i] - end[i] if done.size else np.zeros(1)
        overshoot[a] = round(max(0.0, float(past.max())) * bench.to_e4, 2)
    kt = {a: prof.axis_model(a).loop_gain_per_s for a in AXES}
    theory = round(v / kt["x"] * bench.to_e4, 2)
    fe = {"speed_ipm": speed_ipm, "theory": theory,
          "measured": round(sum(per_axis.values()) / 3.0, 2),
          "seed": seed.FOLLOWING_ERROR.get(speed_ipm, (None, None))[1], "axes": per_axis,
          "theory_axes": {a: round(v / kt[a] * bench.to_e4, 2) for a in AXES}}
    over = {"speed_ipm": speed_ipm, "measured": max(overshoot.values()),
            "seed": seed.OVERSHOOT.get(speed_ipm), "axes": overshoot}
    return fe, over


def linear_range(bench: Bench, plane: str, speed_ipm: float, angle_deg: float):
    """Tables 4.3-4.5: range of the signed perpendicular error over a move at an angle in a plane.

    Returns ([min, max] on the true position, [min, max] on the encoders).
    """
    i, j = PLANE_PAIRS[plane]
    start = bench.middle.copy()
    end = start.copy()
    length = LINE_IN * bench.units_per_in
    end[i] += length * math.cos(math.radians(angle_deg))
    end[j] += length * math.sin(math.radians(angle_deg))
    end[i] = start[i] if abs(end[i] - start[i]) < 1e-12 else end[i]
    tr = bench.run(_line(end, bench.feed(speed_ipm)), start)
    err = signed_line_error(tr.motor, start, end, (i, j))
    enc = signed_line_error(tr.actual, start, end, (i, j))
    return _range(err * bench.to_e4), _range(enc * bench.to_e4)


def circular_range(bench: Bench, plane: str, speed_ipm: float, radius_in: float):
    """Tables 4.6-4.8: range of the radial error over a full counter-clockwise circle.

    Also returns the mean radial error over the middle half of the circle:
    the radius shrink of the loop, about r*(omega/Kt)^2/2 for a first-order loop,
    and the encoder-based range.
    """
    i, j = PLANE_PAIRS[plane]
    r = radius_in * bench.units_per_in
    center = bench.middle.copy()
    start = center.copy()
    start[i] += r
    block = Block(Kind.ARC, 1, end=tuple(start), center=tuple(center), plane=PLANE_CODES[plane], direction=1,
                  turns=1, feed=bench.feed(speed_ipm))
    blocks = blocks_to_array([block])
    tr = bench.run(blocks, start)
    err = radial_error(tr.motor, blocks[0], start) * bench.to_e4
    enc = radial_error(tr.actual, blocks[0], start) * bench.to_e4
    on_arc = np.flatnonzero(tr.block_index == 0)
    n = on_arc.size
    middle = err[on_arc[n // 4: 3 * n // 4]] if n >= 4 else err
    return _range(err), round(float(middle.mean()), 2), _range(enc)


def sampled_loop_shrink_e4(profile, plane: str, speed_ipm: float, radius_in: float) -> float:
    """r*(1 - |H|) for the sampled loop actually run: ZOH drive Kt/(s(1+tau s)), PD of eq. 2.8,
    reference one sample ahead; nominal gains, mean of the plane's two axes; in 1e-4 in."""
    omega = speed_ipm / 60.0 / radius_in
    out = []
    for a in (AXES[k] for k in PLANE_PAIRS[plane]):
        m, pid, ts = profile.axis_model(a), profile.axes[a].pid, profile.period_s
        kt, tau = m.loop_gain_per_s / pid.kp if pid.kp else m.kt_per_s, m.tau_s
        e = math.exp(-ts / tau)
        z = complex(math.cos(omega * ts), math.sin(omega * ts))
        g = kt * ((ts - tau * (1 - e)) * z + (tau * (1 - e) - e * ts)) / ((z - 1) * (z - e))
        c = pid.kp + pid.kd / ts * (1 - 1 / z)
        out.append(radius_in * (1 - abs(z * g * c / (1 + g * c))) * 1e4)
    return sum(out) / len(out)


def radius_shrink_theory_e4(profile, plane: str, speed_ipm: float, radius_in: float) -> float:
    """r*(omega/K)^2/2 for a first-order loop of gain K (the plane's mean loop gain), in 1e-4 in."""
    i, j = PLANE_PAIRS[plane]
    k = 0.5 * (profile.axis_model(AXES[i]).loop_gain_per_s + profile.axis_model(AXES[j]).loop_gain_per_s)
    omega = speed_ipm / 60.0 / radius_in
    return radius_in * (omega / k) ** 2 / 2.0 * 1e4


def _line(end, feed) -> np.ndarray:
    return blocks_to_array([Block(Kind.LINE, 1, end=tuple(float(v) for v in end), feed=feed)])


def _steady(ref: np.ndarray, v: float, sample_hz: float) -> np.ndarray:
    """Samples at constant reference speed v, STEADY_AFTER_S after it was first reached."""
    speed = np.abs(np.diff(ref, prepend=ref[0])) * sample_hz
    at = np.abs(speed - v) <= 1e-6 * v
    idx = np.flatnonzero(at)
    if idx.size == 0:
        raise ValueError("the test move never reached its speed")
    first, last = idx[0] + int(STEADY_AFTER_S * sample_hz), idx[-1]
    mask = at.copy()
    mask[:first] = False
    mask[last + 1:] = False
    return mask


def _worst(ranges) -> list[float]:
    ranges = list(ranges)
    return [min(r[0] for r in ranges), max(r[1] for r in ranges)]


def _range(err_e4: np.ndarray) -> list[float]:
    return [round(float(err_e4.min()), 2), round(float(err_e4.max()), 2)]


def _radius_key(r: float) -> str:
    return f"{r:g}" if r != int(r) else f"{r:.1f}"


def _tick(progress, what: str) -> None:
    if progress is not None:
        progress(what)

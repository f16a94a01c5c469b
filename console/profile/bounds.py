"""The one table of value bounds: the profile loader reads with it, the engine checks commands against it."""

from __future__ import annotations

import math
from dataclasses import dataclass

MM_PER_INCH = 25.4
BIG = 1e6                      # positions, offsets: any real machine is far inside
PROFILE_MAX_BYTES = 1 << 20    # a profile file above this is refused before reading (no real one is near)


@dataclass(frozen=True)
class Bound:
    """minval <= v <= maxval (above: v > above). `scaled`: written for inches, x25.4 for a mm profile."""

    minval: float | None = None
    maxval: float | None = None
    above: float | None = None
    scaled: bool = False

    def kwargs(self, scale: float) -> dict:
        k = scale if self.scaled else 1.0
        return {"minval": None if self.minval is None else self.minval * k,
                "maxval": None if self.maxval is None else self.maxval * k,
                "above": None if self.above is None else self.above * k}

    def problem(self, value, scale: float = 1.0) -> str:
        """"" when the value fits, else why not (the words the loader uses)."""
        b = self.kwargs(scale)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return f"expected a number, got {value!r}"
        v = float(value)
        if not math.isfinite(v):
            return f"expected a finite number, got {v}"
        if ((b["minval"] is not None and v < b["minval"]) or (b["maxval"] is not None and v > b["maxval"])
                or (b["above"] is not None and v <= b["above"])):
            return f"{v:g} is out of range (expected {self.text(scale)})"
        return ""

    def text(self, scale: float = 1.0) -> str:
        b = self.kwargs(scale)
        low = f">= {b['minval']:g}" if b["minval"] is not None else (
            f"> {b['above']:g}" if b["above"] is not None else None)
        high = f"<= {b['maxval']:g}" if b["maxval"] is not None else None
        return " and ".join(t for t in (low, high) if t) or "any"


def _b(minval=None, maxval=None, *, above=None, scaled=False) -> Bound:
    return Bound(minval, maxval, above, scaled)


# Keyed by the profile's dotted key, with "axes.<axis>." written "axis." and sim axes "sim_axis.".
BOUNDS: dict[str, Bound] = {
    "machine.sample_hz": _b(10, 20000),
    "gcode.max_program_mb": _b(maxval=4096, above=0),
    "dac.bits": _b(4, 24),
    "dac.full_scale_v": _b(maxval=100, above=0),
    "counter.bits": _b(8, 64),
    "gcode.implied_decimals": _b(0, 6),
    "gcode.feed_implied_decimals": _b(0, 6),
    "gcode.arc_tolerance": _b(maxval=0.1, above=0, scaled=True),
    "motion.accel_per_s2": _b(maxval=1000, above=0, scaled=True),
    "motion.decel_per_s2": _b(maxval=1000, above=0, scaled=True),
    "motion.max_feed_per_min": _b(maxval=2000, above=0, scaled=True),
    "motion.rapid_feed_per_min": _b(maxval=5000, above=0, scaled=True),
    "motion.backlash_takeup_per_min": _b(maxval=2000, above=0, scaled=True),
    "motion.jog_feed_per_min": _b(maxval=5000, above=0, scaled=True),
    "motion.jog_unhomed_per_min": _b(maxval=5000, above=0, scaled=True),
    "motion.jog_ttl_s": _b(maxval=5.0, above=0.01),
    "motion.path_tolerance": _b(0, 0.1, scaled=True),          # G64 P when a program gives none
    "motion.naive_cam_tolerance": _b(0, 0.1, scaled=True),     # G64 Q when a program gives none
    "motion.contour_tolerance": _b(maxval=0.1, above=0, scaled=True),   # the prediction's machining tolerance
    "safety.ferror": _b(maxval=10, above=0, scaled=True),
    "safety.min_ferror": _b(maxval=10, above=0, scaled=True),
    "safety.max_overruns": _b(1, 100000),
    "safety.max_lateness_periods": _b(0.5, 1000),
    # 1e-300 would make one count a 1e300-inch move; no real reduction is outside 1:100 .. 1000:1
    "axis.gear_ratio": _b(0.01, 1000),
    "axis.pitch": _b(maxval=2, above=0, scaled=True),
    "axis.backlash": _b(0, 0.5, scaled=True),
    "axis.soft_min": _b(-BIG, BIG),
    "axis.soft_max": _b(-BIG, BIG),
    "axis.gain_factor": _b(0.5, 2.0),
    "axis.max_feed_per_min": _b(0, 5000, scaled=True),
    "axis.max_accel_per_s2": _b(0, 1000, scaled=True),         # 0 = the path's accel/decel
    "axis.encoder.ppr": _b(1, 1_000_000),
    "axis.encoder.quadrature": _b(1, 4),
    "axis.drive.rpm_at_full_scale": _b(maxval=100000, above=0),
    "axis.drive.tau_s": _b(maxval=10, above=0),
    "axis.pid.kp": _b(0, 1000),
    "axis.pid.ki": _b(0, 1000),
    "axis.pid.kd": _b(0, 10),
    "axis.pid.ff1": _b(0, 10),
    "axis.pid.ff2": _b(0, 10),
    "axis.pid.i_limit": _b(0, 1e9),
    "axis.pid.deadband": _b(0, 1000),
    "axis.homing.search_per_min": _b(-1000, 1000, scaled=True),
    "axis.homing.latch_per_min": _b(maxval=100, above=0, scaled=True),
    "axis.homing.offset": _b(-BIG, BIG),
    "sim.seed": _b(0, 2**31),
    "sim.noise_counts": _b(0, 1000),
    "sim_axis.rpm_at_full_scale": _b(maxval=100000, above=0),
    "sim_axis.tau_s": _b(maxval=10, above=0),
    "sim_axis.backlash": _b(0, 0.5, scaled=True),
    "sim_axis.accel_limit_per_s2": _b(maxval=10000, above=0, scaled=True),
    "sim_axis.travel_min": _b(-BIG, BIG),
    "sim_axis.travel_max": _b(-BIG, BIG),
    "sim_axis.home_switch": _b(-BIG, BIG),
    "sim_axis.limit_min": _b(-BIG, BIG),
    "sim_axis.limit_max": _b(-BIG, BIG),
    "sim_axis.start": _b(-BIG, BIG),
    "sim_axis.linear_encoder_resolution": _b(0, 1, scaled=True),
    "sim_axis.pitch_error_amplitude": _b(0, 1, scaled=True),
    "sim_axis.pitch_error_period": _b(maxval=BIG, above=0, scaled=True),
    "sim_axis.friction_deadband_v": _b(0, 10),
    # Not profile keys: what a canonical block may carry into the engine (validate.py).
    "block.feed_per_min": _b(maxval=5000, above=0, scaled=True),   # the loader's highest feed
    "block.dwell_s": _b(0, 3600),                                   # an hour: a longer pause is a mistake
    "block.arc_turns": _b(1, 1000),                                 # P on G2/G3; each turn is planned
    "block.spindle_rpm": _b(0, 100000),
    "block.tool": _b(0, 99999),
    "block.position": _b(-BIG, BIG),
}

# set_axis parameter -> table key (the engine takes the loader's bounds for the same value)
AXIS_PARAMS = {"kp": "axis.pid.kp", "ki": "axis.pid.ki", "kd": "axis.pid.kd", "ff1": "axis.pid.ff1",
               "ff2": "axis.pid.ff2", "i_limit": "axis.pid.i_limit", "deadband": "axis.pid.deadband",
               "gain_factor": "axis.gain_factor", "backlash": "axis.backlash"}


def bound(key: str, scale: float = 1.0) -> dict:
    """The loader's keyword arguments (minval, maxval, above) for a table key."""
    return BOUNDS[key].kwargs(scale)


def unit_scale(units: str) -> float:
    return MM_PER_INCH if units == "mm" else 1.0

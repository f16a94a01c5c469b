"""Load a machine profile: TOML -> validated, frozen Profile; every problem reported at once."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

from console.profile.bounds import BOUNDS, PROFILE_MAX_BYTES, bound
from console.profile.errors import ProfileError
from console.profile.input_files import read_bounded
from console.profile.opcua_section import read_opcua
from console.profile.reader import Section, check_unread
from console.profile.user_dir import user_profile_path
from console.profile.schema import (AXES, DEFAULT_MAX_LATENESS_PERIODS, Axis, AxisHoming, Drive, Encoder, Pid,
                                    PitchPoint,
                                    Profile, Sim, SimAxis)

PROFILE_DIR = Path(__file__).resolve().parents[2] / "machine_profiles"
DEFAULT_PROFILE = "lc30a"
SIM_AXIS_KEYS = (   # SimAxis field, profile key[, default]
    ("rpm_at_full_scale", "rpm_at_full_scale"), ("tau_s", "tau_s"), ("backlash", "backlash"),
    ("accel_limit", "accel_limit_per_s2"), ("travel_min", "travel_min"), ("travel_max", "travel_max"),
    ("home_switch", "home_switch"), ("limit_min", "limit_min"), ("limit_max", "limit_max"), ("start", "start"),
    ("linear_encoder_resolution", "linear_encoder_resolution", 0.0),
    ("pitch_error_amplitude", "pitch_error_amplitude", 0.0), ("pitch_error_period", "pitch_error_period", 1.0),
    ("friction_v", "friction_deadband_v", 0.0),
)


def resolve_profile_path(name_or_path: str | Path) -> Path:
    """A bare name (no slash, no suffix): the user's copy first, else the shipped template."""
    text = str(name_or_path)
    if "/" not in text and not text.endswith(".toml"):
        user_copy = user_profile_path(text)
        if user_copy.is_file():
            return user_copy
        return PROFILE_DIR / f"{text}.toml"
    return Path(text)


def is_shipped_template(path: str | Path) -> bool:
    """True for a file in machine_profiles/: read-only templates, a save goes to the user's copy."""
    try:
        return Path(path).resolve().parent == PROFILE_DIR
    except OSError:
        return False


def load_profile(name_or_path: str | Path = DEFAULT_PROFILE) -> Profile:
    path = resolve_profile_path(name_or_path)
    try:
        text = read_bounded(path, PROFILE_MAX_BYTES, "profiles are at most 1 MB").decode("utf-8")
    except FileNotFoundError:
        raise ProfileError(str(path), ["file not found"]) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ProfileError(str(path), [f"cannot read: {exc}"]) from None
    return parse_profile(text, str(path))


def parse_profile(text: str, path: str = "<profile>") -> Profile:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ProfileError(path, [f"not valid TOML: {exc}"]) from None
    problems: list[str] = []
    registry: list[Section] = []
    root = Section(data, "", problems, registry)
    profile = _build(root, path, problems)
    check_unread(registry)
    if problems:
        raise ProfileError(path, problems)
    return profile


def _build(root: Section, path: str, problems: list[str]) -> Profile:
    machine = root.section("machine")
    units = machine.get_str("units", choices=("inch", "mm"))
    scale = 25.4 if units == "mm" else 1.0        # bounds below are written for inches
    dac = root.section("dac")
    counter = root.section("counter")
    gcode = root.section("gcode")
    motion = root.section("motion")
    safety = root.section("safety")
    homing = root.section("homing")
    axes_sec = root.section("axes")
    axes = {}
    for name in axes_sec.keys():
        if name not in AXES:
            axes_sec.problem(name, f"unknown axis (expected one of {', '.join(AXES)})")
    for name in AXES:
        axes[name] = _axis(axes_sec.section(name), name, scale)
    order = homing.get_list("order", ["z", "x", "y"])
    if sorted(order) != sorted(AXES) or len(order) != len(AXES):
        homing.problem("order", f"{order!r} must list each of x, y, z exactly once")
        order = ["z", "x", "y"]
    max_feed = motion.get_float("max_feed_per_min", **bound("motion.max_feed_per_min", scale))
    sim_sec = root.section("sim", optional=True)
    opcua_sec = root.section("opcua", optional=True)
    return Profile(
        path=path,
        name=machine.get_str("name"),
        description=machine.get_str("description", ""),
        units=units,
        sample_hz=machine.get_float("sample_hz", **bound("machine.sample_hz")),
        dac_bits=dac.get_int("bits", **_int(bound("dac.bits"))),
        dac_full_scale_v=dac.get_float("full_scale_v", **bound("dac.full_scale_v")),
        counter_bits=counter.get_int("bits", **_int(bound("counter.bits"))),
        dialect=gcode.get_str("dialect", choices=("auto", "ngc", "rs274d")),
        implied_decimals=gcode.get_int("implied_decimals", 3, **_int(bound("gcode.implied_decimals"))),
        feed_implied_decimals=gcode.get_int("feed_implied_decimals", 0, **_int(bound("gcode.feed_implied_decimals"))),
        arc_tolerance=gcode.get_float("arc_tolerance", 0.002828 * scale, **bound("gcode.arc_tolerance", scale)),
        subroutine_path=_str_list(gcode, "subroutine_path"),
        loop_limit=gcode.get_int("loop_limit", 1_000_000, minval=100, maxval=1_000_000_000),
        tool_table=gcode.get_str("tool_table", ""),
        accel=motion.get_float("accel_per_s2", **bound("motion.accel_per_s2", scale)),
        decel=motion.get_float("decel_per_s2", **bound("motion.decel_per_s2", scale)),
        max_feed=max_feed,
        rapid_feed=motion.get_float("rapid_feed_per_min", **bound("motion.rapid_feed_per_min", scale)),
        backlash_mode=motion.get_str("backlash_mode", choices=("takeup", "offset", "none")),
        backlash_takeup_feed=motion.get_float("backlash_takeup_per_min", **bound("motion.backlash_takeup_per_min", scale)),
        jog_feed=motion.get_float("jog_feed_per_min", **bound("motion.jog_feed_per_min", scale)),
        jog_unhomed_feed=motion.get_float("jog_unhomed_per_min", **bound("motion.jog_unhomed_per_min", scale)),
        jog_ttl_s=motion.get_float("jog_ttl_s", **bound("motion.jog_ttl_s")),
        path_mode=motion.get_str("path_mode", "G61.1", choices=("G61.1", "G61", "G64")),
        path_tolerance=motion.get_float("path_tolerance", 0.0, **bound("motion.path_tolerance", scale)),
        naive_cam_tolerance=motion.get_float("naive_cam_tolerance", 0.0, **bound("motion.naive_cam_tolerance", scale)),
        contour_tolerance=motion.get_float("contour_tolerance", 0.001 * scale,
                                           **bound("motion.contour_tolerance", scale)),
        ferror=safety.get_float("ferror", **bound("safety.ferror", scale)),
        min_ferror=safety.get_float("min_ferror", **bound("safety.min_ferror", scale)),
        max_overruns=safety.get_int("max_overruns", **_int(bound("safety.max_overruns"))),
        max_lateness_periods=safety.get_float("max_lateness_periods", DEFAULT_MAX_LATENESS_PERIODS,
                                              **bound("safety.max_lateness_periods")),
        homing_order=tuple(order),
        axes=axes,
        sim=_sim(sim_sec, scale) if sim_sec is not None else None,
        opcua=read_opcua(opcua_sec),
        max_program_mb=gcode.get_float("max_program_mb", 256.0, **bound("gcode.max_program_mb")),
    )


def _str_list(sec: Section, key: str) -> tuple[str, ...]:
    """A list of non-empty strings (directories), default empty."""
    items = sec.get_list(key, [])
    if not all(isinstance(v, str) and v.strip() for v in items):
        sec.problem(key, f"{items!r} must be a list of directory names (non-empty strings)")
        return ()
    return tuple(items)


def _axis(sec: Section, name: str, scale: float) -> Axis:
    enc = sec.section("encoder")
    drive = sec.section("drive")
    pid = sec.section("pid")
    home = sec.section("homing")
    quad = enc.get_int("quadrature", **_int(bound("axis.encoder.quadrature")))
    if quad not in (1, 2, 4):
        enc.problem("quadrature", f"{quad} is not allowed (expected 1, 2 or 4)")
    soft_min = sec.get_float("soft_min", **bound("axis.soft_min"))
    soft_max = sec.get_float("soft_max", **bound("axis.soft_max"))
    if soft_min is not None and soft_max is not None and soft_min >= soft_max:
        sec.problem("soft_max", f"{soft_max} must be above soft_min {soft_min}")
    return Axis(
        name=name,
        gear_ratio=sec.get_float("gear_ratio", **bound("axis.gear_ratio")),
        pitch=sec.get_float("pitch", **bound("axis.pitch", scale)),
        backlash=sec.get_float("backlash", **bound("axis.backlash", scale)),
        soft_min=soft_min,
        soft_max=soft_max,
        gain_factor=sec.get_float("gain_factor", 1.0, **bound("axis.gain_factor")),
        max_feed=sec.get_float("max_feed_per_min", 0.0, **bound("axis.max_feed_per_min", scale)),
        max_accel=sec.get_float("max_accel_per_s2", 0.0, **bound("axis.max_accel_per_s2", scale)),
        encoder=Encoder(ppr=enc.get_int("ppr", **_int(bound("axis.encoder.ppr"))), quadrature=quad),
        drive=Drive(rpm_at_full_scale=drive.get_float("rpm_at_full_scale", **bound("axis.drive.rpm_at_full_scale")),
                    tau_s=drive.get_float("tau_s", **bound("axis.drive.tau_s"))),
        pid=Pid(kp=pid.get_float("kp", **bound("axis.pid.kp")), ki=pid.get_float("ki", **bound("axis.pid.ki")),
                kd=pid.get_float("kd", **bound("axis.pid.kd")), ff1=pid.get_float("ff1", 0.0, **bound("axis.pid.ff1")),
                ff2=pid.get_float("ff2", 0.0, **bound("axis.pid.ff2")),
                i_limit=pid.get_float("i_limit", 0.0, **bound("axis.pid.i_limit")),
                deadband=pid.get_float("deadband", 0.0, **bound("axis.pid.deadband"))),
        homing=AxisHoming(search_vel=home.get_float("search_per_min", **bound("axis.homing.search_per_min", scale)),
                          latch_vel=home.get_float("latch_per_min", **bound("axis.homing.latch_per_min", scale)),
                          offset=home.get_float("offset", 0.0, **bound("axis.homing.offset"))),
        pitch_map=_pitch_map(sec),
    )


def _pitch_map(sec: Section) -> tuple[PitchPoint, ...]:
    rows = sec.get_list("pitch_map", [])
    points = []
    for i, row in enumerate(rows):
        if (not isinstance(row, list) or len(row) != 3
                or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                           for v in row)):
            sec.problem(f"pitch_map[{i}]", f"expected [position, forward, reverse] finite numbers, got {row!r}")
            continue
        points.append(PitchPoint(float(row[0]), float(row[1]), float(row[2])))
    if any(b.pos <= a.pos for a, b in zip(points, points[1:])):
        sec.problem("pitch_map", "positions must increase strictly")
    return tuple(points)


def _sim(sec: Section, scale: float) -> Sim:
    axes_sec = sec.section("axes")
    axes = {}
    for name in AXES:
        a = axes_sec.section(name)
        axes[name] = SimAxis(**{field: _sim_value(a, key, default, scale) for field, key, *default in SIM_AXIS_KEYS})
    return Sim(seed=sec.get_int("seed", 1, **_int(bound("sim.seed"))),
               noise_counts=sec.get_float("noise_counts", 0.0, **bound("sim.noise_counts")), axes=axes)


def _sim_value(sec: Section, key: str, default: list, scale: float) -> float:
    """A [sim] axis value; a default is written in inches like the bounds (scaled for a mm profile)."""
    b = BOUNDS[f"sim_axis.{key}"]
    default = [d * scale if b.scaled else d for d in default]
    return sec.get_float(key, *default, **b.kwargs(scale))


def _int(kwargs: dict) -> dict:
    """get_int takes minval/maxval only (the table's integer keys have no open bound)."""
    return {k: (None if v is None else int(v)) for k, v in kwargs.items() if k != "above"}

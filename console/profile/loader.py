"""Load a machine profile: TOML -> validated, frozen Profile; every problem reported at once."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

from console.profile.errors import ProfileError
from console.profile.reader import Section, check_unread
from console.profile.user_dir import user_profile_path
from console.profile.schema import (AXES, Axis, AxisHoming, Drive, Encoder, Pid, PitchPoint,
                                    Profile, Sim, SimAxis)

PROFILE_DIR = Path(__file__).resolve().parents[2] / "machine_profiles"
DEFAULT_PROFILE = "lc30a"
BIG = 1e6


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
        text = path.read_text(encoding="utf-8")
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
    max_feed = motion.get_float("max_feed_per_min", above=0, maxval=2000 * scale)
    sim_sec = root.section("sim", optional=True)
    return Profile(
        path=path,
        name=machine.get_str("name"),
        description=machine.get_str("description", ""),
        units=units,
        sample_hz=machine.get_float("sample_hz", minval=10, maxval=20000),
        dac_bits=dac.get_int("bits", minval=4, maxval=24),
        dac_full_scale_v=dac.get_float("full_scale_v", above=0, maxval=100),
        counter_bits=counter.get_int("bits", minval=8, maxval=64),
        dialect=gcode.get_str("dialect", choices=("ngc", "rs274d")),
        implied_decimals=gcode.get_int("implied_decimals", 3, minval=0, maxval=6),
        feed_implied_decimals=gcode.get_int("feed_implied_decimals", 0, minval=0, maxval=6),
        arc_tolerance=gcode.get_float("arc_tolerance", 0.002828 * scale, above=0, maxval=0.1 * scale),
        accel=motion.get_float("accel_per_s2", above=0, maxval=1000 * scale),
        decel=motion.get_float("decel_per_s2", above=0, maxval=1000 * scale),
        max_feed=max_feed,
        rapid_feed=motion.get_float("rapid_feed_per_min", above=0, maxval=5000 * scale),
        backlash_mode=motion.get_str("backlash_mode", choices=("takeup", "offset", "none")),
        backlash_takeup_feed=motion.get_float("backlash_takeup_per_min", above=0, maxval=2000 * scale),
        jog_feed=motion.get_float("jog_feed_per_min", above=0, maxval=5000 * scale),
        jog_unhomed_feed=motion.get_float("jog_unhomed_per_min", above=0, maxval=5000 * scale),
        jog_ttl_s=motion.get_float("jog_ttl_s", above=0.01, maxval=5.0),
        ferror=safety.get_float("ferror", above=0, maxval=10 * scale),
        min_ferror=safety.get_float("min_ferror", above=0, maxval=10 * scale),
        max_overruns=safety.get_int("max_overruns", minval=1, maxval=100000),
        homing_order=tuple(order),
        axes=axes,
        sim=_sim(sim_sec, scale) if sim_sec is not None else None,
    )


def _axis(sec: Section, name: str, scale: float) -> Axis:
    enc = sec.section("encoder")
    drive = sec.section("drive")
    pid = sec.section("pid")
    home = sec.section("homing")
    quad = enc.get_int("quadrature", minval=1, maxval=4)
    if quad not in (1, 2, 4):
        enc.problem("quadrature", f"{quad} is not allowed (expected 1, 2 or 4)")
    soft_min = sec.get_float("soft_min", minval=-BIG, maxval=BIG)
    soft_max = sec.get_float("soft_max", minval=-BIG, maxval=BIG)
    if soft_min is not None and soft_max is not None and soft_min >= soft_max:
        sec.problem("soft_max", f"{soft_max} must be above soft_min {soft_min}")
    return Axis(
        name=name,
        gear_ratio=sec.get_float("gear_ratio", above=0, maxval=1000),
        pitch=sec.get_float("pitch", above=0, maxval=2 * scale),
        backlash=sec.get_float("backlash", minval=0, maxval=0.5 * scale),
        soft_min=soft_min,
        soft_max=soft_max,
        gain_factor=sec.get_float("gain_factor", 1.0, minval=0.5, maxval=2.0),
        max_feed=sec.get_float("max_feed_per_min", 0.0, minval=0, maxval=5000 * scale),
        encoder=Encoder(ppr=enc.get_int("ppr", minval=1, maxval=1_000_000), quadrature=quad),
        drive=Drive(rpm_at_full_scale=drive.get_float("rpm_at_full_scale", above=0, maxval=100000),
                    tau_s=drive.get_float("tau_s", above=0, maxval=10)),
        pid=Pid(kp=pid.get_float("kp", minval=0, maxval=1000), ki=pid.get_float("ki", minval=0, maxval=1000),
                kd=pid.get_float("kd", minval=0, maxval=10), ff1=pid.get_float("ff1", 0.0, minval=0, maxval=10),
                ff2=pid.get_float("ff2", 0.0, minval=0, maxval=10),
                i_limit=pid.get_float("i_limit", 0.0, minval=0, maxval=1e9),
                deadband=pid.get_float("deadband", 0.0, minval=0, maxval=1000)),
        homing=AxisHoming(search_vel=home.get_float("search_per_min", minval=-1000 * scale, maxval=1000 * scale),
                          latch_vel=home.get_float("latch_per_min", above=0, maxval=100 * scale),
                          offset=home.get_float("offset", 0.0, minval=-BIG, maxval=BIG)),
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
        axes[name] = SimAxis(
            rpm_at_full_scale=a.get_float("rpm_at_full_scale", above=0, maxval=100000),
            tau_s=a.get_float("tau_s", above=0, maxval=10),
            backlash=a.get_float("backlash", minval=0, maxval=0.5 * scale),
            accel_limit=a.get_float("accel_limit_per_s2", above=0, maxval=10000 * scale),
            travel_min=a.get_float("travel_min", minval=-BIG, maxval=BIG),
            travel_max=a.get_float("travel_max", minval=-BIG, maxval=BIG),
            home_switch=a.get_float("home_switch", minval=-BIG, maxval=BIG),
            limit_min=a.get_float("limit_min", minval=-BIG, maxval=BIG),
            limit_max=a.get_float("limit_max", minval=-BIG, maxval=BIG),
            start=a.get_float("start", minval=-BIG, maxval=BIG),
            linear_encoder_resolution=a.get_float("linear_encoder_resolution", 0.0, minval=0, maxval=1 * scale),
            pitch_error_amplitude=a.get_float("pitch_error_amplitude", 0.0, minval=0, maxval=1 * scale),
            pitch_error_period=a.get_float("pitch_error_period", 1.0 * scale, above=0, maxval=BIG),
        )
    return Sim(seed=sec.get_int("seed", 1, minval=0, maxval=2**31), noise_counts=sec.get_float(
        "noise_counts", 0.0, minval=0, maxval=1000), axes=axes)

"""`mill-console profile check NAME|PATH [--json]`: load, validate, print derived loop figures per axis."""

from __future__ import annotations

import sys

from console.commands.common import EXIT_OK, CliError, add_json_option, emit_json, guarded, profile_or_exit
from console.profile import AXES, Profile


def add_arguments(parser) -> None:
    sub = parser.add_subparsers(dest="action", metavar="ACTION")
    check = sub.add_parser("check", help="load and validate a profile, print its derived figures")
    check.add_argument("profile", metavar="NAME|PATH", help="a name in machine_profiles/ or a TOML path")
    add_json_option(check)


def describe(profile: Profile) -> dict:
    axes = {}
    for name in AXES:
        axis = profile.axes[name]
        model = profile.axis_model(name)
        axes[name] = {
            "blu": axis.units_per_count,
            "counts_per_unit": axis.counts_per_unit,
            "kdac_v_per_count": model.kdac_v_per_count,
            "km_rad_per_s_per_v": model.km_rad_per_s_per_v,
            "ke_counts_per_rad": model.ke_counts_per_rad,
            "kt_per_s": model.kt_per_s,
            "loop_gain_per_s": model.loop_gain_per_s,
            "tau_s": model.tau_s,
            "crossover_rad_s": model.crossover_rad_s,
            "bandwidth_hz": model.bandwidth_hz,
            "recommended_sample_hz": model.recommended_sample_hz,
            "following_error_at_max_feed": profile.max_feed / 60.0 / model.loop_gain_per_s,
        }
    return {"name": profile.name, "path": profile.path, "units": profile.units, "sample_hz": profile.sample_hz,
            "dialect": profile.dialect, "blu": profile.blu, "axes": axes}


@guarded
def run(args) -> int:
    if args.action != "check":
        raise CliError("expected an action: mill-console profile check NAME|PATH [--json]")
    profile = profile_or_exit(args.profile)
    info = describe(profile)
    if args.json:
        emit_json(info)
        return EXIT_OK
    _print_table(info)
    return EXIT_OK


def _print_table(info: dict) -> None:
    unit = "in" if info["units"] == "inch" else "mm"
    out = sys.stdout
    out.write(f"{info['name']}  ({info['path']})\n")
    out.write(f"units {info['units']}, sample rate {info['sample_hz']:g} Hz, dialect {info['dialect']}\n\n")
    rows = [
        ("BLU", "blu", f"{unit}/count", "{:.6g}"),
        ("Kdac", "kdac_v_per_count", "V/count", "{:.5f}"),
        ("Km", "km_rad_per_s_per_v", "rad/s/V", "{:.3f}"),
        ("Ke", "ke_counts_per_rad", "counts/rad", "{:.3f}"),
        ("Kt", "kt_per_s", "1/s", "{:.2f}"),
        ("Kp*Kt", "loop_gain_per_s", "1/s", "{:.2f}"),
        ("tau_m", "tau_s", "s", "{:.4f}"),
        ("crossover", "crossover_rad_s", "rad/s", "{:.1f}"),
        ("bandwidth", "bandwidth_hz", "Hz", "{:.2f}"),
        ("rec. sample rate", "recommended_sample_hz", "Hz", "{:.0f}"),
        ("ferror @ max feed", "following_error_at_max_feed", unit, "{:.5f}"),
    ]
    out.write(f"{'':18}{'X':>12}{'Y':>12}{'Z':>12}\n")
    for label, key, units, fmt in rows:
        cells = "".join(f"{fmt.format(info['axes'][a][key]):>12}" for a in AXES)
        out.write(f"{label:18}{cells}  {units}\n")

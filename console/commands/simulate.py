"""`mill-console simulate FILE [--profile P] [--dialect D] [--work-offset X,Y,Z] [--json] [--trace OUT.csv] [--ff]`: run on the simulated mill."""

from __future__ import annotations

import sys

from console.commands.machine_files import add_tool_table_option, machine_data
from console.commands.common import (EXIT_OK, EXIT_REFUSED, EXIT_USAGE, CliError, add_dialect_option,
                                     add_json_option, add_profile_option, add_work_offset_option, emit_json, guarded,
                                     profile_or_exit, work_offsets)


def add_arguments(parser) -> None:
    parser.add_argument("file", metavar="FILE", help="part program")
    add_profile_option(parser)
    add_dialect_option(parser)
    add_work_offset_option(parser)
    add_json_option(parser)
    parser.add_argument("--trace", metavar="OUT.csv", default=None,
                        help="write one row per sample: t, reference and actual x/y/z, DAC x/y/z, contour error")
    add_tool_table_option(parser)
    parser.add_argument("--ff", action="store_true",
                        help="model-based feedforward (FF1 = 1/Kt, FF2 = tau_m/Kt) instead of the profile's")


@guarded
def run(args) -> int:
    profile = profile_or_exit(args.profile)
    from console.gcode import decode_file
    from console.offline.runner import default_start, simulate
    start = default_start(profile)
    machine = machine_data(profile, args.tool_table)
    try:
        program = decode_file(args.file, profile, args.dialect, start=start, machine=machine,
                              work_offsets=work_offsets(args))
    except OSError as exc:
        raise CliError(f"cannot read {args.file}: {exc.strerror or exc}", EXIT_USAGE) from None
    if program.errors:
        for e in program.errors:
            print(f"{args.file}:{e.line}:{e.col}: {e.code} {e.message}", file=sys.stderr)
        raise CliError(f"{len(program.errors)} error(s) in the program: not simulated", EXIT_REFUSED)
    result = simulate(profile, program.blocks, start=start, ff=args.ff, trace=args.trace is not None,
                      dialect=program.dialect)
    if args.trace is not None:
        try:
            result.trace.write_csv(args.trace)
        except OSError as exc:
            raise CliError(f"cannot write {args.trace}: {exc.strerror or exc}", EXIT_USAGE) from None
    for problem in result.problems:
        print(f"mill-console simulate: {problem}", file=sys.stderr)
    if args.json:
        emit_json(result.to_json())
    else:
        _print(result, profile)
    return EXIT_OK if result.ok else EXIT_REFUSED


def _print(result, profile) -> None:
    u = profile.unit_name
    fe, fp = result.max_following_error, result.final_position_error
    out = sys.stdout
    out.write(f"{'ok' if result.ok else 'NOT OK'}: {result.samples} samples, {result.sim_time_s:.2f} s simulated "
              f"in {result.wall_time_s:.2f} s ({result.sim_time_s / max(result.wall_time_s, 1e-9):.0f}x real time); "
              f"estimated {result.estimated_time_s:.2f} s\n")
    out.write(f"max following error  x {fe['x']:.5f}  y {fe['y']:.5f}  z {fe['z']:.5f} {u}\n")
    out.write(f"contour error        max {result.max_contour_error:.5f}  rms {result.rms_contour_error:.5f} {u} "
              f"(true table position)\n")
    out.write(f"final position error x {fp['x']:+.5f}  y {fp['y']:+.5f}  z {fp['z']:+.5f} {u} (dial gauge)\n")
    if result.reference:
        _print_reference(out, result.reference, u)


def _print_reference(out, ref: dict, u: str) -> None:
    """The planned path's figures, the backlash compensation's apart, and the limits it went over."""
    v, a = ref["max_axis_velocity"], ref["max_axis_acceleration"]
    out.write(f"reference            path deviation {ref['max_path_deviation']:.5f} {u}; "
              f"max velocity x {v['x']:.1f} y {v['y']:.1f} z {v['z']:.1f} {u}/min; "
              f"max acceleration x {a['x']:.3g} y {a['y']:.3g} z {a['z']:.3g} {u}/s^2 (planned path)\n")
    t = ref["max_takeup_acceleration"]
    out.write(f"backlash take-up     max acceleration x {t['x']:.3g} y {t['y']:.3g} z {t['z']:.3g} {u}/s^2 "
              f"(the compensation's own, on top of the path)\n")
    over = ref["limits_exceeded"]
    out.write("axis limits          " + ("; ".join(
        f"{e['axis']} {e['quantity']} {e['value']:.4g} over the profile's {e['limit']:.4g} {_unit(e, u)}"
        for e in over) or "none exceeded (planned path)") + "\n")


def _unit(entry, u: str) -> str:
    return f"{u}/min" if entry["quantity"] == "velocity" else f"{u}/s^2"

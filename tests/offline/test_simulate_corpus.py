"""LinuxCNC's trajectory-planner programs through `mill-console simulate --json` (issue 13).

Each small program the decoder accepts is simulated in-process on
bench-mill-mm widened to +-1 m of travel (a profile written in the test's
tmp dir; its [sim] plant is bench-mill-mm's, not the nominal one): the mill
stays clear of its limit switches and trips no following error, the planned
path exceeds no axis limit of the profile (limits_exceeded is empty), it
stays within the program's own G64 P (+ Q), and the backlash offset ramp stays
within its own peak acceleration (reversals mid-ramp included). The quick-tests also run on
bench-mill-mm itself, placed with --work-offset from verify's extents.
`pytest -s` prints the tables.
"""

import contextlib
import json
import math
import time
from pathlib import Path

import pytest

from console.cli import build_parser
from console.commands import simulate as simulate_command
from console.gcode import decode_file
from console.gcode.verify import verify_program
from console.offline.axis_limits import axis_acceleration_limits, axis_velocity_limits
from console.offline.reference import program_tolerance
from console.offline.runner import default_start
from console.profile import AXES, load_profile
from console.profile.loader import resolve_profile_path

NC = (Path(__file__).resolve().parents[3] / "shared" / "corpus" / "linuxcnc" / "tests" / "trajectory-planner"
      / "circular-arcs" / "nc_files")
PROFILE = "bench-mill-mm"
MAX_BYTES = 3_000          # chosen: with LARGER, about 35 s CPU on this machine (the sample loop is Python)
# larger programs the motion corpus check holds (G64 Q merges, arc-to-arc kinks) and a tight tolerance
LARGER = ("performance/Cereal.ngc", "performance/line-contouring-xz.ngc", "XYtests/51MeanderAve.ngc",
          "performance/tight-corner-tolerance.ngc")


WIDE_MM = 1000.0            # chosen: every accepted program of the corpus fits in +-1 m about machine zero
SIM_KEYS = {"travel_min": -WIDE_MM - 10, "travel_max": WIDE_MM + 10, "limit_min": -WIDE_MM - 8,
            "limit_max": WIDE_MM + 8, "start": 0.0}


def wide_profile(tmp_path) -> Path:
    """bench-mill-mm with +-1 m of travel on every axis, started at machine zero (its [sim] plant kept: not nominal).

    The corpus programs work near their own zero and switch among G54..G56
    and G10 L2 offsets, so one G54 offset cannot place them all inside the
    bench mill's travel; a profile with room for them can.
    """
    section, out = "", []
    for line in resolve_profile_path(PROFILE).read_text(encoding="utf-8").splitlines():
        if line.startswith("["):
            section = line.strip()
        key = line.split("=", 1)[0].strip()
        if section.startswith("[axes.") and section.count(".") == 1 and key in ("soft_min", "soft_max"):
            line = f"{key} = {-WIDE_MM if key == 'soft_min' else WIDE_MM}"
        elif section.startswith("[sim.axes.") and key in SIM_KEYS:
            line = f"{key} = {SIM_KEYS[key]}"
        elif line.startswith("name = "):
            line = 'name = "bench-mill-mm-wide"'
        out.append(line)
    path = tmp_path / "bench-mill-mm-wide.toml"
    path.write_text("\n".join(out) + "\n", encoding="utf-8")
    return path


def shown(request, capsys):
    """Print past capsys when pytest runs with -s (the per-program table); otherwise into the captured output."""
    return capsys.disabled() if request.config.getoption("capture") == "no" else contextlib.nullcontext()


def failure(name, got, tol) -> str:
    return (f"{name}: ok={got['ok']} ({got['stderr']}), deviation {got['max_path_deviation']:.5f} vs P+Q {tol:.5f}, "
            f"limits_exceeded {got['limits_exceeded']}, acceleration {got['max_axis_acceleration']}, "
            f"take-up acceleration {got['max_takeup_acceleration']}")


def simulate_json(path, profile_path, capsys, extra=()) -> dict:
    """`mill-console simulate PATH --profile PROFILE --json [extra]`, in this process; its stderr as "stderr"."""
    args = build_parser(only="simulate").parse_args(
        ["simulate", str(path), "--profile", str(profile_path), "--json", *extra])
    capsys.readouterr()
    simulate_command.run(args)
    out = capsys.readouterr()
    return {**json.loads(out.out), "stderr": out.err.strip()}


def ramp_peaks(profile) -> dict:
    """Per axis, the offset ramp's peak acceleration (units/s^2): a full backlash's raised cosine, pi^2/2 b/T^2."""
    from console.motion.stream import MotionParams
    p = MotionParams(profile)
    return {a: 0.5 * math.pi ** 2 * b * (profile.sample_hz / n) ** 2 if n else 0.0
            for a, b, n in zip(AXES, p.backlash, p.ramp_samples())}


def corpus_programs(profile, start):
    """(name, path, tolerance) of every small (or LARGER) program the decoder accepts, and the refused ones with why."""
    chosen, refused = [], []
    for path in sorted(NC.rglob("*.ngc")):
        name = str(path.relative_to(NC))
        if path.stat().st_size > MAX_BYTES and name not in LARGER:
            continue
        prog = decode_file(path, profile, start=start)
        if prog.errors:
            refused.append(f"{name} (line {prog.errors[0].line}: {prog.errors[0].message})")
            continue
        chosen.append((name, path, program_tolerance(profile, prog.blocks)))
    return chosen, refused


def test_corpus_simulates_within_its_tolerance_and_the_axis_limits(capsys, tmp_path, request):
    if not NC.is_dir():
        pytest.skip(f"corpus not here: {NC}")
    profile_path = wide_profile(tmp_path)
    profile = load_profile(profile_path)
    programs, refused = corpus_programs(profile, default_start(profile))
    assert programs, "no corpus program was accepted"
    vlim, alim = axis_velocity_limits(profile), axis_acceleration_limits(profile)
    ramp = ramp_peaks(profile)
    rows, bad = [], []
    cpu0 = time.process_time()
    for name, path, tol in programs:
        got = simulate_json(path, profile_path, capsys)
        dev = got["max_path_deviation"]
        v = max(got["max_axis_velocity"][a] / vlim[a] for a in AXES)
        acc = max(got["max_axis_acceleration"][a] / alim[a] for a in AXES)
        takeup = max(got["max_takeup_acceleration"].values())
        within = dev <= tol + 1e-9 if tol > 0 else dev <= 1e-6    # G61.1 throughout: on the path
        # the offset ramp never accelerates beyond a full ramp's peak, reversals mid-ramp included
        smooth = all(got["max_takeup_acceleration"][a] <= ramp[a] * (1 + 1e-6) for a in AXES)
        fine = got["ok"] and not got["limits_exceeded"] and v <= 1 + 1e-6 and acc <= 1 + 1e-6 and within and smooth
        rows.append(f"{name:48s} {tol:6.3f} {dev:9.5f} {v:7.3f} {acc:7.3f} {takeup:8.1f} {got['sim_time_s']:8.2f} "
                    f"{'ok' if got['ok'] else 'NOT OK'}  {'fine' if fine else 'FAILS'}")
        if not fine:
            bad.append(failure(name, got, tol))
    header = (f"{'program':48s} {'P + Q':>6s} {'deviation':>9s} {'vel/lim':>7s} {'acc/lim':>7s} "
              f"{'takeup a':>8s} {'sim s':>8s}  simulate")
    with shown(request, capsys):
        print("\n" + header, *rows, sep="\n")
        print(f"{len(programs)} simulated (bench-mill-mm with +-{WIDE_MM:g} mm travel, files up to {MAX_BYTES} "
              f"bytes and {len(LARGER)} larger), {len(bad)} failing, {len(refused)} refused by the decoder, "
              f"{time.process_time() - cpu0:.1f} s CPU")
        print("\n".join(f"  refused: {line}" for line in refused))
    assert not bad, "\n".join(bad)


def verify_offset(path, profile):
    """The G54 offset a user reads off `verify`: the soft limits' middle minus the extents' middle; None if no fit."""
    report = verify_program(path, profile, estimate=False)
    if report.program.errors:
        return None
    offset = tuple(0.5 * (profile.axes[a].soft_min + profile.axes[a].soft_max)
                   - 0.5 * (report.extents_min[i] + report.extents_max[i]) for i, a in enumerate(AXES))
    placed = verify_program(path, profile, estimate=False, work_offsets=[offset])
    return offset if placed.within_soft_limits else None   # G55.., G10 L2, G53 moves: one G54 offset cannot


def test_quick_tests_simulate_on_the_bench_mill_placed_by_work_offset(capsys, request):
    """The user's way on the real profile: `simulate FILE --profile bench-mill-mm --work-offset X,Y,Z`."""
    if not NC.is_dir():
        pytest.skip(f"corpus not here: {NC}")
    profile = load_profile(PROFILE)
    rows, bad, left = [], [], []
    cpu0 = time.process_time()
    for path in sorted((NC / "quick-tests").glob("*.ngc")):
        if path.stat().st_size > MAX_BYTES:
            continue
        offset = verify_offset(path, profile)
        if offset is None:
            left.append(path.name)
            continue
        tol = program_tolerance(profile, decode_file(path, profile, work_offsets=[offset]).blocks)
        got = simulate_json(path, PROFILE, capsys, ["--work-offset", ",".join(f"{v:.4f}" for v in offset)])
        fine = got["ok"] and not got["limits_exceeded"] and got["max_path_deviation"] <= tol + 1e-9
        rows.append(f"{path.name:40s} {','.join(f'{v:.1f}' for v in offset):>20s} {tol:6.3f} "
                    f"{got['max_path_deviation']:9.5f} {len(got['limits_exceeded']):4d}  {'fine' if fine else 'FAILS'}")
        if not fine:
            bad.append(failure(path.name, got, tol))
    header = f"{'quick-tests program':40s} {'--work-offset':>20s} {'P + Q':>6s} {'deviation':>9s} {'over':>4s}"
    with shown(request, capsys):
        print("\n" + header, *rows, sep="\n")
        print(f"{len(rows)} simulated on {PROFILE} with --work-offset from verify's extents, {len(bad)} failing, "
              f"{len(left)} not placeable by one G54 offset ({', '.join(left)}), "
              f"{time.process_time() - cpu0:.1f} s CPU")
    assert rows, "no quick-tests program could be placed"
    assert not bad, "\n".join(bad)

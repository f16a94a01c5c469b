"""Decoder benchmark: `mill-console verify` as a user runs it, beside gcodeparser's parse-only and LinuxCNC's rs274 -g."""

from __future__ import annotations

import math
import os
import random
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STELLABEE = (ROOT.parent / "shared" / "corpus" / "linuxcnc" / "tests" / "trajectory-planner" / "circular-arcs"
             / "nc_files" / "performance" / "stellabee1.ngc")
GCODEPARSER = ("import sys; from gcodeparser import parse_gcode_lines; "
               "n = sum(1 for _ in parse_gcode_lines(open(sys.argv[1]).read())); print(n)")


def generate(n_lines: int, seed: int = 1) -> str:
    """CAM-like G1/G2/G3 program in inch with N words and F changes; arcs in centre format, ends on their circle."""
    rnd = random.Random(seed)
    out = ["N10 G20 G17 G90 G94", "N20 G0 X0 Y0 Z0.1", "N30 G1 Z-0.05 F12"]
    x = y = 0.0
    while len(out) < n_lines - 1:
        n = 10 * (len(out) + 1)
        feed = f" F{rnd.choice((8, 10, 12, 15, 20))}" if rnd.random() < 0.05 else ""
        r = rnd.random()
        if r < 0.6:
            x, y = x + rnd.uniform(-0.5, 0.5), y + rnd.uniform(-0.5, 0.5)
            out.append(f"N{n} G1 X{x:.4f} Y{y:.4f}{feed}")
            continue
        radius, a0 = rnd.uniform(0.1, 1.0), rnd.uniform(0, 2 * math.pi)
        cx, cy = x - radius * math.cos(a0), y - radius * math.sin(a0)
        a1 = a0 + rnd.uniform(0.2, 2.5) * (1 if r < 0.8 else -1)
        ex, ey = round(cx + radius * math.cos(a1), 4), round(cy + radius * math.sin(a1), 4)
        out.append(f"N{n} {'G3' if r < 0.8 else 'G2'} X{ex:.4f} Y{ey:.4f} I{cx - x:.4f} J{cy - y:.4f}{feed}")
        x, y = ex, ey
    out.append(f"N{10 * (len(out) + 1)} M2")
    return "\n".join(out) + "\n"


_PYCACHE = [""]


def _env() -> dict:
    """Children cache their bytecode (in a temp dir, not the tree), as an installed package would."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), PYTHONPYCACHEPREFIX=_PYCACHE[0])
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def _timed(cmds: list[list[str]], repeats: int) -> list[tuple[float, float, subprocess.CompletedProcess]]:
    """Best wall time and best child CPU time of each command over `repeats` whole-process runs.

    The commands take turns (verify, then each peer, then verify again ...) after one warm-up each,
    so a change of load on this shared PC falls on all of them alike, not on one command's block of
    runs. Each minimum on its own: on a loaded PC the run with the least wall time is not always the
    one with the least CPU time, and the least of each is the closest to the program's own cost.
    """
    env = _env()
    best = [[math.inf, math.inf, None] for _ in cmds]
    for cmd in cmds:
        subprocess.run(cmd, capture_output=True, cwd=ROOT, env=env)
    for _ in range(repeats):
        for cmd, row in zip(cmds, best):
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            start = time.perf_counter()
            row[2] = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, env=env)
            wall = time.perf_counter() - start
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
            row[0], row[1] = min(row[0], wall), min(row[1], cpu)
    return [tuple(row) for row in best]


def _verify_cmd(path: Path, *extra: str) -> list[str]:
    """verify as a user runs it: default profile (lc30a), default dialect (auto), estimate included."""
    return [sys.executable, "-m", "console", "verify", str(path), *extra]


def _rs274_cmd(path: Path) -> list[str] | None:
    rs274 = shutil.which("rs274")
    return None if rs274 is None else [rs274, "-g", str(path), os.devnull]


def run(quick: bool = False) -> None:
    n_lines = 20_000 if quick else 100_000
    repeats = 1 if quick else 5
    with tempfile.TemporaryDirectory() as tmp:
        _PYCACHE[0] = str(Path(tmp) / "pycache")
        path = Path(tmp) / "bench.ngc"
        path.write_text(generate(n_lines))
        print(f"program: {n_lines} lines of N.. G1/G2/G3 with F changes ({path.stat().st_size / 1e6:.1f} MB), "
              f"best wall and best cpu of {repeats} whole-process runs each, taking turns (start-up included, bytecode cached), "
              f"load avg {os.getloadavg()[0]:.1f}")
        _compare(path, n_lines, repeats)
        if STELLABEE.exists():
            print(f"stellabee1.ngc ({STELLABEE.stat().st_size / 1e6:.1f} MB), same runs:")
            _compare(STELLABEE, sum(1 for _ in STELLABEE.open("rb")), repeats, goal_s=3.0)
        else:
            print("stellabee1.ngc: corpus not present, skipped")


def _compare(path: Path, n_lines: int, repeats: int, goal_s: float | None = None) -> None:
    """verify (estimate included) beside gcodeparser's parse-only and rs274 -g, runs interleaved, with the ratios."""
    peers = [("gcodeparser parse only", [sys.executable, "-c", GCODEPARSER, str(path)]),
             ("LinuxCNC rs274 -g (C++ interpreter)", _rs274_cmd(path))]
    present = [(name, cmd) for name, cmd in peers if cmd is not None]
    ours, *theirs = _timed([_verify_cmd(path)] + [cmd for _, cmd in present], repeats)
    if ours[2].returncode not in (0, 1):
        print(f"  verify failed (exit {ours[2].returncode}): {ours[2].stderr[-500:]}")
        return
    _row("mill-console verify (estimate included)", n_lines, ours[0], ours[1])
    if goal_s is not None:
        print(f"    exit {ours[2].returncode}; goal: under {goal_s:g} s wall -> "
              f"{'met' if ours[0] < goal_s else 'NOT met'}")
    measured = dict(zip([name for name, _ in present], theirs))
    for name, cmd in peers:
        if cmd is None:
            print(f"  {name}: not installed, skipped")
            continue
        wall, cpu, res = measured[name]
        _row(name, n_lines, wall, cpu)
        print(f"    ratio (speed of verify / {name.split()[0]}): {wall / ours[0]:.2f}x wall, "
              f"{cpu / ours[1]:.2f}x cpu (goal >= {2 if 'gcodeparser' in name else 1}x)"
              f"{'' if res.returncode == 0 else f'  [peer exit {res.returncode}]'}")


def _row(name: str, n_lines: int, wall: float, cpu: float) -> None:
    print(f"  {name:52s} {wall:6.2f} s wall {n_lines / wall:10,.0f} lines/s   "
          f"({cpu:.2f} s cpu, {n_lines / cpu:,.0f} lines/cpu-s)")


if __name__ == "__main__":
    run(quick="--quick" in sys.argv)

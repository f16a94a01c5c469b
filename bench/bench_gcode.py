"""Decoder benchmark: `mill-console verify` throughput (whole processes) beside gcodeparser's parse-only rate."""

from __future__ import annotations

import math
import os
import random
import resource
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
    """CAM-like G1/G2/G3 program in inch; arcs in centre format, ends on their circle to 4 decimals."""
    rnd = random.Random(seed)
    out = ["G20 G17 G90 G94", "G0 X0 Y0 Z0.1", "G1 Z-0.05 F12"]
    x = y = 0.0
    while len(out) < n_lines - 1:
        r = rnd.random()
        if r < 0.6:
            x, y = x + rnd.uniform(-0.5, 0.5), y + rnd.uniform(-0.5, 0.5)
            out.append(f"G1 X{x:.4f} Y{y:.4f}")
            continue
        radius, a0 = rnd.uniform(0.1, 1.0), rnd.uniform(0, 2 * math.pi)
        cx, cy = x - radius * math.cos(a0), y - radius * math.sin(a0)
        a1 = a0 + rnd.uniform(0.2, 2.5) * (1 if r < 0.8 else -1)
        ex, ey = round(cx + radius * math.cos(a1), 4), round(cy + radius * math.sin(a1), 4)
        out.append(f"{'G3' if r < 0.8 else 'G2'} X{ex:.4f} Y{ey:.4f} I{cx - x:.4f} J{cy - y:.4f}")
        x, y = ex, ey
    out.append("M2")
    return "\n".join(out) + "\n"


_PYCACHE = [""]


def _env() -> dict:
    """Children cache their bytecode (in a temp dir, not the tree), as an installed package would."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), PYTHONPYCACHEPREFIX=_PYCACHE[0])
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def _timed(cmd: list[str], repeats: int) -> tuple[float, float, subprocess.CompletedProcess]:
    """Best wall time and its child CPU time over `repeats` whole-process runs (after one warm-up)."""
    best_wall, best_cpu, result = math.inf, math.inf, None
    env = _env()
    subprocess.run(cmd, capture_output=True, cwd=ROOT, env=env)
    for _ in range(repeats):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        result = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, env=env)
        wall = time.perf_counter() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        if wall < best_wall:
            best_wall, best_cpu = wall, cpu
    return best_wall, best_cpu, result


def _verify_cmd(path: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "console", "verify", str(path), "--profile", "lc30a", "--dialect", "ngc",
            "--json", *extra]


def run(quick: bool = False) -> None:
    n_lines = 20_000 if quick else 100_000
    repeats = 1 if quick else 3
    with tempfile.TemporaryDirectory() as tmp:
        _PYCACHE[0] = str(Path(tmp) / "pycache")
        _generated(Path(tmp) / "bench.ngc", n_lines, repeats, quick)
        _stellabee(repeats, quick)


def _generated(path: Path, n_lines: int, repeats: int, quick: bool) -> None:
    path.write_text(generate(n_lines))
    print(f"program: {n_lines} lines of G1/G2/G3 ({path.stat().st_size / 1e6:.1f} MB), "
          f"best of {repeats} whole-process runs (start-up included, bytecode cached), "
          f"load avg {os.getloadavg()[0]:.1f}")
    ours_wall, ours_cpu, res = _timed(_verify_cmd(path, "--no-estimate"), repeats)
    if res.returncode != 0:
        print(f"verify failed (exit {res.returncode}): {res.stderr[-500:]}{res.stdout[:500]}")
        return
    peer_wall, peer_cpu, _ = _timed([sys.executable, "-c", GCODEPARSER, str(path)], repeats)
    _row("mill-console verify (decode, arcs, extents)", n_lines, ours_wall, ours_cpu)
    _row("gcodeparser parse only", n_lines, peer_wall, peer_cpu)
    print(f"  ratio verify / gcodeparser: {peer_wall / ours_wall:.2f}x wall, {peer_cpu / ours_cpu:.2f}x cpu")
    if not quick:
        full_wall, full_cpu, _ = _timed(_verify_cmd(path), 1)
        _row("mill-console verify with the planner time estimate", n_lines, full_wall, full_cpu)


def _stellabee(repeats: int, quick: bool) -> None:
    if not STELLABEE.exists():
        print("stellabee1.ngc: corpus not present, skipped")
        return
    wall, cpu, res = _timed(_verify_cmd(STELLABEE, "--no-estimate"), repeats)
    print(f"stellabee1.ngc (169,220 lines, 3.2 MB): verify {wall:.2f} s wall, {cpu:.2f} s cpu, "
          f"exit {res.returncode} (goal < 3 s)")
    if not quick:
        wall, cpu, res = _timed(_verify_cmd(STELLABEE), 1)
        print(f"stellabee1.ngc with the planner time estimate: {wall:.2f} s wall, {cpu:.2f} s cpu")


def _row(name: str, n_lines: int, wall: float, cpu: float) -> None:
    print(f"  {name:52s} {wall:6.2f} s wall {n_lines / wall:10,.0f} lines/s   "
          f"({cpu:.2f} s cpu, {n_lines / cpu:,.0f} lines/cpu-s)")


if __name__ == "__main__":
    run(quick="--quick" in sys.argv)

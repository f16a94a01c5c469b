"""Bounded inputs: peak memory of `mill-console verify` on a 200 MB generated program (beside a 20 MB one),
and how a 1 GiB sparse file and /dev/zero are refused (time, memory, exit code, message)."""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

BENCH_DIR = Path(__file__).resolve().parent
MB = 1 << 20


def _generator():
    """The decoder benchmark's CAM-like program generator (one generator for every benchmark)."""
    spec = importlib.util.spec_from_file_location("bench_gcode_gen", BENCH_DIR / "bench_gcode.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.generate


def write_program(path: Path, target_bytes: int) -> int:
    """A program of about target_bytes: one generated block of moves repeated (each copy starts from X0 Y0)."""
    block = _generator()(20000, seed=3)
    head, body = block.split("\n", 3)[:3], block.split("\n", 3)[3]
    body = body.rsplit("N", 1)[0]                       # drop the M2: the copies go on
    body += "G0 X0 Y0\n"
    with open(path, "w", encoding="ascii") as f:
        f.write("\n".join(head) + "\n")
        while f.tell() < target_bytes:
            f.write(body)
        f.write("M2\n")
    return path.stat().st_size


def measure(args: list[str]) -> dict:
    """Run `mill-console ARGS` in a child; its exit code, wall time, peak RSS (its own, from wait4)."""
    start = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-m", "console", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    out = proc.stdout.read()
    err = proc.stderr.read()
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    result = {"exit": proc.returncode, "wall_s": time.perf_counter() - start, "peak_rss_mb": usage.ru_maxrss / 1024}
    try:
        obj = json.loads(out)
        result["message"] = obj.get("error") or (f"{obj.get('blocks')} blocks, ok={obj.get('ok')}, "
                                                 f"estimate {obj.get('estimated_time_s')} s")
    except ValueError:
        result["message"] = ""
    result["message"] = " / ".join(line.strip() for line in result["message"].splitlines())
    return result


def _line(label: str, size_mb: float, r: dict) -> None:
    print(f"  {label:40} {size_mb:8.1f} MB  exit {r['exit']}  {r['wall_s']:7.2f} s  "
          f"peak RSS {r['peak_rss_mb']:8.1f} MB  {r['message']}", flush=True)


def run(quick: bool = False) -> None:
    big_mb = 20 if quick else 200
    with tempfile.TemporaryDirectory(prefix="bench-inputs-") as tmp:
        tmp = Path(tmp)
        print(f"verify --json (the estimate included, as a user runs it, and without) on generated programs "
              f"(peer: a tenth of the size), and refusals; peak RSS of the verifying process (wait4); "
              f"load avg {os.getloadavg()[0]:.1f}", flush=True)
        for mb in (big_mb // 10, big_mb):
            path = tmp / f"prog_{mb}mb.nc"
            size = write_program(path, mb * MB)
            for extra, label in (([], "verify"), (["--no-estimate"], "verify --no-estimate")):
                r = measure(["verify", str(path), "--json", *extra])
                _line(f"{label}, {mb} MB program", size / MB, r)
            path.unlink()
        sparse = tmp / "sparse_1gib.nc"
        with open(sparse, "wb") as f:
            f.truncate(1 << 30)
        _line("verify, 1 GiB sparse file", (1 << 30) / MB, measure(["verify", str(sparse), "--json"]))
        _line("profile check /dev/zero", 0.0, measure(["profile", "check", "/dev/zero", "--json"]))
        _line("peer: verify --help (interpreter start)", 0.0, measure(["verify", "--help"]))

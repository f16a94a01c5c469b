"""Which Python 3.11+ on this PC runs the engine's kind of code fastest: `make` builds .venv with it.

The engine's cycle is plain Python: its cost per sample depends on how the interpreter was built
(docs/decisions.md "the interpreter"). On the same PC, a distribution's CPython (profile-guided,
libpython linked in) ran the 1 kHz cycle about 10 % cheaper than a default source build (libpython
shared, no PGO). So the venv is made with the candidate that runs a probe of the cycle's kind of work
(attributes, float arithmetic on small lists, calls, struct.pack_into) in the least CPU time, each
timed here, in its own process. Stdlib only: this runs before any venv exists.

    python3 tools/pick_python.py      # the table on stderr, the chosen interpreter on stdout
"""

from __future__ import annotations

import os
from typing import NamedTuple
import shutil
import subprocess
import sys

CANDIDATES = ("python3", "python3.11", "python3.12", "python3.13", "python3.14",
              "/usr/bin/python3", "/usr/local/bin/python3")
MIN_VERSION = (3, 11)
PROBE_TIMEOUT_S = 60.0
ROUNDS = 3                    # each usable candidate is timed this many times, in turn with the others

# Run by each candidate: its version, whether it can make a venv with pip, and the probe's best CPU time.
PROBE = r"""
import math, os, struct, sys, time
ok = True
try:
    import ensurepip, venv
except ImportError:
    ok = False

class Axis:
    def __init__(self):
        self.pos = [0.0, 0.0, 0.0]
        self.vel = [0.0, 0.0, 0.0]
        self.out = [0, 0, 0]
    def step(self, u, dt):
        p, v = self.pos, self.vel
        for i in range(3):
            a = u[i] - 0.5 * v[i]
            v[i] += a * dt
            p[i] += v[i] * dt
        return p

def sample(ax, buf, pack, k):
    u = (math.sin(k * 1e-3), 0.5, -0.25)
    p = ax.step(u, 1e-3)
    e0, e1, e2 = u[0] - p[0], u[1] - p[1], u[2] - p[2]
    out = ax.out
    out[0], out[1], out[2] = math.floor(e0 * 100 + 0.5), math.floor(e1 * 100 + 0.5), math.floor(e2 * 100 + 0.5)
    pack(buf, 0, k * 1e-3, p[0], p[1], p[2], e0, e1, e2, *out)

def probe(n):
    ax, buf, pack = Axis(), bytearray(256), struct.Struct("@7d3i").pack_into
    t0 = time.process_time()
    for k in range(n):
        sample(ax, buf, pack, k)
    return (time.process_time() - t0) / n * 1e6

probe(2000)                                       # warm up (3.11+ specialises hot code)
best = min(probe(20000) for _ in range(7))
print(sys.version_info[0], sys.version_info[1], int(ok), best, sys.version.split()[0],
      os.path.realpath(sys.executable))
"""


class Row(NamedTuple):
    path: str                 # as found on PATH
    real: str                 # the interpreter it runs (a pyenv shim is a script: this is what it ran)
    version: str
    us: float | None          # the probe's CPU per sample; None: not usable
    why: str                  # why not usable, or ""


def candidates() -> list[str]:
    """Each candidate found on this PC once (by its real path), in CANDIDATES order."""
    seen, out = set(), []
    for name in CANDIDATES:
        path = shutil.which(name)
        if path is None:
            continue
        real = os.path.realpath(path)
        if real not in seen:
            seen.add(real)
            out.append(path)
    return out


def measure(path: str) -> Row:
    """The probe's figure for one interpreter, or why it is not usable."""
    try:
        done = subprocess.run([path, "-c", PROBE], capture_output=True, text=True, timeout=PROBE_TIMEOUT_S)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return Row(path, path, "?", None, f"does not run ({exc})")
    if done.returncode != 0:
        first = next((line.strip() for line in done.stderr.splitlines() if line.strip()), "no output")
        return Row(path, path, "?", None, f"does not run: {first}")
    major, minor, venv_ok, us, version, real = done.stdout.split(maxsplit=5)
    real = real.strip()                       # the path may hold spaces: the rest of the line, once
    if (int(major), int(minor)) < MIN_VERSION:
        return Row(path, real, version, None, f"older than {'.'.join(map(str, MIN_VERSION))}")
    if venv_ok != "1":
        return Row(path, real, version, None, "cannot make a venv with pip (no ensurepip)")
    return Row(path, real, version, float(us), "")


def table(rounds: int = ROUNDS) -> list[Row]:
    """Every candidate measured now, each interpreter once (two names for one are one row).

    The usable ones are timed again, in turn, `rounds` times in all, and each keeps its best: a burst of
    load on the host during one candidate's turn must not hand the choice to another.
    """
    rows, seen = [], set()
    for path in candidates():
        row = measure(path)
        if row.real not in seen:
            seen.add(row.real)
            rows.append(row)
    for _ in range(rounds - 1):
        rows = [_better(row, measure(row.path)) if row.us is not None else row for row in rows]
    return rows


def _better(row: Row, again: Row) -> Row:
    return again if again.us is not None and again.us < row.us else row


def fastest(rows: list[Row]) -> str | None:
    usable = [(row.us, i, row.path) for i, row in enumerate(rows) if row.us is not None]
    return min(usable)[2] if usable else None


def describe(rows: list[Row], chosen: str | None) -> list[str]:
    lines = [f"interpreters on this PC, the engine-like probe's CPU per sample (best of 7 x {ROUNDS} rounds, "
             "lower is better):"]
    best = min((row.us for row in rows if row.us is not None), default=None)
    for row in rows:
        mark = "  <- chosen" if row.path == chosen else ""
        figure = f"{row.us:6.2f} us  ({row.us / best:.2f}x the fastest)" if row.us is not None else row.why
        lines.append(f"  {row.path:<42} {row.version:<8} {figure}{mark}")
    return lines


def main() -> int:
    rows = table()
    chosen = fastest(rows)
    print("\n".join(describe(rows, chosen)), file=sys.stderr)
    if chosen is None:
        print(f"no Python {'.'.join(map(str, MIN_VERSION))}+ that can make a venv was found", file=sys.stderr)
        return 1
    print(chosen)
    return 0


if __name__ == "__main__":
    sys.exit(main())

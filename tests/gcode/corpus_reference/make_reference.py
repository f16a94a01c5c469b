"""Development aid, run by hand (needs LinuxCNC's rs274): the corpus reference the corpus test compares against.

For every .ngc file of ../shared/corpus/linuxcnc, runs `rs274 -g FILE` (in the file's directory, so
`O<name> call` finds its neighbours, as LinuxCNC's own tests run it) and records whether LinuxCNC's
interpreter accepts it standalone and, if so, its feed and rapid path lengths in mm from the canonical
calls (STRAIGHT_TRAVERSE, STRAIGHT_FEED, ARC_FEED; helix length hypot(r * sweep, rise)).
Writes reference.json beside this file. Usage: python tests/gcode/corpus_reference/make_reference.py [CORPUS]
"""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
CORPUS = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE.parents[3] / "shared" / "corpus" / "linuxcnc"
NUMBER = re.compile(r"-?\d+(?:\.\d+)?")
PLANES = {"XY": (0, 1, 2), "YZ": (1, 2, 0), "XZ": (2, 0, 1)}    # LinuxCNC's canon: XZ plane is (Z, X), normal Y
CALL = re.compile(r"^\s*\d+\s+N\S*\s+(\w+)\((.*)\)\s*$")


def lengths(output: str) -> tuple[float, float, int]:
    """(feed_mm, rapid_mm, motion calls) of rs274 -g output."""
    scale, plane = 1.0, "XY"
    pos = [0.0, 0.0, 0.0]
    feed = rapid = 0.0
    count = 0
    for line in output.splitlines():
        m = CALL.match(line)
        if m is None:
            continue
        name, args = m.groups()
        if name == "USE_LENGTH_UNITS":
            scale = 25.4 if "INCHES" in args else 1.0
        elif name == "SELECT_PLANE":
            plane = args.replace("CANON_PLANE_", "").strip()
        elif name in ("STRAIGHT_TRAVERSE", "STRAIGHT_FEED"):
            end = [float(v) * scale for v in NUMBER.findall(args)[:3]]
            d = math.dist(pos, end)
            if name == "STRAIGHT_FEED":
                feed += d
            else:
                rapid += d
            pos, count = end, count + 1
        elif name == "ARC_FEED":
            v = [float(x) for x in NUMBER.findall(args)]
            i1, i2, n = PLANES[plane]
            end = [0.0, 0.0, 0.0]
            end[i1], end[i2], end[n] = v[0] * scale, v[1] * scale, v[5] * scale
            c1, c2, rot = v[2] * scale, v[3] * scale, int(v[4])
            feed += arc_length(pos, end, (c1, c2), rot, (i1, i2, n))
            pos, count = end, count + 1
    return feed, rapid, count


def arc_length(start, end, centre, rotation: int, axes) -> float:
    i1, i2, n = axes
    r = math.hypot(start[i1] - centre[0], start[i2] - centre[1])
    a0 = math.atan2(start[i2] - centre[1], start[i1] - centre[0])
    a1 = math.atan2(end[i2] - centre[1], end[i1] - centre[0])
    sweep = (a1 - a0) if rotation > 0 else (a0 - a1)
    sweep %= 2 * math.pi
    if sweep < 1e-12:
        sweep = 2 * math.pi
    sweep += 2 * math.pi * (abs(rotation) - 1)
    return math.hypot(r * sweep, end[n] - start[n])


def reference(path: Path) -> dict:
    try:
        run = subprocess.run(["rs274", "-g", path.name], cwd=path.parent, stdin=subprocess.DEVNULL,
                             capture_output=True, text=True, errors="replace", timeout=120)
    except subprocess.TimeoutExpired:
        return {"accepted": False, "why": "rs274 timed out"}
    if run.returncode != 0:
        last = [ln for ln in (run.stdout + run.stderr).splitlines() if ln.strip() and "ON_RESET" not in ln]
        return {"accepted": False, "why": (last[-2] if len(last) > 1 else "rs274 failed")[:200]}
    feed, rapid, count = lengths(run.stdout)
    return {"accepted": True, "feed_mm": round(feed, 9), "rapid_mm": round(rapid, 9), "moves": count}


def main() -> None:
    files = sorted(p for p in CORPUS.rglob("*.ngc") if p.is_file())
    out = {str(p.relative_to(CORPUS)): reference(p) for p in files}
    version = subprocess.run(["dpkg-query", "-W", "-f", "${Version}", "linuxcnc-uspace"], capture_output=True,
                             text=True).stdout.strip()
    doc = {"generated_by": "tests/gcode/corpus_reference/make_reference.py", "rs274": f"linuxcnc-uspace {version}",
           "files": out}
    (HERE / "reference.json").write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n")
    accepted = sum(1 for v in out.values() if v["accepted"])
    print(f"{len(out)} files, {accepted} accepted by rs274 standalone")


if __name__ == "__main__":
    main()

"""Development aid, run by hand (needs LinuxCNC's rs274): the corpus reference the corpus test compares against.

For every .ngc file of ../shared/corpus/linuxcnc, runs `rs274 -g FILE` (in the file's directory, so
`O<name> call` finds its neighbours, as LinuxCNC's own tests run it) and records whether LinuxCNC's
interpreter accepts it standalone and, if so, its feed and rapid path lengths in mm from the canonical
calls (STRAIGHT_TRAVERSE, STRAIGHT_FEED, ARC_FEED; helix length hypot(r * sweep, rise)) in machine
coordinates (the offsets rs274 reports added back).
Writes reference.json beside this file. Usage: python tests/gcode/corpus_reference/make_reference.py [CORPUS]
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2]))
from tests.gcode.rs274_canon import read_rs274  # noqa: E402  (run as a script from anywhere)

CORPUS = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE.parents[3] / "shared" / "corpus" / "linuxcnc"


def lengths(output: str) -> tuple[float, float, int]:
    """(feed_mm, rapid_mm, motion calls) of rs274 -g output, measured in machine coordinates.

    rs274 prints program coordinates; when an offset changes (G10 L2, G92, G43, a rotation) its frame jumps
    without the machine moving, so the lengths are those rs274_canon measures with the offsets added back
    (what the machine travels, and what verify measures).
    """
    ref = read_rs274(output, machine_mm=True)
    feed = sum(d for d, f in zip(ref.lengths, ref.feeds) if f)
    rapid = sum(d for d, f in zip(ref.lengths, ref.feeds) if not f)
    return feed, rapid, len(ref.moves)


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

"""Golden cases marked compare=linuxcnc: our moves equal the canonical moves LinuxCNC's rs274 printed (linuxcnc.txt).

linuxcnc.txt is what `rs274 -g program.nc` printed, stored so that this test does not need rs274. The cases are
metric programs on the metric profile, so rs274's numbers (program units, no offsets) compare directly.
"""

import re
from pathlib import Path

import numpy as np
import pytest

from console.gcode import decode_file
from console.gcode.canon import Kind
from console.profile import load_profile

GOLDEN = Path(__file__).parent / "golden"
CASES = sorted(p.name for p in GOLDEN.iterdir()
               if (p / "case.txt").exists() and "compare=linuxcnc" in (p / "case.txt").read_text())
NUMBER = re.compile(r"-?\d+\.\d+")


def linuxcnc_moves(text: str) -> tuple[list[tuple], bool]:
    """(end points of the motion calls, whether rs274 reported an error)."""
    moves, error = [], False
    for line in text.splitlines():
        if line.startswith("#") or not line.strip():
            continue
        if "STRAIGHT_" in line:
            moves.append(tuple(float(v) for v in NUMBER.findall(line)[:3]))
        elif "ARC_FEED" in line:
            raise AssertionError("arcs: extend this parser before using them in a compare=linuxcnc case")
        elif not line.startswith(" "):
            error = True
    return moves, error


def _dedup(moves: list[tuple]) -> list[tuple]:
    """rs274 prints a zero-length move for G1 with no axis words; we emit none."""
    out, prev = [], (0.0, 0.0, 0.0)
    for m in moves:
        if max(abs(a - b) for a, b in zip(m, prev)) > 1e-9:
            out.append(m)
        prev = m
    return out


def test_cases_exist():
    assert len(CASES) >= 9


@pytest.mark.parametrize("name", CASES)
def test_moves_equal_linuxcnc(name):
    case = GOLDEN / name
    ref, ref_error = linuxcnc_moves((case / "linuxcnc.txt").read_text())
    program = decode_file(case / "program.nc", load_profile("bench-mill-mm"), "ngc")
    ours = [tuple(float(v) for v in r["end"]) for r in program.blocks
            if r["kind"] in (int(Kind.RAPID), int(Kind.LINE))]
    ours, ref = _dedup(ours), _dedup(ref)
    assert len(ours) == len(ref), (ours, ref)
    assert np.allclose(np.array(ours).reshape(-1, 3), np.array(ref).reshape(-1, 3), rtol=0, atol=5e-5), (ours, ref)
    assert bool(program.errors) == ref_error, program.errors

"""Golden folders with rs274.txt: our moves (machine coordinates) equal LinuxCNC's canonical moves, and a block
LinuxCNC refuses is refused by us on the same line. rs274.txt was written by tests/gcode/rs274_golden.py; this
test only reads it (no LinuxCNC needed)."""

from pathlib import Path

import pytest

from console.gcode import decode_file
from console.profile import load_profile
from tests.gcode.rs274_canon import differences, our_moves, read_rs274, without_zero_moves
from tests.gcode.test_gcode_golden import _options, machine_of

GOLDEN = Path(__file__).parent / "golden"
CASES = sorted(p.name for p in GOLDEN.iterdir() if (p / "rs274.txt").exists())
TOL = 2e-4          # rs274 prints 4 decimals


def test_the_issue_cases_are_here():
    for name in ("tool_length_g43", "g28_g30_stored", "g10_g92_coordinate_systems", "cutter_comp_corners",
                 "cutter_comp_gouge", "g73_g85_g89_cycles"):
        assert name in CASES


@pytest.mark.parametrize("name", CASES)
def test_moves_and_errors_equal_linuxcnc(name):
    case = GOLDEN / name
    opts = _options(case)
    profile = load_profile(opts["profile"])
    program = decode_file(case / "program.nc", profile, opts["dialect"] or None, machine=machine_of(case, opts))
    ref = read_rs274((case / "rs274.txt").read_text(), profile.units == "mm")
    blocks = program.blocks
    if ref.error is not None:
        lines = (case / "program.nc").read_text().split("\n")
        assert program.errors, f"LinuxCNC refused {ref.error_block!r}: {ref.error}"
        first = program.errors[0]
        assert lines[first.line - 1].strip() == ref.error_block, (first, ref.error)
        blocks = blocks[blocks["line"] < first.line]
    else:
        assert program.errors == []
    ref_moves, ours = without_zero_moves(ref.moves), without_zero_moves(our_moves(blocks))
    if ref.error is not None:            # LinuxCNC stops at the error; we report the rest of the file too
        ours = ours[:len(ref_moves)]
    problem = differences(ref_moves, ours, TOL)
    assert problem is None, problem

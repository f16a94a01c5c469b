"""Golden interpreter cases: tests/gcode/golden/<case>/program.nc in, expected.txt (blocks or errors) beside it.

Regenerate after a deliberate change with GCODE_GOLDEN_UPDATE=1, then read every diff before committing.
"""

import os
from pathlib import Path

import pytest

from console.gcode import decode_file
from console.gcode.dump import format_program
from console.gcode.machine_data import MachineData
from console.gcode.tools import parse_tool_table
from console.gcode.varfile import parse_var
from console.profile import load_profile

GOLDEN = Path(__file__).parent / "golden"
CASES = sorted(p.name for p in GOLDEN.iterdir() if (p / "program.nc").exists())


def _options(case: Path) -> dict:
    opts = {"profile": "lc30a", "dialect": "ngc"}
    cfg = case / "case.txt"
    if cfg.exists():
        for item in cfg.read_text().split():
            key, _, value = item.partition("=")
            opts[key] = value
    return opts


def machine_of(case: Path, opts: dict) -> MachineData:
    """case.txt's tool_table=FILE and var=FILE (files in the case folder), as --tool-table and the .var file."""
    tools = parse_tool_table((case / opts["tool_table"]).read_text(), opts["tool_table"]) \
        if "tool_table" in opts else MachineData().tools
    params = parse_var((case / opts["var"]).read_text()) if "var" in opts else {}
    return MachineData(tools, params)


@pytest.mark.parametrize("name", CASES)
@pytest.mark.parametrize("fast", [True, False], ids=["fast", "slow"])
def test_golden(name, fast):
    case = GOLDEN / name
    opts = _options(case)
    program = decode_file(case / "program.nc", load_profile(opts["profile"]), opts["dialect"] or None, fast=fast,
                          machine=machine_of(case, opts))
    got = format_program(program)
    expected = case / "expected.txt"
    if os.environ.get("GCODE_GOLDEN_UPDATE") and fast:
        expected.write_text(got)
    assert got == expected.read_text()

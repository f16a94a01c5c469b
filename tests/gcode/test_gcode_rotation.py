"""G10 L2 R: a turned coordinate system (the golden case g10_rotation holds LinuxCNC's moves); what we refuse in it."""

import pytest

from console.gcode import decode_text
from console.gcode.machine_data import MachineData
from console.gcode.varfile import format_var, parse_var
from console.profile import load_profile


@pytest.fixture(scope="module")
def mm():
    return load_profile("bench-mill-mm")


def _codes(program):
    return [(e.line, e.code) for e in program.errors]


def test_a_turned_system_turns_absolute_and_incremental_moves(mm):
    program = decode_text("G21 F100\nG10 L2 P1 X10 R90\nG0 X1 Y0\nG91 G1 X2\nM2\n", mm, "ngc")
    assert program.ok
    ends = [tuple(round(float(v), 9) for v in b["end"]) for b in program.blocks if b["kind"] in (0, 1)]
    assert ends == [(10.0, 1.0, 0.0), (10.0, 3.0, 0.0)]


def test_arcs_off_the_xy_plane_are_refused_in_a_turned_system(mm):
    start = "G21 F100\nG10 L2 P1 R60\nG0 X0 Y0 Z0\n"
    assert _codes(decode_text(start + "G18 G2 X1 Z1 I0.5 K0.5\nM2\n", mm, "ngc")) == [(4, "E067")]
    assert _codes(decode_text(start + "G19 G3 Y1 Z1 J0.5 K0.5\nM2\n", mm, "ngc")) == [(4, "E067")]
    assert _codes(decode_text(start + "G10 L2 P1 R0\nG18 G2 X1 Z1 I0.5 K0.5\nM2\n", mm, "ngc")) == []


def test_r_in_g10_l20_is_refused_as_linuxcnc(mm):
    assert _codes(decode_text("G21\nG10 L20 P1 X0 R30\nM2\n", mm, "ngc")) == [(2, "E062")]


def test_the_rotation_is_a_parameter_and_persists(mm):
    program = decode_text("G21\nG10 L2 P2 R30\n#1=#5250\nG10 L2 P1 R[#1 + 1]\nG0 X1\nM2\n", mm, "ngc")
    assert program.ok
    params = program.params
    assert params[5230] == 31.0 and params[5250] == 30.0
    again = decode_text("G21\nG0 X1\nM2\n", mm, "ngc", machine=MachineData(params=parse_var(format_var(params))))
    end = again.blocks[again.blocks["kind"] == 0]["end"][0]
    assert float(end[0]) == pytest.approx(0.857167301) and float(end[1]) == pytest.approx(0.515038075)

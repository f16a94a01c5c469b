"""Tool table and .var file reading, the machine state every block carries, and the parameters a program leaves."""

import pytest

from console.gcode import MdiSession, decode_text
from console.gcode.canon import Kind
from console.gcode.machine_data import MachineData
from console.gcode.tools import ToolTableError, parse_tool_table
from console.gcode.varfile import VarFileError, format_var, parse_var
from console.profile import load_profile


@pytest.fixture(scope="module")
def lc30a():
    return load_profile("lc30a")


def test_tool_table_reads_linuxcnc_lines():
    table = parse_tool_table("T1 P1 Z0.511 D0.125 ;1/8 end mill\n\n; a comment line\nT99999 P123 Z+0.1\n")
    assert table.get(1).offset == (0.0, 0.0, 0.511) and table.get(1).diameter == 0.125
    assert table.get(1).comment == "1/8 end mill" and table.get(99999).pocket == 123
    assert table.get(2) is None and table.get(0).number == 0       # T0 is the empty spindle


def test_bad_tool_table_names_every_bad_line():
    with pytest.raises(ToolTableError) as exc:
        parse_tool_table("T1 P1 Z0.5\nP2 Z1\nT3 K4\nT1 Z0\nT4 D-1\n", "x.tbl")
    assert [p.split(":")[0] for p in exc.value.problems] == ["line 2", "line 3", "line 4", "line 5"]


def test_var_file_round_trip_and_errors():
    params = parse_var("5161\t1.5\n5221 -2\n")
    assert params == {5161: 1.5, 5221: -2.0}
    assert parse_var(format_var(params)) == params
    with pytest.raises(VarFileError):
        parse_var("5161 x\n")


def test_tool_not_in_table_is_an_error_on_its_line(lc30a):
    program = decode_text("G20\nT1 M6\nT5\nM2\n", lc30a, "ngc",
                          machine=MachineData(parse_tool_table("T1 P1 Z0.5\n", "t.tbl")))
    assert [(e.line, e.code) for e in program.errors] == [(3, "E060")]
    assert "t.tbl" in program.errors[0].message


def test_no_tool_table_means_rs274s_standalone_sample_tools_with_a_warning(lc30a):
    assert decode_text("G20\nG0 X1\nM2\n", lc30a, "ngc").ok
    program = decode_text("G20\nT1 M6\nG43\nT1\nG0 Z0\nM2\n", lc30a, "ngc")
    assert program.ok and [(w.line, w.code) for w in program.warnings] == [(2, "W012")]     # once per tool
    assert float(program.blocks[program.blocks["kind"] == Kind.RAPID]["end"][0][2]) == pytest.approx(0.511)
    assert [(e.line, e.code) for e in decode_text("G20\nT4 M6\nM2\n", lc30a, "ngc").errors] == [(2, "E060")]
    empty_file = MachineData(parse_tool_table("", "t.tbl"))         # a table that exists but is empty: no samples
    assert [e.code for e in decode_text("G20\nT1 M6\nM2\n", lc30a, "ngc", machine=empty_file).errors] == ["E060"]


def test_spindle_and_coolant_ride_on_every_block(lc30a):
    program = decode_text("G20 F10\nS1200 M3\nG1 X1\nM8\nG1 Y1\nM7\nM9 M5\nG1 X0\nM2\n", lc30a, "ngc")
    rows = {int(r["line"]): (float(r["spindle_rpm"]), int(r["spindle_dir"]), int(r["coolant"]))
            for r in program.blocks if r["kind"] in (Kind.LINE, Kind.END)}
    assert rows == {3: (1200.0, 1, 0), 5: (1200.0, 1, 1), 8: (1200.0, 0, 0), 9: (1200.0, 0, 0)}


def test_stored_positions_come_from_and_go_to_the_parameters(lc30a):
    machine = MachineData(params={5161: 1.0, 5162: 2.0, 5163: 0.5, 5999 - 400: 7.0})
    program = decode_text("G20\nG28\nG0 X3 Y3 Z0\nG30.1\nG10 L2 P2 X0.5\nM2\n", lc30a, "ngc", machine=machine)
    assert program.ok, program.errors
    assert tuple(program.blocks[program.blocks["kind"] == Kind.RAPID][0]["end"]) == (1.0, 2.0, 0.5)
    assert (program.params[5181], program.params[5182], program.params[5183]) == (3.0, 3.0, 0.0)
    assert program.params[5241] == 0.5 and program.params[5599] == 7.0      # G55 X; unrelated entries kept


def test_mdi_flushes_what_cutter_compensation_holds_back(lc30a):
    mdi = MdiSession(lc30a, "ngc", machine=MachineData(parse_tool_table("T1 P1 D0.25\n")))
    assert mdi.execute("G20 F10 T1 M6", (0, 0, 0)).ok
    line = mdi.execute("G41 D1 G1 X1", (0, 0, 0))
    assert line.ok and len(line.blocks) == 1                 # the entry move is not kept waiting

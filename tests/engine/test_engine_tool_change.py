"""M6 is a manual tool change: the program stops like M0 with a tool_change event naming the tool, Cycle Start goes on."""

import pytest

from console.engine import AutoState as A, TaskState as S
from console.gcode import decode_text
from console.gcode.machine_data import MachineData
from console.gcode.tools import parse_tool_table

PROGRAM = "G20 G90 F12\nG0 X0.5 Y0.5 Z-0.1\nT2 M6\nG1 X1.0\nM2\n"


def _blocks(profile):
    tools = parse_tool_table("T2 P2 D0.0625 Z0.1 ;1/16 end mill\n", "t.tbl")
    program = decode_text(PROGRAM, profile, "ngc", machine=MachineData(tools))
    assert program.ok, program.errors
    return program


def test_m6_stops_until_resume_and_names_the_tool(homed):
    program = _blocks(homed.profile)
    assert homed.load_program(program.blocks, "tools", tools=program.tool_comments).ok
    assert homed.run().ok
    assert homed.wait_until(lambda s: s.auto_state == A.STOPPED, 120.0, 0.02), homed.status()
    st = homed.status()
    assert st.line == 3 and st.commanded_pos == pytest.approx((0.5, 0.5, -0.1))
    homed.sleep(1.0)                                      # nothing moves while the operator changes the tool
    assert homed.status().commanded_pos == pytest.approx((0.5, 0.5, -0.1))
    changes = [e for e in homed.events() if e.kind == "tool_change"]
    assert [(e.data["tool"], e.data["comment"], e.data["line"]) for e in changes] == [(2, "1/16 end mill", 3)]
    assert homed.resume().ok
    assert homed.wait_until(lambda s: s.state == S.IDLE, 120.0, 0.02), homed.status()
    assert homed.status().commanded_pos[0] == pytest.approx(1.0)

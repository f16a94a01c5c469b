"""What a verified program that may not start says, in `verify` and in the console: the real reason, never a guess."""

import pytest

from console.commands.verify import _why_not_inside
from console.gcode import decode_text
from console.gcode.verify import report_for
from console.profile import load_profile
from console.ui.rules import program_problem

TURNS_A = "G21 G90\nG1 X1 Y1 F100\nG1 A90\nM2\n"
LEAVES_X = "G21 G90\nG1 X-9999 F100\nM2\n"
BOTH = "G21 G90\nG1 X1 Y1 F100\nG1 A90\nG1 X-9999\nM2\n"


@pytest.fixture(scope="module")
def mm():
    return load_profile("bench-mill-mm")


def _report(text, profile):
    return report_for("p.ngc", decode_text(text, profile, "ngc"), profile, estimate=False)


def test_an_axis_the_machine_lacks_is_not_blamed_on_the_offsets(mm):
    report = _report(TURNS_A, mm)
    assert report.ok and not report.within_soft_limits
    assert [w.line for w in report.missing_axis_moves] == [3] and report.offset_limit_hits == []
    why = _why_not_inside(report)
    assert "axis this machine does not have (line 3)" in why and "cannot run here" in why
    assert "work offset" not in why
    problem = program_problem(report)
    assert problem.startswith("cannot run on this machine: line 3: A turns to 90 degrees")


def test_a_path_outside_the_limits_still_points_at_the_work_offset(mm):
    report = _report(LEAVES_X, mm)
    assert report.missing_axis_moves == [] and [w.line for w in report.offset_limit_hits] == [2]
    assert "until a work offset brings it inside" in _why_not_inside(report)
    assert "does not have" not in _why_not_inside(report)
    assert program_problem(report).startswith("leaves the soft limits: line 2")


def test_both_reasons_are_given_when_both_hold(mm):
    why = _why_not_inside(_report(BOTH, mm))
    assert "does not have (line 3)" in why and "work offset" in why

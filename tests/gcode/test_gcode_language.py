"""The LinuxCNC language layer: loop limit, recursion, subroutine path, file-sub diagnostics, read-only
parameters, M98 errors, MDI parameters, and the fast path leaving such programs to the interpreter."""

import dataclasses

import pytest

from console.gcode import MdiSession, decode_text
from console.gcode.canon import Kind
from console.gcode.fastpath import FastPath
from console.gcode.interp import Interp
from console.profile import load_profile

MM = load_profile("bench-mill-mm")


def _ends(program) -> list[tuple]:
    return [tuple(round(float(v), 6) for v in r["end"]) for r in program.blocks
            if r["kind"] in (int(Kind.RAPID), int(Kind.LINE))]


def test_endless_loop_stops_at_the_profiles_loop_limit_naming_the_line():
    profile = dataclasses.replace(MM, loop_limit=500)
    text = "G21 G1 F100\no1 while [1]\nG91 G1 X1\no1 endwhile\nM2\n"
    program = decode_text(text, profile, "ngc")
    assert [e.code for e in program.errors] == ["E080"]
    assert program.errors[0].line in (2, 3, 4) and "loop_limit" in program.errors[0].message
    moves = len(program.blocks)
    assert 100 < moves <= 500                      # it ran until the limit, not one pass and not forever


def test_a_long_loop_within_the_limit_runs_to_its_end():
    profile = dataclasses.replace(MM, loop_limit=20000)
    text = "G21 G1 F100\n#1=0\no1 while [#1 LT 5000]\n#1=[#1+1]\no1 endwhile\nG1 X#1\nM2\n"
    program = decode_text(text, profile, "ngc")
    assert program.errors == [] and _ends(program) == [(5000.0, 0.0, 0.0)]


def test_runaway_recursion_is_refused():
    text = "o<r> sub\no<r> call\no<r> endsub\no<r> call\nM2\n"
    program = decode_text(text, MM, "ngc")
    assert [e.code for e in program.errors] == ["E080"] and "nested" in program.errors[0].message


def test_subroutine_files_come_from_the_profiles_subroutine_path(tmp_path):
    subs = tmp_path / "subs"
    subs.mkdir()
    (subs / "peck.ngc").write_text("o<peck> sub\nG1 Z[-#1]\nG1 Z0\no<peck> endsub\n")
    text = "G21 G1 F100\no<peck> call [2]\nG1 X1\nM2\n"
    missing = decode_text(text, MM, "ngc")
    assert [e.code for e in missing.errors] == ["E081"] and "peck.ngc" in missing.errors[0].message
    found = decode_text(text, dataclasses.replace(MM, subroutine_path=(str(subs),)), "ngc")
    assert found.errors == []
    assert _ends(found) == [(0.0, 0.0, -2.0), (0.0, 0.0, 0.0), (1.0, 0.0, 0.0)]
    assert [int(r["line"]) for r in found.blocks[:2]] == [2, 2]     # a file sub's moves carry the call's line


def test_an_error_inside_a_subroutine_file_names_that_file_and_line(tmp_path):
    (tmp_path / "bad.ngc").write_text("(bad)\no<bad> sub\nG1 X1\nG1 Q5\no<bad> endsub\n")
    profile = dataclasses.replace(MM, subroutine_path=(str(tmp_path),))
    program = decode_text("G21 G1 F100\no<bad> call\nM2\n", profile, "ngc")
    assert program.errors and program.errors[0].line == 2
    assert "bad.ngc line 4" in program.errors[0].message


@pytest.mark.parametrize("text, code", [
    ("#5420 = 1\nM2\n", "E014"),                 # current position: read-only
    ("#<_x> = 1\nM2\n", "E014"),
    ("#5603 = 1\nM2\n", "E014"),
    ("G1 X#<nowhere> F10\nM2\n", "E014"),
    ("M98 P1000\nM2\n", "E081"),                 # no O1000 ... M99 in the file
    ("M98 P1000 X1\nM2\nO1000\nM99\n", "E013"),  # M98 with other words
    ("o100 endif\nM2\n", "E013"),
    ("o100 sub\nM99\no100 endsub\no100 call\nM2\n", "E013"),
])
def test_language_errors(text, code):
    program = decode_text(text, MM, "ngc")
    assert [e.code for e in program.errors][:1] == [code], program.errors


def test_a_bad_line_leaves_its_settings_undone():
    program = decode_text("G21 G1 F100\n#1 = 5 G1 X1 Q3\nG1 X#1\nM2\n", MM, "ngc")
    assert [e.line for e in program.errors] == [2]
    assert _ends(program) == [(0.0, 0.0, 0.0)]       # #1 is still 0 after the refused line


def test_mdi_keeps_parameters_between_lines():
    session = MdiSession(MM, "ngc")
    assert session.execute("#<_d> = 2.5", (0.0, 0.0, 0.0)).errors == []
    program = session.execute("G21 G1 X#<_d> F100", (0.0, 0.0, 0.0))
    assert program.errors == [] and _ends(program) == [(2.5, 0.0, 0.0)]


PLAIN = b"G1 X1 F10\nG1 X2\nG1 X3\nG1 X4\nG1 X5\n"


@pytest.mark.parametrize("text", [PLAIN + b"G1 X#1\n", PLAIN + b"o1 sub\nG1 X1\no1 endsub\n",
                                  PLAIN + b"M98 P1\n"])
def test_fast_path_leaves_programs_with_parameters_or_o_words_to_the_interpreter(text):
    interp = Interp(MM, "ngc")
    fast = FastPath(interp, text, text.count(b"\n"))
    assert fast.run_from(0) == 0 and len(interp.out.array()) == 0


def test_fast_path_still_takes_plain_programs():
    interp = Interp(MM, "ngc")
    assert FastPath(interp, PLAIN + b"G1 X6\n", 6).run_from(0) == 6


def test_mdi_refuses_o_words_saying_why():
    program = MdiSession(MM, "ngc").execute("o100 call", (0.0, 0.0, 0.0))
    assert [e.code for e in program.errors] == ["E013"] and "MDI" in program.errors[0].message


@pytest.mark.parametrize("count, runs", [("2.5", 2), ("2.7", 3), ("3.5", 4), ("0.4", 0), ("-1", 0)])
def test_repeat_counts_round_as_linuxcnc(count, runs):
    """rs274 -g ran these bodies 2, 3, 4, 0 and 0 times."""
    program = decode_text(f"G21 G1 F100\no7 repeat [{count}]\nG91 G1 Y1\no7 endrepeat\nM2\n", MM, "ngc")
    assert program.errors == [] and len(_ends(program)) == runs


def test_value_and_value_returned_are_read_only():
    program = decode_text("#<_value> = 1\nM2\n", MM, "ngc")
    assert [e.code for e in program.errors] == ["E014"]


def test_names_take_any_printable_character_but_the_closing_bracket():
    """rs274 -g accepts #<tube-cut> and o<p-h> (corpus: plasmac/metric_pipe.ngc, probe-hole.ngc)."""
    text = "#<tube-cut>=2\nG21 G1 X#<tube-cut> F100\no<p-h> sub\nG1 Z1\no<p-h> endsub\no<p-h> call\nM2\n"
    program = decode_text(text, MM, "ngc")
    assert program.errors == [] and _ends(program) == [(2.0, 0.0, 0.0), (2.0, 0.0, 1.0)]


def test_a_file_subroutine_name_cannot_leave_the_search_path(tmp_path):
    (tmp_path / "evil.ngc").write_text("o<evil> sub\nG1 X1\no<evil> endsub\n")
    inner = tmp_path / "subs"
    inner.mkdir()
    profile = dataclasses.replace(MM, subroutine_path=(str(inner),))
    program = decode_text("G21 G1 F100\no<../evil> call\nM2\n", profile, "ngc")
    assert [e.code for e in program.errors] == ["E081"]


def test_a_sub_returning_nothing_clears_value():
    """rs274 -g: after o1 (endsub [5]) then o2 (endsub), #<_value> and #<_value_returned> read 0."""
    text = "G21 G1 F100\no1 sub\no1 endsub [5]\no2 sub\no2 endsub\no1 call\nG1 X#<_value>\no2 call\n" \
           "G1 Y#<_value> Z#<_value_returned>\nM2\n"
    program = decode_text(text, MM, "ngc")
    assert program.errors == [] and _ends(program) == [(5.0, 0.0, 0.0), (5.0, 0.0, 0.0)]


def test_break_in_a_repeat_is_refused_as_linuxcnc():
    """rs274 -g: "no matching while/do label: 'o1 break' (found 'repeat' in line 2)"."""
    program = decode_text("G21 G1 F100\no1 repeat [3]\nG91 G1 X1\no1 break\no1 endrepeat\nM2\n", MM, "ngc")
    assert [(e.line, e.code) for e in program.errors] == [(4, "E013")]

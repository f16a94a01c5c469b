"""Tape marks and text that must not vanish: % only first and last, text after the end warns, BOM skipped."""

import pytest

from console.gcode import decode_text
from console.gcode.verify import report_for
from console.profile import load_profile


@pytest.fixture(scope="module")
def lc30a():
    return load_profile("lc30a")


def _long_program(n: int) -> list[str]:
    return [f"G1 X{i * 0.001:.4f} Y{(i % 7) * 0.01:.4f}" for i in range(n)]


def test_a_percent_line_in_the_middle_is_refused_naming_it(lc30a):
    lines = ["%", "(Fusion 360 MPCNC post)", "G20 G90 F20", "% vfd enable", *_long_program(200), "M30", "%"]
    report = report_for("t", decode_text("\n".join(lines) + "\n", lc30a, "ngc"), lc30a)
    assert not report.ok
    assert [(e.line, e.code) for e in report.program.errors] == [(4, "E051")]
    assert report.feed_length > 0.1              # the rest of the program is still read and measured


def test_opening_and_closing_marks_are_the_program_ends(lc30a):
    text = "\n%\nG20 F10\nG1 X1\n%\n(trailer)\n\n"
    program = decode_text(text, lc30a, "ngc")
    assert program.ok and program.warnings == []           # the closing % ends it as M2 does
    assert len(program.blocks) == 1


def test_percent_after_m2_is_part_of_the_ignored_tail(lc30a):
    program = decode_text("G20 F10\nG1 X1\nM2\n%\n", lc30a, "ngc")
    assert program.ok and program.warnings == []


@pytest.mark.parametrize("tail, line", [("G1 X2\n", 4), ("(just a comment)\n\nG1 X2\n", 6)])
def test_text_after_the_end_warns_on_its_first_line_with_words(lc30a, tail, line):
    program = decode_text("G20 F10\nG1 X1\nM2\n" + tail, lc30a, "ngc")
    assert [(w.line, w.code) for w in program.warnings] == [(line, "W002")]


def test_comments_after_the_end_do_not_warn(lc30a):
    assert decode_text("G20 F10\nG1 X1\nM30\n(end of program)\n", lc30a, "ngc").warnings == []


def test_motion_words_with_no_motion_never_verify_ok(lc30a):
    program = decode_text("G20 F10\nM2\nG1 X1\nG1 X2\n", lc30a, "ngc")
    assert not program.ok and [(e.line, e.code) for e in program.errors] == [(3, "E052")]
    assert decode_text("G20 G92 X1\nM2\n", lc30a, "ngc").ok            # G92 takes axis words without moving
    assert decode_text("G20 F10\n/G1 X1\nM2\n", lc30a, "ngc").ok        # block delete is asked for


def test_byte_order_mark_is_skipped(lc30a):
    for data in (b"\xef\xbb\xbfG20 F10\nG1 X1\nM2\n", "\ufeffG20 F10\nG1 X1\nM2\n"):
        program = decode_text(data, lc30a, "ngc")
        assert program.ok and program.blocks["end"][0][0] == pytest.approx(1.0)
        assert decode_text(data, lc30a, "ngc", fast=False).blocks.tobytes() == program.blocks.tobytes()


@pytest.mark.parametrize("text", ["G20 F10\nG2\nX1 Y0 I0.5\nM2\n", "G20 F10\nG3\nM2\n", "G20 F10\nG2 X1 Y1\nM2\n"])
def test_bare_arc_is_refused_as_linuxcnc_does(lc30a, text):
    for fast in (True, False):
        errors = decode_text(text, lc30a, "ngc", fast=fast).errors
        assert errors and errors[0].code == "E017" and errors[0].line == 2

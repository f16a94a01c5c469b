"""Property tests: no input raises; a valid program round-trips through the decoder to the same blocks."""

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from console.gcode import MdiSession, decode_text
from console.gcode.writer import write_ngc
from console.profile import load_profile

PROFILE = load_profile("lc30a")
FIELDS = ("kind", "plane", "direction", "turns", "end", "center", "feed", "p")


@settings(max_examples=300, deadline=None)
@given(st.text(max_size=400), st.sampled_from(["ngc", "rs274d"]))
def test_any_text_never_raises(text, dialect):
    program = decode_text(text, PROFILE, dialect)
    for e in program.errors + program.warnings:
        assert e.code != "E098", e
        assert e.line >= 0 and e.col >= 0 and e.message


@settings(max_examples=300, deadline=None)
@given(st.binary(max_size=400), st.sampled_from(["ngc", "rs274d"]))
def test_any_bytes_never_raise(data, dialect):
    program = decode_text(data, PROFILE, dialect)
    assert all(e.code != "E098" for e in program.errors)


@settings(max_examples=100, deadline=None)
@given(st.text(alphabet="GXYZIJKRFPQLMST0123456789.-+[]*/ ()\n#", max_size=300))
def test_gcode_alphabet_never_raises_in_mdi(text):
    session = MdiSession(PROFILE, "ngc")
    for line in text.split("\n"):
        _assert_no_internal_error(session.execute(line, (0.0, 0.0, 0.0)))


def _assert_no_internal_error(program) -> None:
    """MdiSession turns any exception into E098 rather than raising: that code is the failure to look for."""
    assert all(e.code != "E098" for e in program.errors), program.errors


def test_the_mdi_property_fails_when_the_decoder_raises(monkeypatch):
    # the property above can fail: a decoder bug shows up as E098 on the line, and the check catches it
    session = MdiSession(PROFILE, "ngc")

    def broken(line, n):
        raise ZeroDivisionError("a decoder bug")
    monkeypatch.setattr(session.interp, "execute_line", broken)
    with pytest.raises(AssertionError, match="E098"):
        _assert_no_internal_error(session.execute("G1 X1 F10", (0.0, 0.0, 0.0)))


_coord = st.floats(min_value=-10, max_value=10, allow_nan=False).map(lambda v: round(v, 4))
# Arc centre offsets of at least 0.01: the zero-radius and radius-mismatch tolerances are set per unit
# (as LinuxCNC's), so a 0.004 mm radius is an arc in a G21 program but "zero radius" once written in inches.
_offset = st.tuples(st.floats(min_value=0.01, max_value=10), st.sampled_from([1, -1])).map(
    lambda t: round(t[0] * t[1], 4))


@st.composite
def _program(draw):
    lines = [draw(st.sampled_from(["G20", "G21"])), "G90 F" + str(draw(st.integers(1, 50)))]
    for _ in range(draw(st.integers(1, 25))):
        choice = draw(st.integers(0, 9))
        x, y, z = draw(_coord), draw(_coord), draw(_coord)
        if choice < 4:
            lines.append(f"G{draw(st.sampled_from('01'))} X{x} Y{y} Z{z}")
        elif choice < 6:
            plane = draw(st.sampled_from(["G17", "G18", "G19"]))
            offsets = {"G17": "I{} J{}", "G18": "I{} K{}", "G19": "J{} K{}"}[plane]
            i, j = draw(_offset), draw(_offset)
            lines.append(f"{plane} G{draw(st.sampled_from('23'))} {offsets.format(i, j)} P{draw(st.integers(1, 3))}")
        elif choice == 6:
            lines.append(f"G4 P{abs(x)}")
        elif choice == 7:
            lines.append(draw(st.sampled_from(["M3 S1000", "M4 S200", "M5", "M7", "M8", "M9", "T2 M6", "M1", "M0"])))
        else:
            lines.append(f"G{draw(st.sampled_from('23'))} X{x} Y{y} R{draw(st.sampled_from(['', '-']))}{abs(z) + 25}")
    lines.append("M2")
    return "\n".join(lines) + "\n"


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(_program())
def test_valid_program_round_trips(text):
    first = decode_text(text, PROFILE, "ngc")
    assume(not first.errors)
    again = decode_text(write_ngc(first.blocks, PROFILE.units), PROFILE, "ngc")
    assert again.errors == []
    assert len(again.blocks) == len(first.blocks)
    for name in FIELDS:
        assert again.blocks[name].tobytes() == first.blocks[name].tobytes(), name

"""G93/G95 rules rs274 enforces (the golden case feed_modes_g93_g95 holds its moves and rates)."""

import pytest

from console.gcode import decode_text
from console.profile import load_profile


@pytest.fixture(scope="module")
def mm():
    return load_profile("bench-mill-mm")


def _codes(text, profile):
    return [(e.line, e.code) for e in decode_text(text, profile, "ngc").errors]


def test_inverse_time_needs_f_on_every_feed_move(mm):
    assert _codes("G21\nG93\nG1 X1 F2\nG1 X2\nM2\n", mm) == [(4, "E016")]
    assert _codes("G21\nG93\nG1 X1 F2\nG0 X0\nG1 X2 F1\nM2\n", mm) == []         # a rapid needs none


def test_canned_cycles_are_refused_in_inverse_time(mm):
    assert _codes("G21\nG93\nG81 X1 Y1 R1 Z-1 F2\nM2\n", mm) == [(3, "E031")]


def test_feed_per_revolution_needs_a_spindle_speed(mm):
    assert _codes("G21\nS0\nG95 F0.1\nG1 X1\nM2\n", mm) == [(4, "E016")]
    program = decode_text("G21 S200\nG95 F0.5\nG1 X1\nM2\n", mm, "ngc")
    assert program.ok and float(program.blocks["feed"][0]) == pytest.approx(100.0)


def test_inverse_time_rate_is_length_times_f(mm):
    program = decode_text("G21\nG93\nG1 X3 Y4 F2\nM2\n", mm, "ngc")
    assert float(program.blocks["feed"][0]) == pytest.approx(10.0)               # 5 mm in half a minute

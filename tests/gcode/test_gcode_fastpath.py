"""The vectorised fast path and the line-by-line interpreter give identical programs."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from console.gcode import decode_text
from console.gcode import veclex
from console.gcode.veclex import lex_columns
from console.profile import load_profile
from gcode_programs import random_program

CORPUS = Path(__file__).resolve().parents[3] / "shared" / "corpus" / "linuxcnc"
PERF = CORPUS / "tests" / "trajectory-planner" / "circular-arcs" / "nc_files" / "performance"


@pytest.fixture(scope="module")
def lc30a():
    return load_profile("lc30a")


def assert_same(text, profile, dialect="ngc"):
    fast = decode_text(text, profile, dialect, fast=True, max_errors=10**6)
    slow = decode_text(text, profile, dialect, fast=False, max_errors=10**6)
    assert fast.blocks.tobytes() == slow.blocks.tobytes()
    assert fast.errors == slow.errors
    assert fast.warnings == slow.warnings
    return fast


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("messy", [False, True])
def test_generated_programs_agree(lc30a, seed, messy):
    program = assert_same(random_program(3000, seed, messy=messy), lc30a)
    assert len(program.blocks) > 1000
    assert bool(program.errors) == messy


def test_mm_machine_and_metric_program_agree():
    text = random_program(2000, 7).replace("G20", "G21")
    assert_same(text, load_profile("bench-mill-mm"))
    assert_same(text, load_profile("lc30a"))


@pytest.mark.skipif(not PERF.is_dir(), reason="LinuxCNC corpus not present")
@pytest.mark.parametrize("name", ["stellabee1.ngc", "trochoidal.ngc", "contour.ngc", "wheels.ngc"])
def test_corpus_performance_programs_agree(lc30a, name):
    path = PERF / name
    if not path.exists():
        pytest.skip(f"{name} not in the corpus")
    assert_same(b"\n".join(path.read_bytes().split(b"\n")[:15000]), lc30a)   # the slow path takes its time


_word = st.sampled_from(["G0", "G1", "G2", "G3", "G4", "X", "Y", "Z", "I", "J", "R", "F", "N", "x", " ", "\t",
                         "(", ")", ";", "-", "+", ".", "1", "0", "5", "12.5", "-0.25", "M2", "%", "/", "#",
                         "\r", "G17", "G18", "G91", "G90", "G20", "G21", "[", "]"])
_line = st.lists(_word, max_size=12).map("".join)


@settings(max_examples=150, deadline=None)
@given(st.lists(_line, min_size=5, max_size=40))
def test_word_soup_agrees(lines):
    profile = load_profile("lc30a")
    assert_same("G20 F10 G1 X0\n" + "\n".join(lines), profile)


@settings(max_examples=200, deadline=None)
@given(st.from_regex(r"[+-]?([0-9]{1,8}\.?[0-9]{0,7}|\.[0-9]{1,7})", fullmatch=True))
def test_vector_lexer_reads_numbers_exactly_as_float(number):
    cols = lex_columns(f"X{number}\n".encode(), 1)
    digits = sum(ch.isdigit() for ch in number)
    if digits <= 15:
        assert cols.plain[0]
        value = cols.values["X"][0]
        assert value == float(number) and np.signbit(value) == np.signbit(float(number))


@pytest.mark.parametrize("number", ["12345678901234567", "-0.0000000000000001", "+123456789.123456789",
                                    "9007199254740993", "000000000000000012.5"])
def test_vector_lexer_reads_long_numbers_as_float(number):
    """More than 15 digits: not an exact integer in a double, so float() reads that run on its own."""
    cols = lex_columns(f"N1 G1 X{number} Y2.5\n".encode(), 1)
    assert cols.plain[0]
    assert cols.values["X"][0] == float(number) and cols.values["Y"][0] == 2.5


@pytest.mark.parametrize("word", ["X1.2.3", "X+-1", "X1-", "X.", "X-", "X+", "X1+2", "X--0.5"])
def test_vector_lexer_leaves_malformed_numbers_to_the_interpreter(word):
    cols = lex_columns(f"G1 X0.5 Y1\nG1 {word} Y1\nG1 Y-.5\n".encode(), 3)
    assert cols.plain.tolist() == [True, False, True]
    assert cols.values["Y"][2] == -0.5 and cols.values["X"][0] == 0.5


def test_vector_lexer_many_numbers_of_every_form_as_float():
    """Every number form in one text (the whole-array reading is per run: neighbours must not leak)."""
    rnd = np.random.default_rng(5)
    forms = ["{i}", "-{i}", "+{i}", "{i}.{f}", "-{i}.{f}", ".{f}", "-.{f}", "{i}.", "0{i}.{f}0"]
    numbers = [forms[rnd.integers(len(forms))].format(i=rnd.integers(0, 10**rnd.integers(1, 8)),
                                                     f=rnd.integers(0, 10**7)) for _ in range(3000)]
    text = "".join(f"N{k} X{a} Y{b}\n" for k, (a, b) in enumerate(zip(numbers[::2], numbers[1::2])))
    cols = lex_columns(text.encode(), len(numbers) // 2)
    assert cols.plain.all()
    for letter, column in (("X", numbers[::2]), ("Y", numbers[1::2])):
        want = np.array([float(v) for v in column])
        assert np.array_equal(cols.values[letter], want)
        assert np.array_equal(np.signbit(cols.values[letter]), np.signbit(want))


@pytest.mark.parametrize("tail", ["", "G1 X1"])
def test_vector_lexer_in_pieces_equals_one_piece(monkeypatch, tail):
    """A big text is lexed in pieces of whole lines; the columns are those of one piece."""
    text = (random_program(3000, 4, messy=True) + tail).encode()
    n_lines = text.count(b"\n") + (not text.endswith(b"\n"))
    whole = lex_columns(text, n_lines)
    monkeypatch.setattr(veclex, "PIECE_BYTES", 500)
    pieces = lex_columns(text, n_lines)
    assert len(whole.plain) == n_lines and not whole.plain.all() and whole.plain.any()
    assert np.array_equal(pieces.plain, whole.plain) and np.array_equal(pieces.newlines, whole.newlines)
    for letter in veclex.LETTERS:
        assert np.array_equal(pieces.values[letter], whole.values[letter], equal_nan=True)


def test_start_point_and_work_offsets_agree(lc30a):
    text = random_program(1500, 11)
    kwargs = dict(start=(1.0, 2.0, -0.5), work_offsets=[(0.5, -1.0, 0.25), (3.0, 3.0, 0.0)], max_errors=10**6)
    fast = decode_text(text.replace("G0 X0 Y0", "G55 G0 X0 Y0"), lc30a, "ngc", fast=True, **kwargs)
    slow = decode_text(text.replace("G0 X0 Y0", "G55 G0 X0 Y0"), lc30a, "ngc", fast=False, **kwargs)
    assert fast.blocks.tobytes() == slow.blocks.tobytes() and fast.errors == slow.errors == []
    assert fast.blocks["center"][0].tolist() == [3.0, 3.0, 0.0]          # the OFFSETS block of G55

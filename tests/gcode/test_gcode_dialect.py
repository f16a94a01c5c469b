"""Dialect never silently wrong: auto detects the seed's fixed format, else ngc; the report says which and why."""

import json
from pathlib import Path

import pytest

from console.cli import main
from console.gcode import MdiSession, decode_text
from console.gcode.verify import verify_program
from console.profile import load_profile

DATA = Path(__file__).resolve().parents[1] / "data"


@pytest.fixture(scope="module")
def lc30a():
    return load_profile("lc30a")


def test_shipped_profiles_detect_the_dialect():
    shipped = sorted((Path(__file__).resolve().parents[2] / "machine_profiles").glob("*.toml"))
    assert len(shipped) >= 2
    for path in shipped:
        assert load_profile(path).dialect == "auto", path.name


def test_modern_program_on_lc30a_is_ngc_with_extents_up_to_one_inch(tmp_path, capsys):
    path = tmp_path / "square.ngc"
    path.write_text("G0 X1 Y1\nM2\n")
    assert main(["verify", str(path), "--profile", "lc30a", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["dialect"] == "ngc"
    assert data["extents"]["max"][:2] == pytest.approx([1.0, 1.0])
    assert [w["code"] for w in data["warnings"]] == []      # ngc detected from a bare integer: nothing to warn


def test_seed_logo_is_detected_as_rs274d_with_the_thesis_extents(lc30a, capsys):
    assert main(["verify", str(DATA / "fig3_10_logo.nc"), "--profile", "lc30a", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["dialect"] == "rs274d"
    assert data["extents"]["min"] == pytest.approx([0.0, 0.0, -0.020], abs=1e-12)
    assert data["extents"]["max"] == pytest.approx([1.317, 0.795, 0.500], abs=1e-12)
    detected = [w for w in data["warnings"] if w["code"] == "W010"]
    assert len(detected) == 1 and "rs274d" in detected[0]["message"] and detected[0]["line"] == 1


def test_detection_reason_is_in_the_program(lc30a):
    program = verify_program(DATA / "fig3_8.nc", lc30a).program
    assert (program.dialect, program.dialect_source) == ("rs274d", "detected")
    assert "X+00000" in program.dialect_reason or "fixed format" in program.dialect_reason
    ngc = decode_text("G0 X0 Y0\nG1 X1.5 F10\nM2\n", lc30a, "auto")
    assert (ngc.dialect, ngc.dialect_source) == ("ngc", "detected")
    assert "X0 on line 1" in ngc.dialect_reason


@pytest.mark.parametrize("text, dialect, why", [
    ("G0 X1 Y1\n", "ngc", "bare integer"),
    ("G0 X+01000 Y+00500\nG1 X1.5 F10\n", "ngc", "a decimal point anywhere"),
    ("G0 X+01000 Y+00500\nG1 X#1\n", "ngc", "a parameter"),
    ("N01 G00 X+01000 Y-00500\nN02 G02 X+00000 Y+00000 I+00500 J+00000\n", "rs274d", "fixed format"),
    ("G0 X01000 Y00500\n", "rs274d", "zero padded"),
    ("M3 S100\nG4 P1\n", "ngc", "no length words"),
    ("(X+01000 in a comment)\nG0 X1.0\n", "ngc", "comments are not read"),
])
def test_detection_rule(lc30a, text, dialect, why):
    assert decode_text(text, lc30a, "auto").dialect == dialect, why


def test_a_given_dialect_is_not_overridden_but_a_contradiction_warns(lc30a):
    program = decode_text("G0 X1 Y1\nM2\n", lc30a, "rs274d")
    assert program.dialect == "rs274d" and program.blocks["end"][0][0] == pytest.approx(0.001)
    assert [(w.line, w.code) for w in program.warnings] == [(1, "W011")]
    assert "0.001 in" in program.warnings[0].message
    fixed = decode_text("G0 X+01000 Y+00500\nM2\n", lc30a, "ngc")
    assert fixed.blocks["end"][0][0] == pytest.approx(1000.0)
    assert [w.code for w in fixed.warnings] == ["W011"]
    assert not [w for w in decode_text("G0 X-1 Y-2\nM2\n", lc30a, "ngc").warnings if w.code == "W011"]


def test_rs274d_mixing_decimal_points_and_integers_is_an_error_naming_the_line(lc30a):
    text = "N01 G00 X+01000 Y+00000 F0010\nN02 G01 X+01000 Y+02000\nN03 G01 X1.5 Y2.0\nM02\n"
    program = decode_text(text, lc30a, "rs274d")
    assert [(e.line, e.code) for e in program.errors] == [(3, "E050")]
    assert "X1.5" in program.errors[0].message and "line 1" in program.errors[0].message
    assert decode_text(text.replace("X1.5 Y2.0", "X+01500 Y+02000"), lc30a, "rs274d").ok
    assert decode_text("G00 X1.0 Y2.5 F10.0\nM02\n", lc30a, "rs274d").ok   # points throughout: read as written


def test_mdi_is_ngc_unless_the_operator_chooses(lc30a):
    mdi = MdiSession(lc30a)
    assert lc30a.dialect == "auto" and mdi.dialect == "ngc"
    program = mdi.execute("G20 G1 X1 F10", (0, 0, 0))
    assert program.blocks["end"][0].tolist() == pytest.approx([1.0, 0.0, 0.0])
    assert program.dialect == "ngc"
    chosen = MdiSession(lc30a, "rs274d")
    assert chosen.dialect == "rs274d"
    assert chosen.execute("G01 X+01000 F0010", (0, 0, 0)).blocks["end"][0][0] == pytest.approx(1.0)


def test_cli_accepts_auto_and_says_what_it_detected(tmp_path, capsys):
    path = tmp_path / "tape.nc"
    path.write_text((DATA / "fig3_8.nc").read_text())
    assert main(["verify", str(path), "--dialect", "auto"]) == 0
    out = capsys.readouterr().out
    assert "dialect rs274d" in out and "W010" in out

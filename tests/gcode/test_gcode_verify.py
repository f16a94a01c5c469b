"""verify: the seed logo's extents, true arc extents, soft limits, lengths, JSON shape, CLI exit codes."""

import json
import math
import sys
from pathlib import Path

import pytest

from console.cli import main
from console.gcode import MdiSession, decode_text
from console.gcode.canon import Kind
from console.gcode.verify import report_for, verify_program
from console.profile import load_profile

DATA = Path(__file__).resolve().parents[1] / "data"
KEYS = ["ok", "file", "dialect", "units", "lines", "blocks", "errors", "warnings", "extents",
        "within_soft_limits", "feed_length", "rapid_length", "estimated_time_s"]


@pytest.fixture(scope="module")
def lc30a():
    return load_profile("lc30a")


def test_seed_logo_verifies_with_the_thesis_extents(lc30a):
    report = verify_program(DATA / "fig3_10_logo.nc", lc30a)
    assert report.ok and report.program.dialect == "rs274d" and report.program.lines == 57
    assert report.extents_min == pytest.approx([0.0, 0.0, -0.020], abs=1e-12)
    assert report.extents_max == pytest.approx([1.317, 0.795, 0.500], abs=1e-12)
    assert not report.within_soft_limits          # lc30a's Z travel is below 0 and the logo clears at +0.5
    assert [w.code for w in report.warnings] == ["W001", "W005"]


def test_seed_fig3_8_decodes_to_rapids_then_feeds(lc30a):
    report = verify_program(DATA / "fig3_8.nc", lc30a)
    kinds = [Kind(int(k)) for k in report.program.blocks["kind"]]
    assert kinds == [Kind.RAPID] * 3 + [Kind.LINE] * 2
    assert report.program.blocks["end"][-1].tolist() == pytest.approx([2.0, 1.0, -0.05])
    assert report.program.blocks["feed"].tolist() == [20.0, 20.0, 20.0, 5.0, 5.0]


def test_arc_extents_are_the_true_extents(lc30a):
    text = "G20 G90 F10\nG0 X1 Y0 Z0\nG3 X-1 Y0 I-1 J0\nM2\n"     # upper half circle: Y reaches 1
    report = report_for("t", decode_text(text, lc30a, "ngc"), lc30a)
    assert report.extents_max == pytest.approx([1.0, 1.0, 0.0])
    assert report.extents_min == pytest.approx([-1.0, 0.0, 0.0])
    assert report.feed_length == pytest.approx(math.pi)
    assert report.rapid_length == pytest.approx(1.0)


def test_full_circle_helix_length_and_extents(lc30a):
    text = "G20 G90 F10\nG0 X1 Y1 Z0\nG2 I1 J0 Z-0.5 P2\nM2\n"
    report = report_for("t", decode_text(text, lc30a, "ngc"), lc30a)
    assert report.extents_min == pytest.approx([0.0, 0.0, -0.5])      # the start point is on the path
    assert report.extents_max == pytest.approx([3.0, 2.0, 0.0])
    assert report.feed_length == pytest.approx(math.hypot(2 * 2 * math.pi, 0.5))


def test_soft_limits_use_machine_coordinates_with_the_work_offset(lc30a):
    text = "G20 G90 F10\nG1 X1 Y1 Z-0.5\nM2\n"
    assert report_for("t", decode_text(text, lc30a, "ngc"), lc30a).within_soft_limits
    shifted = decode_text(text, lc30a, "ngc", work_offsets=[(11.5, 0.0, 0.0)])
    report = report_for("t", shifted, lc30a)
    assert not report.within_soft_limits
    assert report.warnings[-1].code == "W005" and report.warnings[-1].line == 2


def test_time_estimate_is_null_without_the_motion_layer(lc30a, monkeypatch):
    monkeypatch.setitem(sys.modules, "console.motion", None)     # import now raises ImportError
    report = verify_program(DATA / "fig3_8.nc", lc30a)
    assert report.estimated_time_s is None
    assert report.to_json()["estimated_time_s"] is None


def test_time_estimate_is_null_for_a_program_with_errors(lc30a):
    report = report_for("t", decode_text("G1 X1\n", lc30a, "ngc"), lc30a)
    assert not report.ok and report.estimated_time_s is None


def test_cli_json_object_and_exit_codes(capsys, tmp_path):
    assert main(["verify", str(DATA / "fig3_10_logo.nc"), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert list(data) == KEYS
    assert data["dialect"] == "rs274d" and data["units"] == "inch" and data["blocks"] == 59
    assert data["extents"] == {"min": [0.0, 0.0, -0.02], "max": [1.317, 0.795, 0.5]}
    bad = tmp_path / "bad.ngc"
    bad.write_text("G20\nG2 X1 F1\nG1 X1 Y2 A3\nM2\n")
    assert main(["verify", str(bad), "--dialect", "ngc", "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert [(e["line"], e["col"], e["code"]) for e in data["errors"]] == [(2, 1, "E017"), (3, 10, "E012")]
    assert main(["verify", str(tmp_path / "missing.ngc")]) == 2
    assert "no such file" in capsys.readouterr().err
    assert main(["verify", str(bad), "--dialect", "ngc"]) == 1
    assert "bad.ngc:2:1: error E017" in capsys.readouterr().out


def test_mdi_keeps_modal_state_and_a_bad_line_changes_nothing(lc30a):
    mdi = MdiSession(lc30a, "ngc")
    assert mdi.execute("G20 G91 F10", (0, 0, 0)).errors == []
    assert mdi.execute("G18 G17 X1", (0, 0, 0)).errors[0].code == "E007"
    program = mdi.execute("G1 X1", (2.0, 0.0, 0.0))
    assert program.blocks["end"][0].tolist() == [3.0, 0.0, 0.0]     # still G91, still G17
    assert program.blocks["plane"][0] == 17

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
    assert [w.code for w in report.warnings] == ["W010", "W001", "W005"]     # W010: rs274d detected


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
    bad.write_text("G20\nG2 X1 F1\nG1 X1 Y2 U3\nM2\n")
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


@pytest.mark.parametrize("seed", range(3))
def test_arc_boxes_match_dense_sampling_in_every_plane(lc30a, seed):
    import random

    import numpy as np

    from console.gcode.extents import geometry
    rnd = random.Random(seed)
    for _ in range(60):
        plane = rnd.choice(["G17", "G18", "G19"])
        r, a0 = rnd.uniform(0.1, 2), rnd.uniform(0, 2 * math.pi)
        a1 = a0 + rnd.uniform(-6, 6)
        cx, cy = rnd.uniform(-1, 1), rnd.uniform(-1, 1)
        sx, sy = cx + r * math.cos(a0), cy + r * math.sin(a0)
        ex, ey = cx + r * math.cos(a1), cy + r * math.sin(a1)
        ax, off = {"G17": ("XY", "IJ"), "G18": ("ZX", "KI"), "G19": ("YZ", "JK")}[plane]
        text = (f"G20 F10 {plane}\nG0 {ax[0]}{sx:.6f} {ax[1]}{sy:.6f}\n{'G3' if a1 > a0 else 'G2'} "
                f"{ax[0]}{ex:.6f} {ax[1]}{ey:.6f} {off[0]}{cx - sx:.6f} {off[1]}{cy - sy:.6f}\nM2\n")
        program = decode_text(text, lc30a, "ngc")
        geo = geometry(program.blocks)
        i1, i2, _ = {"G17": (0, 1, 2), "G18": (2, 0, 1), "G19": (1, 2, 0)}[plane]
        start, arc = program.blocks["end"][0], program.blocks[1]
        c, ccw = arc["center"], arc["direction"] > 0
        t0 = math.atan2(start[i2] - c[i2], start[i1] - c[i1])
        t1 = math.atan2(arc["end"][i2] - c[i2], arc["end"][i1] - c[i1])
        sweep = ((t1 - t0) if ccw else (t0 - t1)) % (2 * math.pi)
        t = t0 + np.linspace(0, sweep, 20001) * (1 if ccw else -1)
        radius = math.hypot(start[i1] - c[i1], start[i2] - c[i2])
        p1, p2 = c[i1] + radius * np.cos(t), c[i2] + radius * np.sin(t)
        lo, hi = geo.lo[-1], geo.hi[-1]
        assert [lo[i1], hi[i1], lo[i2], hi[i2]] == pytest.approx([p1.min(), p1.max(), p2.min(), p2.max()], abs=1e-5)


def test_rotary_moves_verify_but_leave_the_soft_limits_so_nothing_runs_them():
    """A/B/C on an X-Y-Z machine: the path is checked and measured, and the report says it cannot run here."""
    mm = load_profile("bench-mill-mm")
    turning = report_for("a.ngc", decode_text("G21\nG1 F100 X5 A90\nM2\n", mm, "ngc"), mm, estimate=False)
    assert turning.ok and not turning.within_soft_limits and turning.feed_length == pytest.approx(5.0)
    assert [(w.line, w.code) for w in turning.warnings] == [(2, "W005")]
    still = report_for("a.ngc", decode_text("G21\nG1 F100 X5 A0\nM2\n", mm, "ngc"), mm, estimate=False)
    assert still.ok and still.within_soft_limits and still.warnings == []      # A0 where A stands turns nothing

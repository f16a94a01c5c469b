"""G5.2 ... G5.3: our path follows LinuxCNC's own curve (linuxcnc_preview.txt, written by
tests/gcode/linuxcnc_preview.py from LinuxCNC's preview module: rs274 -g prints no NURBS geometry), and the
errors rs274 gives (or, where it silently drops an unclosed curve, that we refuse)."""

from pathlib import Path

import numpy as np
import pytest

from console.gcode import decode_file, decode_text
from console.gcode.canon import Kind
from console.gcode.nurbs import CHORD_TOL_INCH
from console.profile import load_profile

GOLDEN = Path(__file__).parent / "golden"
CASES = sorted(p.name for p in GOLDEN.iterdir() if (p / "linuxcnc_preview.txt").exists())


@pytest.fixture(scope="module")
def mm():
    return load_profile("bench-mill-mm")


def _distance_to_path(points: np.ndarray, path: np.ndarray) -> np.ndarray:
    """Each point's distance to the polyline `path` (segments between consecutive rows)."""
    a, b = path[:-1], path[1:]
    d = b - a
    length2 = np.maximum((d * d).sum(axis=1), 1e-30)
    t = np.clip(((points[:, None, :] - a[None]) * d[None]).sum(axis=2) / length2, 0.0, 1.0)
    nearest = a[None] + t[..., None] * d[None]
    return np.sqrt(((points[:, None, :] - nearest) ** 2).sum(axis=2)).min(axis=1)


def test_the_nurbs_case_is_here():
    assert "nurbs_g5_2" in CASES and "splines_g5_g5_1" in CASES


@pytest.mark.parametrize("name", CASES)
def test_our_path_follows_linuxcncs_curve(name, mm):
    program = decode_file(GOLDEN / name / "program.nc", mm, "ngc")
    assert program.errors == []
    feeds = program.blocks[program.blocks["kind"] == Kind.LINE]
    ours = np.vstack([[0.0, 0.0, 0.0], np.asarray(feeds["end"], dtype=float)])
    theirs = np.loadtxt(GOLDEN / name / "linuxcnc_preview.txt", ndmin=2)
    assert np.abs(ours[-1] - theirs[-1]).max() < 1e-6                # the same end
    assert _distance_to_path(theirs, ours).max() <= CHORD_TOL_INCH * 25.4 + 1e-9


@pytest.mark.parametrize("text, line, why", [
    ("G5.2 P1 L3\nX0 Y1 P1\nX2 Y2 P1\nG1 X5\nM2\n", 5, "motion code inside"),   # rs274 drops the curve
    ("G5.2 P1 L3\nX0 Y1 P1\nX2 Y2 P1\nM2\n", 5, "ends inside"),                 # rs274 drops it too
    ("G5.2 P1 L3\nX0 Y1 P1\nG5.3\nM2\n", 4, "at least as many points"),         # rs274 refuses it
    ("G5.2 P1 L3\nX0 Y1\nG5.3\nM2\n", 3, "weight P"),                           # rs274 refuses it
    ("G5.2 P1 L3\nX0 P1\nG5.3\nM2\n", 3, "both X and Y"),                       # rs274 refuses it
    ("G5.2 P1 L3\nX0 Y1 Z1 P1\nG5.3\nM2\n", 3, "Z in a G5.2"),
    ("G5.3\nM2\n", 2, "no G5.2"),
    ("G5.2 P1 L3\nX0 Y1 P0\nG5.3\nM2\n", 3, "more than 0"),
    ("G5.2 P1 L1\nX0 Y1 P1\nG5.3\nM2\n", 2, "order"),
])
def test_nurbs_errors_name_the_line(mm, text, line, why):
    first = decode_text("G21 F100\n" + text, mm, "ngc").errors[0]
    assert (first.line, first.code) == (line, "E070") and why in first.message, first


def test_after_g53_axis_words_need_a_motion_code_again(mm):
    program = decode_text("G21 F100\nG5.2 P1 L3\nX0 Y1 P1\nX2 Y2 P1\nG5.3\nX5\nM2\n", mm, "ngc")
    assert [(e.line, e.code) for e in program.errors] == [(6, "E024")]


@pytest.mark.parametrize("text, line, why", [
    ("G5 X1 Y1 I0 J1\nM2\n", 2, "P and Q"),
    ("G5 X1 Y1 P0 Q1\nM2\n", 2, "must follow another G5"),
    ("G1 X1\nG5 X2 Y1 P0 Q1\nM2\n", 3, "must follow another G5"),               # a G1 between: no mirror
    ("G5.1 X1 Y1 I1\nM2\n", 2, "I and J"),
    ("G18 G5.1 X1 Y1 I1 J0\nM2\n", 2, "XY plane"),
])
def test_spline_errors_name_the_line(mm, text, line, why):
    first = decode_text("G21 F100\n" + text, mm, "ngc").errors[0]
    assert (first.line, first.code) == (line, "E071") and why in first.message, first

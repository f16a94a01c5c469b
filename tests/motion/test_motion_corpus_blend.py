"""LinuxCNC's trajectory-planner test programs (issue 13): within their own G64 P (+ Q), inside the axis limits."""

from pathlib import Path

import pytest

from console.gcode import decode_file
from console.offline.axis_limits import limits_exceeded
from console.offline.reference import planner_figures
from console.profile import load_profile

NC = (Path(__file__).resolve().parents[3] / "shared" / "corpus" / "linuxcnc" / "tests" / "trajectory-planner"
      / "circular-arcs" / "nc_files")
PROGRAMS = ["quick-tests/tolerance_parabolic_check.ngc", "quick-tests/arc-arc-neartangent.ngc",
            "quick-tests/square_spiral.ngc", "quick-tests/naive_cam_corner2.ngc",
            "quick-tests/rapid_3d_corners.ngc", "quick-tests/sam-circle_lines.ngc",
            # G64 Q: merged moves, and the blends into and out of them, show the block they pass
            "performance/line-contouring-xz.ngc", "performance/Cereal.ngc",
            # arc-to-arc kinks: the jump there comes on top of the centripetal share (blend.CURVED_JUMP_SHARE)
            "XYtests/51MeanderAve.ngc"]


@pytest.mark.parametrize("name", PROGRAMS)
def test_corpus_program_stays_within_its_tolerance_and_limits(name):
    path = NC / name
    if not path.is_file():
        pytest.skip(f"corpus not here: {path}")
    prof = load_profile("bench-mill-mm")
    start = tuple(prof.sim.axes[a].start for a in "xyz")
    prog = decode_file(path, prof, start=start)
    if prog.errors:
        pytest.skip(f"the decoder refuses it: {prog.errors[0].message}")
    got = planner_figures(prof, prog.blocks, start)
    assert got["samples"] > 0
    assert got["max_path_deviation"] <= got["tolerance"] + 1e-9
    assert limits_exceeded(prof, got["path_velocity"], got["path_acceleration"]) == []

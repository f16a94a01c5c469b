"""`mill-console simulate` and `mill-console accuracy` as a user runs them: JSON out, exit codes, trace file."""

import json

import pytest

from console.cli import main
from console.profile import load_profile

PROGRAM = "G90 G1 X3.2 Y2.1 F18\nG1 X3.0 Y2.0\nM2\n"


def test_simulate_json_and_trace(tmp_path, capsys):
    nc = tmp_path / "p.ngc"
    nc.write_text(PROGRAM)
    csv = tmp_path / "t.csv"
    assert main(["simulate", str(nc), "--dialect", "ngc", "--json", "--trace", str(csv)]) == 0
    js = json.loads(capsys.readouterr().out)
    assert list(js) == ["ok", "samples", "sim_time_s", "wall_time_s", "estimated_time_s", "max_following_error",
                        "max_contour_error", "rms_contour_error", "final_position_error", "units",
                        "max_path_deviation", "max_axis_velocity", "max_axis_acceleration",
                        "max_takeup_velocity", "max_takeup_acceleration", "limits_exceeded"]
    assert js["ok"] and js["units"] == "inch"
    # the planner compensates the profile's backlash; the table ends off by what the profile has wrong
    lc30a = load_profile("lc30a")
    mismatch = abs(lc30a.sim.axes["x"].backlash - lc30a.axes["x"].backlash)
    assert abs(js["final_position_error"]["x"]) < mismatch + 2e-4 and 0 < js["max_contour_error"] < mismatch + 5e-4
    assert abs(js["estimated_time_s"] - js["sim_time_s"]) < 1.0       # the run adds only its settle time
    assert len(csv.read_text().splitlines()) == js["samples"] + 1


def test_simulate_text(tmp_path, capsys):
    nc = tmp_path / "p.ngc"
    nc.write_text(PROGRAM)
    assert main(["simulate", str(nc), "--dialect", "ngc", "--ff"]) == 0
    assert "max following error" in capsys.readouterr().out


def test_simulate_refuses_a_bad_program_and_a_missing_file(tmp_path, capsys):
    bad = tmp_path / "bad.ngc"
    bad.write_text("G1 X1 Q\n")
    assert main(["simulate", str(bad), "--dialect", "ngc"]) == 1
    assert main(["simulate", str(tmp_path / "none.ngc")]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "cannot read" in err


def test_accuracy_json_shape(monkeypatch, capsys):
    import console.offline.accuracy as acc
    full = acc.run_accuracy
    monkeypatch.setattr(acc, "run_accuracy", lambda profile, **kw: full(
        profile, speeds=(24,), angles=(45,), radii=(0.5,), planes=("YZ",), **kw))
    assert main(["accuracy", "--ff", "--json"]) == 0
    js = json.loads(capsys.readouterr().out)
    assert js["following_error"][0]["seed"] == 108 and abs(js["following_error"][0]["measured"]) < 2
    assert list(js["circular"]["YZ"]["24"]) == ["0.5"] and len(js["linear"]["YZ"]["24"]["45"]) == 2

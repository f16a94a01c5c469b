"""`mill-console run`: verify first, home, run; JSON result; `--virtual` ends where `simulate` ends."""

import json
from pathlib import Path

import pytest

from console.cli import main

LOGO = Path(__file__).resolve().parents[1] / "data" / "fig3_10_logo.nc"

PROGRAM = """G20 G90 G17
G0 X1.0 Y1.0 Z-0.1
G1 X2.0 F18
G2 X3.0 Y1.0 I0.5 J0
G1 Y2.0
M2
"""


@pytest.fixture
def program(tmp_path):
    path = tmp_path / "square.ngc"
    path.write_text(PROGRAM)
    return path


def _run(capsys, *argv):
    code = main(["run", *map(str, argv)])
    out, err = capsys.readouterr()
    return code, out, err


def test_run_virtual_json_and_same_end_as_simulate(capsys, program, profile):
    code, out, err = _run(capsys, program, "--dialect", "ngc", "--virtual", "--json")
    assert code == 0, err
    result = json.loads(out)
    assert set(result) == {"ok", "blocks", "sim_time_s", "max_following_error", "final_position", "faults",
                           "max_frame_gap_ms", "program_frame_gap_ms", "frame_gap_by_state_ms"}
    # the virtual clock sends frames back to back within a sleep(): some gap, in the states it ran
    assert result["max_frame_gap_ms"] >= result["program_frame_gap_ms"] > 0
    assert {"HOMING", "AUTO:RUNNING"} <= set(result["frame_gap_by_state_ms"])
    assert result["ok"] and result["faults"] == [] and result["blocks"] > 0
    assert result["sim_time_s"] > 0
    ferr = result["max_following_error"]
    assert 0 < ferr["x"] < profile.ferror and 0 < ferr["y"] < profile.ferror
    # simulate, from its own start, ends on the same programmed point, as the table shows it
    from console.gcode import decode_file
    from console.offline.runner import default_start, simulate
    start = default_start(profile)
    blocks = decode_file(program, profile, "ngc", start=start).blocks
    sim = simulate(profile, blocks, start=start)
    sim_end = [float(blocks[blocks["kind"] <= 2]["end"][-1][i]) + sim.final_position_error[a]
               for i, a in enumerate("xyz")]
    blu = profile.blu
    for i, a in enumerate("xyz"):
        assert result["final_position"][a] == pytest.approx(sim_end[i], abs=3 * blu)


def test_run_refuses_a_program_with_errors(capsys, tmp_path):
    bad = tmp_path / "bad.ngc"
    bad.write_text("G20 G90\nG1 X1 Y1 Q7 F10 G0\nM2\n")
    code, out, err = _run(capsys, bad, "--dialect", "ngc", "--virtual", "--json")
    assert code == 1 and "not run" in err
    assert json.loads(out) == {"ok": False, "error": "1 error(s) in the program: not run", "exit_code": 1}


def test_run_refuses_leaving_soft_limits(capsys):
    code, out, err = _run(capsys, LOGO, "--virtual")
    assert code == 1 and "soft limits" in err and "W005" in err


def test_run_refuses_an_axis_the_machine_lacks_and_says_so(capsys, tmp_path):
    turns = tmp_path / "turns.ngc"
    turns.write_text("G20 G90\nG1 X0.1 F10\nG1 A90\nM2\n")
    code, out, err = _run(capsys, turns, "--dialect", "ngc", "--virtual")
    assert code == 1 and "turns an axis this machine does not have: not run" in err and "W005" in err


def test_run_missing_file_and_bad_card_are_usage_errors(capsys, program):
    code, _, err = _run(capsys, "/nonexistent/prog.ngc", "--virtual")
    assert code == 2 and "no such file" in err
    code, _, err = _run(capsys, program, "--dialect", "ngc", "--card", "usb3", "--virtual")
    assert code == 2 and "unknown card" in err and "Traceback" not in err


def test_seed_logo_runs_with_a_work_offset_and_resumes_its_m0(capsys):
    # Fig. 3.10 climbs to Z+0.500 above its work zero; lc30a's Z travel tops out at machine 0,
    # so the machinist's touch-off (here --work-offset) is what lets it run.
    code, out, err = _run(capsys, LOGO, "--virtual", "--json")
    assert code == 1 and "leaves the soft limits" in err
    code, out, err = _run(capsys, LOGO, "--work-offset", "0,0,-1", "--virtual", "--json")
    assert code == 0, err
    result = json.loads(out)
    assert result["ok"] and result["blocks"] == 59
    assert "line 2: program stop (M0/M1): resuming" in err
    assert result["final_position"]["z"] == pytest.approx(-0.5, abs=1e-4)     # Z+0.500 in work coordinates


def test_bad_work_offset_is_a_usage_error(capsys, program):
    with pytest.raises(SystemExit) as info:
        _run(capsys, program, "--work-offset", "1,x,2", "--virtual")
    assert info.value.code == 2

"""`mill-console calibrate ...` on the simulated lc30a: the figures issue 8 asks for."""

import json

import pytest
from calib_helpers import NEAR_HOME

from console.cli import main
from console.profile import load_profile

LC30A = load_profile("lc30a")


def run_json(capsys, *argv):
    code = main(["calibrate", *argv, "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    return json.loads(out)


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_backlash_auto_matches_the_sim_and_compensation_leaves_little(capsys, axis):
    out = run_json(capsys, "backlash", "--axis", axis, "--auto", "--repeats", "2")
    assert list(out) == ["axis", "backlash", "spread", "samples", "residual"]
    assert out["axis"] == axis and out["samples"] == 2
    assert abs(out["backlash"] - LC30A.sim.axes[axis].backlash) <= 1e-4
    assert 0 <= out["residual"] <= 1e-4
    assert 0 <= out["spread"] < 1e-4


def test_tau_within_five_percent_on_every_axis(capsys):
    out = run_json(capsys, "tau")
    for axis in "xyz":
        truth = LC30A.sim.axes[axis].tau_s
        assert abs(out[axis]["tau_s"] - truth) <= 0.05 * truth
        assert out[axis]["sim_tau_s"] == truth
    # the true drive gains: X +1%, Y -1% (lc30a [sim])
    assert out["x"]["kt_per_s"] == pytest.approx(37.109 * 1.01, rel=0.005)
    assert out["y"]["kt_per_s"] == pytest.approx(37.109 * 0.99, rel=0.005)


def test_tau_flags_current_limited_steps(capsys, lc30a_copy):
    # a strong current limit (3 in/s^2): the axis coasts to rest after each step before the loop closes,
    # so the profile's own following-error limits hold
    path = lc30a_copy({"sim.axes.x.accel_limit_per_s2": 3.0})
    out = run_json(capsys, "tau", "--axis", "x", "--profile", str(path))["x"]
    limited = [s["dac_counts"] for s in out["steps"] if s["current_limited"]]
    assert limited and min(limited) > 32 and 127 in limited
    assert abs(out["tau_s"] - 0.030) <= 0.05 * 0.030


def test_tau_on_bench_mill_mm_whose_drive_cannot_brake_inside_min_ferror(capsys):
    # 250 mm/s at full scale against a 0.2 mm standstill limit: closing the loop on the moving axis faulted
    bench = load_profile("bench-mill-mm")
    out = run_json(capsys, "tau", "--axis", "x", "--profile", "bench-mill-mm")["x"]
    truth = bench.sim.axes["x"].tau_s
    assert out["sim_tau_s"] == truth
    assert abs(out["tau_s"] - truth) <= 0.05 * truth


def test_gains_matched_within_half_a_percent(capsys):
    out = run_json(capsys, "gains")
    assert out["mismatch_before_pct"] > 1.5          # lc30a's sim drives are +-1%
    assert out["mismatch_after_pct"] < 0.5
    assert out["gain_factor"]["x"] < 1.0 < out["gain_factor"]["y"]
    before, after = out["contour_error"]["before"], out["contour_error"]["after"]
    assert after["line45_max"] < before["line45_max"]
    assert after["circle_max"] < before["circle_max"]


def test_pid_matches_the_seed(capsys):
    out = run_json(capsys, "pid", "--axis", "x")["x"]
    assert out["kt_per_s"] == pytest.approx(37.1, abs=0.05)
    assert out["crossover_rad_s"] == pytest.approx(35.2, abs=0.05)
    assert out["bandwidth_hz"] == pytest.approx(5.6, abs=0.01)
    assert out["recommended_sample_hz"] == 112
    assert (out["kp"], out["ki"], out["kd_s"]) == (1.0, 0.0, 0.03)
    # the measured step follows the prediction and, critically damped, hardly overshoots
    assert out["step_rms_diff"] < 2e-4
    assert out["step_overshoot_measured"] <= 1e-4


def test_pitch_map_cuts_the_peak_error_tenfold(capsys, lc30a_copy):
    path = lc30a_copy({"sim.axes.x.pitch_error_amplitude": 0.003, "sim.axes.x.pitch_error_period": 2.0, **NEAR_HOME})
    out = run_json(capsys, "pitch", "--axis", "x", "--profile", str(path), "--start", "1", "--end", "2.5")
    assert out["peak_error_before"] > 0.002
    assert out["peak_error_after"] * 10 <= out["peak_error_before"]
    assert out["points"] == 16 and len(out["pitch_map"]) == 16


def test_save_is_atomic_and_keeps_the_previous_file(capsys, lc30a_copy):
    path = lc30a_copy({"axes.x.drive.tau_s": 0.05})
    original = path.read_bytes()
    out = run_json(capsys, "tau", "--axis", "x", "--profile", str(path), "--save")
    assert out["saved"] == str(path)
    assert path.with_name("mill.toml.bak").read_bytes() == original
    saved = load_profile(path)
    assert saved.axes["x"].drive.tau_s == pytest.approx(0.030, rel=0.05)
    assert saved.axes["y"].drive.tau_s == 0.030                 # only X was measured
    assert "# §2.3.2" in path.read_text()                        # comments kept


def test_manual_backlash_needs_a_terminal(capsys, monkeypatch):
    monkeypatch.setattr("sys.stdin.isatty", lambda: False, raising=False)
    code = main(["calibrate", "backlash", "--axis", "x"])
    _, err = capsys.readouterr()
    assert code == 2 and "--auto" in err and "Traceback" not in err


def test_missing_profile_is_a_clean_error(capsys):
    code = main(["calibrate", "tau", "--profile", "/nonexistent/p.toml"])
    _, err = capsys.readouterr()
    assert code == 2 and "file not found" in err


def test_help_lists_every_wizard(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["calibrate", "--help"])
    out, _ = capsys.readouterr()
    assert exc.value.code == 0
    assert all(name in out for name in ("backlash", "tau", "gains", "pid", "pitch"))
    assert "0.5%" in out


def test_unknown_wizard_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["calibrate", "spindle"])
    assert exc.value.code == 2


def test_pitch_range_checked_before_anything_moves(capsys):
    assert main(["calibrate", "pitch", "--start", "3", "--end", "2"]) == 2
    assert "at least one spacing" in capsys.readouterr().err


def test_pitch_beyond_the_soft_limits_is_refused_by_the_engine(capsys, lc30a_copy):
    path = lc30a_copy(NEAR_HOME)
    assert main(["calibrate", "pitch", "--profile", str(path), "--start", "11", "--end", "13"]) == 1
    err = capsys.readouterr().err
    assert "soft limits" in err and "Traceback" not in err


def test_saved_pid_gains_also_run_in_the_engine(lc30a_copy):
    from console.calibration.pid import PidWizard
    from console.engine import connect
    path = lc30a_copy({"axes.x.pid.kd": 0.01})
    profile = load_profile(path)
    client = connect(profile, "sim", virtual=True)
    w = PidWizard(client, profile, ("x",), measure=False, save=True)
    assert w.run_to_end() == "done"
    assert load_profile(path).axes["x"].pid.kd == 0.03
    assert client.engine.clu.gains(0).kd == pytest.approx(0.03)
    client.close()

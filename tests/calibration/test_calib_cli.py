"""`mill-console calibrate ...` on the simulated lc30a: the figures issue 8 asks for."""

import json

import pytest
from calib_helpers import NEAR_HOME, StatusOverride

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
    truth, blu = LC30A.sim.axes[axis].backlash, LC30A.axes[axis].units_per_count
    assert LC30A.axes[axis].backlash != truth                     # the profile starts from a wrong value
    assert abs(out["backlash"] - truth) <= 2 * blu + 1e-12
    # X's screw has a pitch error: over the gap the lead changes by up to 2 pi A / P x gap (~0.8 BLU)
    assert 0 <= out["residual"] <= 2 * blu
    assert 0 <= out["spread"] < 1e-4


def test_backlash_from_zero_finds_the_true_gap(capsys, lc30a_copy):
    # the old wizard reversed 3x the profile's value: with 0 it never crossed the gap
    path = lc30a_copy({"axes.x.backlash": 0.0})
    out = run_json(capsys, "backlash", "--axis", "x", "--auto", "--repeats", "2", "--profile", str(path))
    assert abs(out["backlash"] - LC30A.sim.axes["x"].backlash) <= 2e-4


def test_backlash_larger_than_the_search_limit_is_refused_with_the_limit(capsys):
    code = main(["calibrate", "backlash", "--axis", "y", "--auto", "--repeats", "1", "--max-travel", "0.02"])
    err = capsys.readouterr().err
    assert code == 1 and "did not move within 0.0200 in" in err and "Traceback" not in err


def test_tau_within_five_percent_on_every_axis(capsys):
    out = run_json(capsys, "tau")
    for axis in "xyz":
        truth = LC30A.sim.axes[axis].tau_s
        assert LC30A.axes[axis].drive.tau_s != truth                  # the profile's tau is not the answer
        assert abs(out[axis]["tau_s"] - truth) <= 0.05 * truth
        assert out[axis]["sim_tau_s"] == truth
        # the true drive gains of lc30a's [sim], not the profile's 2850 rpm
        gain = LC30A.sim.axes[axis].rpm_at_full_scale / LC30A.axes[axis].drive.rpm_at_full_scale
        assert out[axis]["kt_per_s"] == pytest.approx(LC30A.axis_model(axis).kt_per_s * gain, rel=0.005)
        assert out[axis]["friction_v"] == pytest.approx(LC30A.sim.axes[axis].friction_v, abs=0.01)


def test_tau_compares_with_the_sim_only_on_the_simulated_card():
    from console.calibration.tau import TauWizard
    from console.engine import connect

    real = connect(LC30A, "sim", virtual=True)
    w = TauWizard(StatusOverride(real, card="serial"), LC30A, ("x",), save=False)
    assert w.run_to_end(sleep=real.sleep) == "done"
    entry = w.result()["x"]
    assert "sim_tau_s" not in entry and "tau_error_pct" not in entry
    assert abs(entry["tau_s"] - LC30A.sim.axes["x"].tau_s) <= 0.05 * LC30A.sim.axes["x"].tau_s
    real.close()


def test_tau_flags_current_limited_steps(capsys, lc30a_copy):
    # a strong current limit (3 in/s^2): the axis coasts to rest after each step before the loop closes,
    # so the profile's own following-error limits hold
    path = lc30a_copy({"sim.axes.x.accel_limit_per_s2": 3.0})
    out = run_json(capsys, "tau", "--axis", "x", "--profile", str(path))["x"]
    limited = [s["dac_counts"] for s in out["steps"] if s["current_limited"]]
    assert limited and min(limited) > 32 and 127 in limited
    assert abs(out["tau_s"] - LC30A.sim.axes["x"].tau_s) <= 0.05 * LC30A.sim.axes["x"].tau_s


def test_tau_on_bench_mill_mm_whose_drive_cannot_brake_inside_min_ferror(capsys):
    # 250 mm/s at full scale against a 0.2 mm standstill limit: closing the loop on the moving axis faulted
    bench = load_profile("bench-mill-mm")
    out = run_json(capsys, "tau", "--axis", "x", "--profile", "bench-mill-mm")["x"]
    truth = bench.sim.axes["x"].tau_s
    assert out["sim_tau_s"] == truth
    assert abs(out["tau_s"] - truth) <= 0.05 * truth


def test_gains_matched_within_half_a_percent(capsys):
    out = run_json(capsys, "gains")
    assert out["mismatch_before_pct"] > 1.5          # lc30a's sim drives: X +1.5%, Y -1%
    assert out["mismatch_after_pct"] < 0.5
    assert out["gain_factor"]["x"] < 1.0 < out["gain_factor"]["y"]
    before, after = out["contour_error"]["before"], out["contour_error"]["after"]
    assert after["line45_max"] < before["line45_max"]
    assert after["circle_max"] < before["circle_max"]


def test_pid_designs_from_the_measured_drive(capsys):
    # the design comes from open-loop steps on the machine, not from the profile's 2850 rpm and 30 ms
    out = run_json(capsys, "pid", "--axis", "x")["x"]
    sim = LC30A.sim.axes["x"]
    true_kt = LC30A.axis_model("x").kt_per_s * sim.rpm_at_full_scale / LC30A.axes["x"].drive.rpm_at_full_scale
    assert out["model"] == "measured"
    assert out["kt_per_s"] == pytest.approx(true_kt, rel=0.005)
    assert out["tau_s"] == pytest.approx(sim.tau_s, rel=0.05)
    assert out["kp"] == 1.0 and out["ki"] == 0.0
    assert out["kd_s"] == pytest.approx(out["tau_s"], rel=1e-6)          # pole-zero cancellation
    assert out["crossover_rad_s"] == pytest.approx((true_kt / sim.tau_s) ** 0.5, rel=0.03)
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
    assert saved.axes["x"].drive.tau_s == pytest.approx(LC30A.sim.axes["x"].tau_s, rel=0.05)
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
    assert all(name in out for name in ("backlash", "tau", "gains", "pid", "pitch", "encoder", "homing",
                                        "ballbar", "commission"))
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
    w = PidWizard(client, profile, ("x",), measure=False, save=True)     # the drive is still measured first
    assert w.run_to_end() == "done"
    saved_kd = load_profile(path).axes["x"].pid.kd
    assert saved_kd == pytest.approx(profile.sim.axes["x"].tau_s, rel=0.05)   # Kd = measured tau_m (Kp 1)
    assert client.engine.clu.gains(0).kd == pytest.approx(saved_kd)
    client.close()

"""Commissioning from a profile of guesses: encoder check, homing margin, the sequence's save-on-yes."""

import numpy as np
import pytest
from calib_helpers import NEAR_HOME

from console.calibration.commission import CommissionWizard
from console.calibration.encoder_check import EncoderCheckWizard
from console.calibration.homing_margin import HomingMarginWizard
from console.cli import main
from console.engine import connect
from console.profile import PROFILE_DIR, load_profile, save_profile_values

UNKNOWN = load_profile("unknown-mill")


@pytest.fixture
def unknown_copy(tmp_path):
    path = tmp_path / "unknown.toml"
    path.write_bytes((PROFILE_DIR / "unknown-mill.toml").read_bytes())
    return path


def test_unknown_mill_guesses_are_none_of_the_plant():
    for a in "xyz":
        ax, sim = UNKNOWN.axes[a], UNKNOWN.sim.axes[a]
        assert ax.backlash == 0.0 and ax.gain_factor == 1.0 and ax.pitch_map == ()
        assert sim.backlash > 0 and abs(sim.tau_s / ax.drive.tau_s - 1) > 0.1
        assert abs(sim.rpm_at_full_scale / ax.drive.rpm_at_full_scale - 1) > 0.02
    assert UNKNOWN.sim.axes["x"].pitch_error_amplitude > 0


def test_encoder_check_passes_with_the_counts_per_unit():
    client = connect(UNKNOWN, "sim", virtual=True)
    w = EncoderCheckWizard(client, UNKNOWN, save=False)
    assert w.run_to_end() == "done", w.error
    for a in "xyz":
        assert w.result()[a]["direction_ok"] and abs(w.result()[a]["error_pct"]) < 1.0
    client.close()


def test_wrong_polarity_is_caught_open_loop_and_the_machine_goes_off():
    client = connect(UNKNOWN, "sim", virtual=True)
    client.card.inject("wrong_polarity", 1)
    w = EncoderCheckWizard(client, UNKNOWN, save=False)
    assert w.run_to_end() == "failed"
    assert "Y polarity wrong" in w.error and "motor leads" in w.error
    status = client.status()
    assert not status.enabled and not status.fault      # switched off before any loop ran away
    client.close()


def test_homing_margin_reads_the_index_where_the_sim_has_it():
    client = connect(UNKNOWN, "sim", virtual=True)
    w = HomingMarginWizard(client, UNKNOWN, save=False)
    assert w.run_to_end() == "done", w.error
    out = w.result()
    for a in "xyz":
        assert abs(out[a]["release_to_index"] - out[a]["sim_release_to_index"]) <= 2 * UNKNOWN.axes[a].units_per_count
        assert out[a]["repeat_spread"] <= UNKNOWN.axes[a].units_per_count
    assert not out["x"]["ok"] and "move the switch" in out["x"]["advice"]     # X's switch is near an index mark
    assert out["y"]["ok"] and out["z"]["ok"]
    client.close()


def test_declined_proposal_leaves_the_file_and_puts_the_engine_back(unknown_copy):
    save_profile_values(unknown_copy, NEAR_HOME)
    profile = load_profile(unknown_copy)
    client = connect(profile, "sim", virtual=True)
    w = CommissionWizard(client, profile, stages=("tau", "backlash"), repeats=1)
    assert [s.title for s in w.steps][:2] == ["Measure: tau", "Save tau?"]
    w.confirm()
    while w.state == "running":
        wait = w.pump()
        if wait:
            client.sleep(wait)
    before = unknown_copy.read_bytes()
    rows = dict((k, (b, a)) for k, b, a in w.proposal())
    assert rows["axes.x.drive.tau_s"][0] == 0.025                          # the datasheet's, before
    assert rows["axes.x.drive.tau_s"][1] == pytest.approx(UNKNOWN.sim.axes["x"].tau_s, rel=0.05)
    w.decline()                                                             # "no": not saved
    assert unknown_copy.read_bytes() == before
    assert w.step.title == "Measure: backlash x"
    w.confirm()
    while w.state == "running":
        wait = w.pump()
        if wait:
            client.sleep(wait)
    assert w.step.title == "Save backlash x?"
    w.confirm()                                                             # "yes": saved
    while w.state == "running":
        w.pump()
    saved = load_profile(unknown_copy)
    assert abs(saved.axes["x"].backlash - UNKNOWN.sim.axes["x"].backlash) <= 2e-4
    assert saved.axes["x"].drive.tau_s == 0.025                             # tau was declined
    assert client.engine.profile.axes["x"].backlash == saved.axes["x"].backlash
    client.close()


def test_commission_without_a_terminal_needs_auto(capsys, monkeypatch):
    monkeypatch.setattr("sys.stdin.isatty", lambda: False, raising=False)
    assert main(["calibrate", "commission", "--profile", "unknown-mill"]) == 2
    assert "--auto" in capsys.readouterr().err


def test_ballbar_fit_recovers_synthetic_errors():
    from console.calibration.ballbar_fit import combine, fit_run
    radius, speed = 0.5, 0.2
    lag = {"x": 0.026, "y": 0.028}
    gap = {"x": 0.004, "y": 0.003}

    def lost_motion(screw, b):
        table, out = screw[0], np.empty_like(screw)
        for k, s in enumerate(screw):
            table = min(max(table, s), s + b)
            out[k] = table
        return out

    def run(direction):
        period_s = 2 * np.pi * radius / speed
        t = np.arange(-0.25 * period_s, period_s, 1 / 150)                  # sampled at 150 Hz
        w = direction * speed / radius
        x = lost_motion(radius * np.cos(w * (t - lag["x"])), gap["x"])
        y = lost_motion(radius * np.sin(w * (t - lag["y"])), gap["y"])
        keep = t >= 0
        return fit_run(3 + x[keep], 2 + y[keep], (3.1, 1.95), radius)   # centre guess off, as a set-up is

    rep = combine(run(1), run(-1), radius, speed * 60)
    assert rep.backlash == pytest.approx((gap["x"], gap["y"]), rel=0.02)
    # the lost motion shares a little of the sin 2theta shape: within the 10% the issue asks of the sim
    assert rep.servo_mismatch_ms == pytest.approx(1000 * (lag["x"] - lag["y"]), rel=0.10)
    assert abs(rep.squareness_urad) < 20 and all(abs(s) < 50 for s in rep.scale_mismatch_ppm)

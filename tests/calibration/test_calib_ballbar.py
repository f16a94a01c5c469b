"""Virtual ballbar on a simulated mill with injected gain mismatch and backlash: found, then fixed by the wizards."""

import json

import pytest
from calib_helpers import NEAR_HOME

from console.calibration.backlash import BacklashWizard
from console.calibration.ballbar import BallbarWizard
from console.calibration.gains import GainsWizard
from console.cli import main
from console.engine import connect
from console.profile import load_profile

INJECTED = {"sim.axes.x.backlash": 0.004, "sim.axes.y.backlash": 0.003,
            "sim.axes.x.rpm_at_full_scale": 2850.0 * 1.02, "sim.axes.y.rpm_at_full_scale": 2850.0 * 0.98,
            "sim.axes.x.pitch_error_amplitude": 0.0,
            "axes.x.backlash": 0.0, "axes.y.backlash": 0.0, **NEAR_HOME}
CIRCLE = {"radius": 0.5, "feed_per_min": 12.0, "centre": (1.0, 1.0)}


def _ballbar(client, profile):
    w = BallbarWizard(client, profile, **CIRCLE)
    assert w.run_to_end() == "done", w.error
    return w.result()


def test_ballbar_finds_the_injected_errors_and_the_wizards_fix_them(lc30a_copy):
    profile = load_profile(lc30a_copy(INJECTED))
    kt = profile.axis_model("x").kt_per_s
    injected_ms = 1000 * (1 / (kt * 1.02) - 1 / (kt * 0.98))
    client = connect(profile, "sim", virtual=True)
    before = _ballbar(client, profile)
    assert before["backlash"]["x"] == pytest.approx(0.004, rel=0.10)
    assert before["backlash"]["y"] == pytest.approx(0.003, rel=0.10)
    assert before["servo_mismatch_ms"] == pytest.approx(injected_ms, rel=0.10)
    # the wizards the report names, run (not saved: their run-time values stay in the engine)
    for axis in "xy":
        assert BacklashWizard(client, profile, axis, repeats=1, save=False).run_to_end() == "done"
    assert GainsWizard(client, profile, ("x", "y"), save=False).run_to_end() == "done"
    after = _ballbar(client, profile)
    assert abs(after["backlash"]["x"]) < 0.1 * before["backlash"]["x"]
    assert abs(after["backlash"]["y"]) < 0.1 * before["backlash"]["y"]
    assert abs(after["servo_mismatch_ms"]) < 0.2 * abs(before["servo_mismatch_ms"])
    assert after["circularity"] < 0.25 * before["circularity"]
    client.close()


def test_ballbar_cli_json_fields(capsys, lc30a_copy):
    path = lc30a_copy(INJECTED)
    code = main(["calibrate", "ballbar", "--profile", str(path), "--radius", "0.3", "--feed", "12",
                 "--center", "1,1", "--plane", "XY", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    js = json.loads(out)
    assert list(js) == ["plane", "radius", "feed_per_min", "circularity", "backlash", "reversal_spike",
                        "servo_mismatch_ms", "squareness", "scale_mismatch", "source"]
    assert js["plane"] == "XY" and js["source"] == "linear_encoder" and set(js["backlash"]) == {"x", "y"}


def test_ballbar_circle_outside_the_soft_limits_is_refused_before_moving(capsys):
    assert main(["calibrate", "ballbar", "--radius", "0.5", "--center", "0.2,1"]) == 2
    assert "soft limits" in capsys.readouterr().err

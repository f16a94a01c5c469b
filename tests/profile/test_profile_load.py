"""Every shipped profile loads; lc30a's derived figures match the seed (§2.3.4)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from console.profile import PROFILE_DIR, load_profile

SHIPPED = sorted(PROFILE_DIR.glob("*.toml"))


def test_there_are_shipped_profiles():
    assert {p.stem for p in SHIPPED} >= {"lc30a", "bench-mill-mm"}


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_every_shipped_profile_loads(path):
    profile = load_profile(path)
    assert set(profile.axes) == {"x", "y", "z"}
    assert profile.sim is not None
    for name in "xyz":
        model = profile.axis_model(name)
        assert model.kt_per_s > 0 and model.bandwidth_hz > 0


def test_lc30a_matches_the_seed():
    profile = load_profile("lc30a")
    for name in "xy":
        model = profile.axis_model(name)
        assert model.kt_per_s == pytest.approx(37.1, abs=0.1)
        assert model.bandwidth_hz == pytest.approx(5.6, abs=0.05)
        assert model.recommended_sample_hz >= 112
    for name in "xyz":
        assert profile.axes[name].units_per_count == pytest.approx(0.0001)
    assert profile.sample_hz == 150.0


def test_bench_mill_is_metric_at_1khz():
    profile = load_profile("bench-mill-mm")
    assert profile.units == "mm" and profile.sample_hz == 1000.0
    assert profile.axes["x"].units_per_count == pytest.approx(5.0 / 4000)


def test_profile_check_json_command():
    out = subprocess.run([sys.executable, "-m", "console", "profile", "check", "lc30a", "--json"],
                         capture_output=True, text=True, check=True).stdout
    data = json.loads(out)
    assert data["units"] == "inch" and data["sample_hz"] == 150.0
    for name in "xy":
        axis = data["axes"][name]
        assert axis["kt_per_s"] == pytest.approx(37.1, abs=0.1)
        assert axis["bandwidth_hz"] == pytest.approx(5.6, abs=0.05)
        assert axis["recommended_sample_hz"] >= 112
        assert axis["blu"] == pytest.approx(0.0001)


def test_profile_check_table_and_path(tmp_path):
    copy = tmp_path / "mine.toml"
    copy.write_text((PROFILE_DIR / "lc30a.toml").read_text())
    proc = subprocess.run([sys.executable, "-m", "console", "profile", "check", str(copy)],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert "37.1" in proc.stdout

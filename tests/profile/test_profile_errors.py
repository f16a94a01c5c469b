"""Bad profiles: every kind of mistake is a clear error naming file and key, exit 1, no traceback."""

import subprocess
import sys

import pytest

from console.profile import PROFILE_DIR, ProfileError, parse_profile

GOOD = (PROFILE_DIR / "lc30a.toml").read_text()


def _replace(old: str, new: str) -> str:
    assert old in GOOD, old
    return GOOD.replace(old, new, 1)


CASES = {
    "unknown key": (_replace("ppr = 100  ", "pprr = 100  "), ["axes.x.encoder.pprr", "axes.x.encoder.ppr"]),
    "missing key": (_replace("sample_hz = 150.0", ""), ["machine.sample_hz", "missing"]),
    "wrong type": (_replace("ppr = 100  ", 'ppr = "a hundred"  '), ["axes.x.encoder.ppr"]),
    "out of range": (_replace("bits = 8 ", "bits = 99 "), ["dac.bits"]),
    "bad choice": (_replace('units = "inch"', 'units = "furlong"'), ["machine.units", "inch"]),
    "not finite": (_replace("tau_s = 0.030  ", "tau_s = nan  "), ["axes.x.drive.tau_s", "finite"]),
    "bad pitch map": (_replace("gain_factor = 1.0                 # software",
                               "pitch_map = [[0.0, nan, 0.0]]\ngain_factor = 1.0  # software"),
                      ["axes.x.pitch_map[0]", "finite"]),
    "not toml": ("[machine\nname = 1", ["not valid TOML"]),
    "loop limit out of range": (_replace("loop_limit = 1000000", "loop_limit = 10"), ["gcode.loop_limit"]),
    "subroutine path not a list of names": (_replace("subroutine_path = []", "subroutine_path = [1, \"\"]"),
                                            ["gcode.subroutine_path", "directory names"]),
}


@pytest.mark.parametrize("name", CASES)
def test_bad_profile_is_a_clear_error(name):
    text, must_mention = CASES[name]
    with pytest.raises(ProfileError) as info:
        parse_profile(text, "bad.toml")
    message = str(info.value)
    assert "bad.toml" in message
    for word in must_mention:
        assert word in message, (word, message)


def test_all_problems_reported_at_once():
    text = _replace("ppr = 100  ", "ppr = -5  ").replace("bits = 8 ", "bits = 99 ", 1)
    with pytest.raises(ProfileError) as info:
        parse_profile(text, "bad.toml")
    assert len(info.value.problems) >= 2


@pytest.mark.parametrize("name", CASES)
def test_bad_profile_cli_exit_1_without_traceback(name, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(CASES[name][0])
    proc = subprocess.run([sys.executable, "-m", "console", "profile", "check", str(path)],
                          capture_output=True, text=True)
    assert proc.returncode == 1
    assert "Traceback" not in proc.stderr and "Traceback" not in proc.stdout
    assert "bad.toml" in proc.stderr


def test_missing_profile_is_usage_error(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "console", "profile", "check", str(tmp_path / "none.toml")],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "file not found" in proc.stderr and "Traceback" not in proc.stderr


def test_language_keys_load_with_their_defaults_when_absent():
    text = _replace("subroutine_path = []", "").replace("loop_limit = 1000000", "")
    profile = parse_profile(text, "old.toml")
    assert profile.subroutine_path == () and profile.loop_limit == 1_000_000
    given = parse_profile(_replace("subroutine_path = []", 'subroutine_path = ["subs", "~/ngc"]'), "p.toml")
    assert given.subroutine_path == ("subs", "~/ngc")

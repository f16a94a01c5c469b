"""Path-control keys (issue 13): start mode, G64 P/Q defaults and per-axis accelerations, bounded."""

import pytest

from console.profile import PROFILE_DIR, ProfileError, load_profile, parse_profile

GOOD = (PROFILE_DIR / "lc30a.toml").read_text()


def _with(old: str, new: str) -> str:
    assert old in GOOD, old
    return GOOD.replace(old, new, 1)


@pytest.mark.parametrize("name", ["lc30a", "bench-mill-mm", "unknown-mill"])
def test_every_shipped_profile_sets_the_path_keys(name):
    text = (PROFILE_DIR / f"{name}.toml").read_text()
    for key in ("path_mode", "path_tolerance", "naive_cam_tolerance"):
        assert f"\n{key} = " in text
    assert text.count("\nmax_accel_per_s2 = ") == 3


def test_the_seed_starts_in_exact_stop_and_the_bench_mill_blends():
    seed, bench = load_profile("lc30a"), load_profile("bench-mill-mm")
    assert seed.path_mode == "G61.1" and bench.path_mode == "G64"
    assert bench.path_tolerance == 0.02 and all(a.max_accel == 500.0 for a in bench.axes.values())


@pytest.mark.parametrize("old,new,key", [
    ('path_mode = "G61.1"', 'path_mode = "G62"', "motion.path_mode"),
    ("path_tolerance = 0.001", "path_tolerance = -0.001", "motion.path_tolerance"),
    ("path_tolerance = 0.001", "path_tolerance = 0.5", "motion.path_tolerance"),
    ("naive_cam_tolerance = 0.0", 'naive_cam_tolerance = "fine"', "motion.naive_cam_tolerance"),
    ("max_accel_per_s2 = 1.0", "max_accel_per_s2 = -1.0", "axes.x.max_accel_per_s2"),
])
def test_a_bad_path_key_is_an_error_naming_it(old, new, key):
    with pytest.raises(ProfileError) as info:
        parse_profile(_with(old, new), "bad.toml")
    assert key in str(info.value)


def test_absent_path_keys_take_the_seed_behaviour():
    text = GOOD
    for line in GOOD.splitlines():
        if line.startswith(("path_mode", "path_tolerance", "naive_cam_tolerance", "max_accel_per_s2")):
            text = text.replace(line + "\n", "")
    prof = parse_profile(text, "old.toml")
    assert prof.path_mode == "G61.1" and prof.path_tolerance == 0.0 and prof.axes["x"].max_accel == 0.0

"""Saving a profile: atomic (temp, fsync, rename), validated first, previous file kept as a backup."""

import os

import pytest

from console.profile import PROFILE_DIR, ProfileError, load_profile, save_profile_values
from console.profile import save as save_module


@pytest.fixture
def profile_copy(tmp_path):
    path = tmp_path / "mill.toml"
    path.write_text((PROFILE_DIR / "lc30a.toml").read_text())
    return path


def test_save_changes_value_keeps_comments_and_backup(profile_copy):
    before = profile_copy.read_text()
    save_profile_values(profile_copy, {"axes.x.backlash": 0.0412})
    assert load_profile(profile_copy).axes["x"].backlash == pytest.approx(0.0412)
    assert "§3.4.3" in profile_copy.read_text()           # comments survive
    assert (profile_copy.parent / "mill.toml.bak").read_text() == before


def test_invalid_value_changes_nothing(profile_copy):
    before = profile_copy.read_text()
    with pytest.raises(ProfileError):
        save_profile_values(profile_copy, {"axes.x.backlash": -1.0})
    assert profile_copy.read_text() == before
    assert not (profile_copy.parent / "mill.toml.bak").exists()


def test_unknown_table_changes_nothing(profile_copy):
    before = profile_copy.read_text()
    with pytest.raises(ProfileError):
        save_profile_values(profile_copy, {"axes.w.backlash": 0.01})
    assert profile_copy.read_text() == before


def test_interrupted_after_temp_written_leaves_original(profile_copy, monkeypatch):
    before = profile_copy.read_text()

    def crash(src, dst):
        assert os.path.getsize(src) > 0     # the temp file was fully written and synced
        raise OSError("power lost")

    monkeypatch.setattr(save_module.os, "replace", crash)
    with pytest.raises(OSError):
        save_profile_values(profile_copy, {"axes.x.backlash": 0.05})
    assert profile_copy.read_text() == before
    leftovers = [p.name for p in profile_copy.parent.iterdir() if p.suffix == ".tmp"]
    assert leftovers == []

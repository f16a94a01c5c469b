"""Fixtures for the calibration tests: temporary copies of lc30a, optionally with a changed [sim]."""

import shutil

import pytest

from console.profile import PROFILE_DIR, save_profile_values


@pytest.fixture
def lc30a_copy(tmp_path):
    """Write a copy of lc30a with some values changed; returns its path (no .bak left behind)."""

    def make(updates=None, name="mill.toml"):
        path = tmp_path / name
        shutil.copy(PROFILE_DIR / "lc30a.toml", path)
        if updates:
            save_profile_values(path, updates)
            path.with_name(name + ".bak").unlink()
        return path

    return make

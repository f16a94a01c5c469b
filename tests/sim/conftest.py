"""Fixtures for the simulator tests: the lc30a profile."""

import pytest

from console.profile import load_profile


@pytest.fixture(scope="session")
def lc30a():
    return load_profile("lc30a")

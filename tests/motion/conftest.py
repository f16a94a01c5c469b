"""Fixtures for the motion tests: the two shipped profiles."""

from __future__ import annotations

import pytest

from console.profile import load_profile


@pytest.fixture(scope="session")
def lc30a():
    return load_profile("lc30a")


@pytest.fixture(scope="session")
def mm():
    return load_profile("bench-mill-mm")

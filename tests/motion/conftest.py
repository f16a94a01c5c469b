"""Fixtures for the motion tests: the two shipped profiles (bench-mill-mm in exact stop: the seed's invariants)."""

from __future__ import annotations

import dataclasses

import pytest

from console.profile import load_profile


@pytest.fixture(scope="session")
def lc30a():
    return load_profile("lc30a")


@pytest.fixture(scope="session")
def mm():
    """bench-mill-mm as the seed's planner runs it (G61.1); tests/motion/*blend* test its G64."""
    return dataclasses.replace(load_profile("bench-mill-mm"), path_mode="G61.1")

"""UI test fixtures: the lc30a profile; helpers live in ui_helpers.py (a unique module name)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from console.profile import load_profile  # noqa: E402


@pytest.fixture(scope="session")
def lc30a():
    return load_profile("lc30a")


"""Fault-injection suite: the tally of runs, kills, faults latched, setpoints lost and files lost, printed at the end."""

from __future__ import annotations

import json
import os

import pytest

from faults_tally import TALLY


def pytest_terminal_summary(terminalreporter):
    if not any(TALLY.values()):
        return
    terminalreporter.write_sep("-", "fault-injection tally")
    terminalreporter.write_line(json.dumps(TALLY, sort_keys=True))
    path = os.environ.get("FAULTS_TALLY_FILE")
    if path:
        with open(path, "w", encoding="utf-8") as f:
            json.dump(TALLY, f, indent=2, sort_keys=True)


@pytest.fixture
def tally():
    return TALLY

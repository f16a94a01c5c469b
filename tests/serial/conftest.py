"""Fixtures for the serial-card tests: a tiny fake plant, an in-process emulator on a real pty, cleanup."""

from __future__ import annotations

import threading

import pytest
from serial_helpers import FakePlant

from console.cards.serial.emulator import CardEmulator
from console.cards.serial.links import PtyLink
from console.profile import load_profile


@pytest.fixture(scope="session")
def profile():
    return load_profile("lc30a")


@pytest.fixture
def emulator_factory(profile):
    """Start CardEmulator(s) on real ptys in threads; stop them and close their ptys afterwards."""
    running = []

    def start(card=None, **kwargs):
        link = PtyLink()
        emu = CardEmulator(card if card is not None else FakePlant(profile), profile, link, **kwargs)
        thread = threading.Thread(target=emu.serve, daemon=True)
        thread.start()
        running.append((emu, thread))
        return emu, link.path

    yield start
    for emu, thread in running:
        emu.stop()
        thread.join(timeout=5)


@pytest.fixture
def cards():
    """SerialCards opened in a test; closed afterwards."""
    opened = []
    yield opened
    for card in opened:
        card.close()

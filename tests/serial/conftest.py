"""Fixtures for the serial-card tests: a tiny fake plant, an in-process emulator on a real pty, cleanup."""

from __future__ import annotations

import threading

import pytest

from console.cards.base import CardReading, CardStatus
from console.cards.serial.emulator import CardEmulator
from console.cards.serial.links import PtyLink
from console.profile import load_profile


class FakePlant:
    """A Card whose axes integrate the DAC (counts per period = dac / 4); raw counters wrap at counter_bits."""

    name = "fake"

    def __init__(self, profile):
        self.mask = (1 << profile.counter_bits) - 1
        self.pos = [1000.0, 2000.0, 3000.0]
        self.armed = [False] * 3
        self.latched = [False] * 3
        self.writes = 0

    def open(self) -> None:
        pass

    def read(self) -> CardReading:
        return CardReading(counters=[int(p) & self.mask for p in self.pos],
                           index_latched=list(self.latched),
                           index_counts=[int(p) & self.mask if l else 0 for p, l in zip(self.pos, self.latched)],
                           table_pos=[p * 1e-4 for p in self.pos], status=CardStatus())

    def write(self, dac_counts, enable) -> None:
        self.writes += 1
        for a in range(3):
            if enable:
                self.pos[a] += dac_counts[a] / 4.0
            if self.armed[a] and int(self.pos[a]) % 100 == 0:
                self.latched[a], self.armed[a] = True, False

    def arm_index(self, axis: int) -> None:
        self.armed[axis], self.latched[axis] = True, False

    def close(self) -> None:
        pass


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

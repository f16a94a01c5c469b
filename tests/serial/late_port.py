"""A Port to an in-process CardEmulator with no thread and no wall clock: replies come N samples late.

What the host writes is handled by the emulator at once; what the card sends is held until the host
has run `late` more samples (configuration replies) or released at once (cyclic frames), so a test
sees, sample by sample, what a host does while a slow card's handshake reply is on its way.
"""

from __future__ import annotations

from serial_helpers import FakePlant

from console.cards.serial import cobs
from console.cards.serial import frames as fr
from console.cards.serial.emulator import CardEmulator
from console.cards.serial.port import LinkLost


def frame_type(wire: bytes) -> int:
    return cobs.decode(wire[:-1])[0]


class _Capture:
    """The emulator's link: every frame it sends goes to the port's queue."""

    closed = False

    def __init__(self, port):
        self.port = port

    def send(self, data: bytes) -> bool:
        self.port._from_card(data)
        return True

    def fileno(self):
        return None

    def poll(self) -> None:
        pass

    def recv(self) -> bytes:
        return b""

    def close(self) -> None:
        pass


class LatePort:
    """Stands in for SerialCard.port. `sample` is advanced by the test (VirtualClient.on_cycle)."""

    def __init__(self, profile, card=None):
        self.emu = CardEmulator(card if card is not None else FakePlant(profile), profile, _Capture(self))
        self.sample = 0
        self.late = 0                 # samples a configuration reply is held
        self.silent = False           # the card sends nothing (a hung card)
        self.drop_cyclic = 0          # the card's next N cyclic frames are lost on the way
        self.is_open = False
        self.tx_timeouts = 0
        self.sent: list[tuple[int, int]] = []     # (sample, frame type) of everything the host wrote
        self._queue: list[tuple[int, bytes]] = []

    def tick(self, _eng=None) -> None:
        self.sample += 1

    def cyclic_per_sample(self, first: int, stop: int) -> list[int]:
        """HOST_CYCLIC frames written in each sample of [first, stop)."""
        counts = [0] * (stop - first)
        for sample, kind in self.sent:
            if kind == fr.HOST_CYCLIC and first <= sample < stop:
                counts[sample - first] += 1
        return counts

    # --- the Port interface ---
    def open(self, name_holder: bool = True) -> None:
        self.is_open = True

    def close(self) -> None:
        self.is_open = False

    def write(self, data: bytes) -> None:
        if not self.is_open:
            raise LinkLost("write failed: port closed")
        self.sent.append((self.sample, frame_type(data)))
        self.emu._receive(data)

    def read_until(self, deadline: float) -> bytes:
        if not self.is_open:
            raise LinkLost("read failed: port closed")
        ready = [data for when, data in self._queue if when <= self.sample]
        self._queue = [(when, data) for when, data in self._queue if when > self.sample]
        return b"".join(ready)

    def _from_card(self, data: bytes) -> None:
        if self.silent:
            return
        kind = frame_type(data)
        if kind == fr.CARD_CYCLIC and self.drop_cyclic:
            self.drop_cyclic -= 1
            return
        held = self.late if kind & fr.REPLY and kind != fr.CARD_CYCLIC else 0
        self._queue.append((self.sample + held, data))

"""Seeded link faults for the emulator: drop whole frames, or flip one bit of a frame on the wire."""

from __future__ import annotations

import random


class FaultInjector:
    """Decides per frame whether to drop or corrupt it; counts what it did."""

    def __init__(self, drop_rate: float = 0.0, corrupt_rate: float = 0.0, seed: int = 0):
        self.drop_rate = drop_rate
        self.corrupt_rate = corrupt_rate
        self.rng = random.Random(seed)
        self.dropped = 0
        self.corrupted = 0

    def apply(self, wire_frame: bytes) -> bytes:
        """The frame as it arrives (b"" if dropped). `wire_frame` ends with its 0x00 delimiter."""
        if self.drop_rate and self.rng.random() < self.drop_rate:
            self.dropped += 1
            return b""
        if self.corrupt_rate and len(wire_frame) > 1 and self.rng.random() < self.corrupt_rate:
            self.corrupted += 1
            return flip_one_bit(wire_frame, self.rng)
        return wire_frame


def flip_one_bit(wire_frame: bytes, rng: random.Random) -> bytes:
    """Flip one bit of one byte before the delimiter, never making a 0x00 (that would split the frame)."""
    data = bytearray(wire_frame)
    pos = rng.randrange(len(data) - 1)
    bit = rng.randrange(8)
    if data[pos] ^ (1 << bit) == 0:          # a byte with a single bit set: flip another bit instead
        bit = (bit + 1) % 8
    data[pos] ^= 1 << bit
    return bytes(data)


class FrameSplitter:
    """Cuts a byte stream into whole wire frames (each with its 0x00), so faults apply per frame."""

    def __init__(self, limit: int = 4096):
        self._buf = bytearray()
        self._limit = limit

    def feed(self, data: bytes) -> list[bytes]:
        self._buf += data
        out = []
        while True:
            end = self._buf.find(0)
            if end < 0:
                break
            out.append(bytes(self._buf[:end + 1]))
            del self._buf[:end + 1]
        if len(self._buf) > self._limit:     # garbage without delimiters: pass it on, the decoder counts it
            out.append(bytes(self._buf))
            self._buf.clear()
        return out

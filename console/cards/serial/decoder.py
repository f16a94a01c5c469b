"""Streaming frame decoder: bytes in any chunks -> good frames; every bad frame is counted, nothing raises."""

from __future__ import annotations

from dataclasses import dataclass

from console.cards.serial import cobs
from console.cards.serial.frames import CRC, HEADER, MAX_FRAME_BYTES, Frame, crc_ok


@dataclass
class DecoderCounts:
    """What the decoder threw away, by reason (all are "bad frames" for the error counter)."""

    good: int = 0
    cobs: int = 0            # not a valid COBS encoding
    crc: int = 0             # CRC mismatch (or too short to hold header and CRC)
    unknown_type: int = 0
    bad_length: int = 0      # known type, wrong payload length
    overlong: int = 0        # no delimiter within MAX_FRAME_BYTES

    @property
    def bad(self) -> int:
        return self.cobs + self.crc + self.unknown_type + self.bad_length + self.overlong


class StreamDecoder:
    """Splits a byte stream at 0x00, decodes and checks each frame.

    `sizes` maps each accepted frame type to its exact payload length; the
    caller may replace it (the card-cyclic length is known only after HELLO).
    """

    def __init__(self, sizes: dict[int, int]):
        self.sizes = dict(sizes)
        self.counts = DecoderCounts()
        self._buf = bytearray()
        self._discarding = False     # inside an overlong frame: skip to the next delimiter

    def feed(self, data: bytes) -> list[Frame]:
        """Consume bytes; return the good frames completed by them, in order."""
        frames: list[Frame] = []
        start = 0
        while True:
            end = data.find(0, start)
            if end < 0:
                self._take(data[start:])
                return frames
            self._take(data[start:end])
            frame = self._finish()
            if frame is not None:
                frames.append(frame)
            start = end + 1

    def _take(self, chunk: bytes) -> None:
        if self._discarding or not chunk:
            return
        self._buf += chunk
        if len(self._buf) > MAX_FRAME_BYTES:
            self.counts.overlong += 1
            self._buf.clear()
            self._discarding = True

    def _finish(self) -> Frame | None:
        raw = bytes(self._buf)
        self._buf.clear()
        if self._discarding:
            self._discarding = False
            return None
        if not raw:
            return None              # an empty frame is a flush, not an error
        try:
            body = cobs.decode(raw)
        except cobs.CobsError:
            self.counts.cobs += 1
            return None
        if not crc_ok(body):
            self.counts.crc += 1
            return None
        frame_type, seq, clock_us = HEADER.unpack_from(body)
        payload = body[HEADER.size:-CRC.size]
        expected = self.sizes.get(frame_type)
        if expected is None:
            self.counts.unknown_type += 1
            return None
        if len(payload) != expected:
            self.counts.bad_length += 1
            return None
        self.counts.good += 1
        return Frame(frame_type, seq, clock_us, payload)

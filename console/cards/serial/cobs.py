"""COBS (Consistent Overhead Byte Stuffing): a packet without 0x00 bytes, so 0x00 can delimit frames."""

from __future__ import annotations


class CobsError(ValueError):
    """The bytes between two delimiters are not a valid COBS encoding."""


def encode(data: bytes) -> bytes:
    """Encode `data` (any bytes) into bytes containing no 0x00; the caller appends the delimiter."""
    out = bytearray()
    block = bytearray()
    for byte in data:
        if byte == 0:
            out.append(len(block) + 1)
            out += block
            block.clear()
        else:
            block.append(byte)
            if len(block) == 254:       # a full block needs no implied zero after it
                out.append(255)
                out += block
                block.clear()
    out.append(len(block) + 1)
    out += block
    return bytes(out)


def decode(data: bytes) -> bytes:
    """Decode one COBS frame (without its delimiter); raise CobsError when it is malformed."""
    out = bytearray()
    i, n = 0, len(data)
    while i < n:
        code = data[i]
        if code == 0:
            raise CobsError("zero byte inside a frame")
        end = i + code
        if end > n:
            raise CobsError("block runs past the end of the frame")
        chunk = data[i + 1:end]
        if 0 in chunk:
            raise CobsError("zero byte inside a frame")
        out += chunk
        i = end
        if code < 255 and i < n:        # an implied zero, except after the last block
            out.append(0)
    return bytes(out)

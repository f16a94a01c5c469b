"""Unwrap an N-bit up/down encoder counter into an unbounded count (seed §3.4.1, any width)."""

from __future__ import annotations


class CounterUnwrapper:
    """The seed's absolute counting scheme for the 12-bit HCTL-2000, for any counter width.

    The seed read the counter every sample and took a change of more than 1000
    counts (of 4096) as a rollover. Here the threshold is half the range: the
    change between two samples is taken modulo 2**bits into [-2**(bits-1),
    2**(bits-1)). That is exact as long as the axis moves less than half the
    range in one period (lc30a at 24 in/min: 27 counts of 2048).
    """

    __slots__ = ("bits", "_mask", "_modulus", "_half", "_last_raw", "counts")

    def __init__(self, bits: int, initial_raw: int = 0):
        if not 2 <= bits <= 64:
            raise ValueError(f"counter width {bits} bits is outside 2..64")
        self.bits = bits
        self._modulus = 1 << bits
        self._mask = self._modulus - 1
        self._half = self._modulus >> 1
        self._last_raw = initial_raw & self._mask
        self.counts = 0

    def update(self, raw: int) -> int:
        """Take this sample's raw counter value; return the unwrapped count."""
        raw &= self._mask
        delta = (raw - self._last_raw) & self._mask
        if delta >= self._half:          # a negative change (or a rollover downward)
            delta -= self._modulus
        self._last_raw = raw
        self.counts += delta
        return self.counts

    def reset(self, raw: int, counts: int) -> None:
        """Homing: from now on this raw value means `counts`."""
        self._last_raw = raw & self._mask
        self.counts = int(counts)

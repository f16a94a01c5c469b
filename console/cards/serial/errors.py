"""Link error counter (CAN style): +8 per bad or missing frame, -1 per good one, latched fault at 128."""

from __future__ import annotations

BAD_WEIGHT = 8
LIMIT = 128


class ErrorCounter:
    """Rises on bad/missing frames, falls on good ones; once it reaches the limit it stays tripped."""

    def __init__(self, weight: int = BAD_WEIGHT, limit: int = LIMIT):
        self.weight = weight
        self.limit = limit
        self.value = 0
        self.tripped = False

    def bad(self, n: int = 1) -> None:
        if n > 0:
            self.value = min(self.limit, self.value + self.weight * n)
            self.tripped = self.tripped or self.value >= self.limit

    def good(self) -> None:
        if self.value > 0 and not self.tripped:
            self.value -= 1

    def reset(self) -> None:
        self.value = 0
        self.tripped = False

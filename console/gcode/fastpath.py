"""Fast path placeholder (filled in later): hands every line to the full interpreter."""

from __future__ import annotations


class FastPath:
    def __init__(self, interp, lines):
        self.interp = interp
        self.lines = lines

    def run_from(self, i: int) -> int:
        return i

"""Strict TOML section reader: every value read with bounds, every unread key an error (Klipper style)."""

from __future__ import annotations

import math

from typing import Any, Sequence

_MISSING = object()


class Section:
    """A view of one TOML table that records which keys were read.

    Problems are collected in the shared list rather than raised, so one load
    reports every bad key of the file at once.
    """

    def __init__(self, data: dict, dotted: str, problems: list[str], registry: list["Section"]):
        self._data = data
        self.dotted = dotted
        self._problems = problems
        self._read: set[str] = set()
        self._registry = registry
        registry.append(self)

    def _key(self, key: str) -> str:
        return f"{self.dotted}.{key}" if self.dotted else key

    def has(self, key: str) -> bool:
        return key in self._data

    def keys(self) -> list[str]:
        return list(self._data.keys())

    def problem(self, key: str, message: str) -> None:
        self._problems.append(f"{self._key(key)}: {message}")

    def _absent(self, key: str, default: Any) -> bool:
        """Mark the key read; True when it is absent (a required one is reported)."""
        self._read.add(key)
        if key in self._data:
            return False
        if default is _MISSING:
            self.problem(key, "missing (required)")
        return True

    def section(self, key: str, optional: bool = False) -> "Section | None":
        self._read.add(key)
        value = self._data.get(key, _MISSING)
        if value is _MISSING:
            if optional:
                return None
            self.problem(key, "missing table (required)")
            return Section({}, self._key(key), self._problems, self._registry)
        if not isinstance(value, dict):
            self.problem(key, f"expected a table, got {type(value).__name__}")
            return Section({}, self._key(key), self._problems, self._registry)
        return Section(value, self._key(key), self._problems, self._registry)

    def get_float(self, key: str, default: Any = _MISSING, *, minval: float | None = None,
                  maxval: float | None = None, above: float | None = None,
                  below: float | None = None) -> float:
        if self._absent(key, default):
            return None if default is _MISSING else default
        value = self._data[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.problem(key, f"expected a number, got {value!r}")
            return float(default) if isinstance(default, (int, float)) else 0.0
        value = float(value)
        if not math.isfinite(value):            # TOML allows nan and inf; no profile value may be either
            self.problem(key, f"expected a finite number, got {value}")
            return float(default) if isinstance(default, (int, float)) else 0.0
        for bad, text in (
            (minval is not None and value < minval, f">= {minval}"),
            (maxval is not None and value > maxval, f"<= {maxval}"),
            (above is not None and value <= above, f"> {above}"),
            (below is not None and value >= below, f"< {below}"),
        ):
            if bad:
                self.problem(key, f"{value} is out of range (expected {_range_text(minval, maxval, above, below)})")
                break
        return value

    def get_int(self, key: str, default: Any = _MISSING, *, minval: int | None = None,
                maxval: int | None = None) -> int:
        if self._absent(key, default):
            return None if default is _MISSING else default
        value = self._data[key]
        if isinstance(value, bool) or not isinstance(value, int):
            self.problem(key, f"expected an integer, got {value!r}")
            return int(default) if isinstance(default, int) else 0
        if (minval is not None and value < minval) or (maxval is not None and value > maxval):
            self.problem(key, f"{value} is out of range (expected {_range_text(minval, maxval, None, None)})")
        return value

    def get_str(self, key: str, default: Any = _MISSING, *, choices: Sequence[str] | None = None) -> str:
        if self._absent(key, default):
            return None if default is _MISSING else default
        value = self._data[key]
        if not isinstance(value, str):
            self.problem(key, f"expected a string, got {value!r}")
            return choices[0] if choices else ""
        if choices is not None and value not in choices:
            self.problem(key, f"{value!r} is not allowed (expected one of {', '.join(choices)})")
            return choices[0]
        return value

    def get_list(self, key: str, default: Any = _MISSING) -> list:
        if self._absent(key, default):
            return None if default is _MISSING else default
        value = self._data[key]
        if not isinstance(value, list):
            self.problem(key, f"expected a list, got {value!r}")
            return []
        return value

    def unread_problems(self) -> None:
        for key in self._data:
            if key not in self._read:
                self.problem(key, "unknown key (misspelt, or not used by this version)")


def _range_text(minval, maxval, above, below) -> str:
    low = f">= {minval}" if minval is not None else (f"> {above}" if above is not None else None)
    high = f"<= {maxval}" if maxval is not None else (f"< {below}" if below is not None else None)
    return " and ".join(t for t in (low, high) if t) or "any"


def check_unread(registry: list[Section]) -> None:
    for section in registry:
        section.unread_problems()

"""Constant expressions in [ ] (numbers, + - * / MOD **, comparisons, AND OR XOR, SQRT, SIN ...; no #)."""

from __future__ import annotations

import math
import re

from console.gcode.errors import BlockError

_NUMBER = re.compile(r"[0-9]+\.?[0-9]*|\.[0-9]+")
_FUNCS = ("ABS", "ACOS", "ASIN", "ATAN", "COS", "EXP", "FIX", "FUP", "LN", "ROUND", "SIN", "SQRT", "TAN",
          "EXISTS")
# binary operators by precedence level (LinuxCNC: power, multiplicative, additive, relational, logical)
_LEVELS = (("AND", "OR", "XOR"), ("EQ", "NE", "GT", "GE", "LT", "LE"), ("+", "-"), ("*", "/", "MOD"), ("**",))


def parse_expression(s: str, pos: int, cols: list[int]) -> tuple[float, int]:
    """Evaluate the bracketed expression starting at s[pos] == '['; return (value, position after ']')."""
    parser = _Parser(s, cols)
    value, end = parser.bracket(pos)
    if not math.isfinite(value):
        raise BlockError("E015", cols[pos], "expression result is not a finite number")
    return value, end


class _Parser:
    def __init__(self, s: str, cols: list[int]):
        self.s = s
        self.cols = cols
        self.depth = 0

    def col(self, pos: int) -> int:
        return self.cols[min(pos, len(self.cols) - 1)] if self.cols else 1

    def fail(self, pos: int, message: str):
        raise BlockError("E015", self.col(pos), message)

    def bracket(self, pos: int) -> tuple[float, int]:
        if pos >= len(self.s) or self.s[pos] != "[":
            self.fail(pos, "expected '[' to open an expression")
        self.depth += 1
        if self.depth > 50:
            self.fail(pos, "expression nested too deeply")
        value, pos = self.binary(pos + 1, 0)
        if pos >= len(self.s) or self.s[pos] != "]":
            self.fail(pos, "expression not closed with ']'")
        self.depth -= 1
        return value, pos + 1

    def binary(self, pos: int, level: int) -> tuple[float, int]:
        if level == len(_LEVELS):
            return self.unary(pos)
        left, pos = self.binary(pos, level + 1)
        while True:
            op = self._operator(pos, _LEVELS[level])
            if op is None:
                return left, pos
            right, after = self.binary(pos + len(op), level + 1)
            left = self.apply(op, left, right, pos)
            pos = after

    def _operator(self, pos: int, ops: tuple[str, ...]) -> str | None:
        for op in ops:                  # no operator of a level starts another of the same level
            if self.s.startswith(op, pos):
                if op == "*" and self.s.startswith("**", pos):
                    continue
                return op
        return None

    def apply(self, op: str, a: float, b: float, pos: int) -> float:
        try:
            if op == "+": return a + b
            if op == "-": return a - b
            if op == "*": return a * b
            if op == "/": return a / b
            if op == "MOD": return _mod(a, b) if b else self.fail(pos, "MOD by zero")
            if op == "**": return float(a ** b)
            if op in ("EQ", "NE", "GT", "GE", "LT", "LE"):
                return float({"EQ": a == b, "NE": a != b, "GT": a > b, "GE": a >= b, "LT": a < b,
                              "LE": a <= b}[op])
            if op == "AND": return float(bool(a) and bool(b))
            if op == "OR": return float(bool(a) or bool(b))
            return float(bool(a) != bool(b))
        except ZeroDivisionError:
            self.fail(pos, "division by zero in expression")
        except (OverflowError, ValueError, TypeError):
            self.fail(pos, f"{op} gives no real number here")

    def unary(self, pos: int) -> tuple[float, int]:
        s = self.s
        if pos >= len(s):
            self.fail(pos, "expression ends too early")
        ch = s[pos]
        if ch in "+-":
            value, pos = self.unary(pos + 1)
            return (-value if ch == "-" else value), pos
        if ch == "[":
            return self.bracket(pos)
        if ch == "#":
            raise BlockError("E014", self.col(pos), "# parameters are not supported")
        m = _NUMBER.match(s, pos)
        if m:
            return float(m.group()), m.end()
        for name in _FUNCS:
            if s.startswith(name, pos):
                return self.function(name, pos)
        self.fail(pos, f"unexpected '{ch}' in expression")

    def function(self, name: str, pos: int) -> tuple[float, int]:
        if name == "EXISTS":
            raise BlockError("E014", self.col(pos), "EXISTS[] needs # parameters, which are not supported")
        arg, after = self.bracket(pos + len(name))
        if name == "ATAN":
            if after >= len(self.s) or self.s[after] != "/":
                self.fail(after, "ATAN needs two arguments: ATAN[y]/[x]")
            x, after = self.bracket(after + 1)
            return math.degrees(math.atan2(arg, x)), after
        try:
            return _call(name, arg), after
        except (ValueError, OverflowError):
            self.fail(pos, f"{name}[{arg:g}] has no real value")


def _call(name: str, x: float) -> float:
    if name == "ABS": return abs(x)
    if name == "ACOS": return math.degrees(math.acos(x))
    if name == "ASIN": return math.degrees(math.asin(x))
    if name == "COS": return math.cos(math.radians(x))
    if name == "SIN": return math.sin(math.radians(x))
    if name == "TAN": return math.tan(math.radians(x))
    if name == "EXP": return math.exp(x)
    if name == "LN":
        if x <= 0:
            raise ValueError
        return math.log(x)
    if name == "SQRT": return math.sqrt(x)
    if name == "FIX": return float(math.floor(x))
    if name == "FUP": return float(math.ceil(x))
    return float(math.copysign(math.floor(abs(x) + 0.5), x))     # LinuxCNC: half away from zero


def _mod(a: float, b: float) -> float:
    """LinuxCNC's MOD: fmod, made non-negative."""
    result = math.fmod(a, b)
    return result + abs(b) if result < 0.0 else result

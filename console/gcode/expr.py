"""Expressions in [ ] and real values: numbers, # parameters, + - * / MOD **, comparisons, AND OR XOR, SQRT, SIN ..."""

from __future__ import annotations

import math
import re

from console.gcode.errors import BlockError

_NUMBER = re.compile(r"[0-9]+\.?[0-9]*|\.[0-9]+")
_FUNCS = ("ABS", "ACOS", "ASIN", "ATAN", "COS", "EXP", "FIX", "FUP", "LN", "ROUND", "SIN", "SQRT", "TAN",
          "EXISTS")
# binary operators by precedence level (LinuxCNC: power, multiplicative, additive, relational, logical)
_LEVELS = (("AND", "OR", "XOR"), ("EQ", "NE", "GT", "GE", "LT", "LE"), ("+", "-"), ("*", "/", "MOD"), ("**",))
_PRECEDENCE = {op: level for level, ops in enumerate(_LEVELS) for op in ops}
_OPERATOR = re.compile(r"\*\*|" + "|".join(re.escape(op) for op in _PRECEDENCE if op != "**"))
NAME = re.compile(r"[!-=?-~]+")     # LinuxCNC: any printable ASCII but '>' (spaces were dropped by the lexer)


def parse_expression(s: str, pos: int, cols: list[int], params=None) -> tuple[float, int]:
    """Evaluate the bracketed expression starting at s[pos] == '['; return (value, position after ']')."""
    parser = _Parser(s, cols, params)
    value, end = parser.bracket(pos)
    return parser.finite(value, pos), end


def read_real_value(s: str, pos: int, cols: list[int], params=None) -> tuple[float, int]:
    """A word's value as LinuxCNC reads it: number, [expression], #parameter, FUNC[..], each with a sign."""
    parser = _Parser(s, cols, params)
    value, end = parser.unary(pos)
    return parser.finite(value, pos), end


def read_parameter_ref(s: str, pos: int, cols: list[int], params) -> tuple[object, int]:
    """The parameter named at s[pos] == '#': (index or lower-case name, position after it)."""
    return _Parser(s, cols, params).param_ref(pos)


class _Parser:
    def __init__(self, s: str, cols: list[int], params=None):
        self.s = s
        self.cols = cols
        self.params = params
        self.depth = 0

    def finite(self, value: float, pos: int) -> float:
        if not math.isfinite(value):
            self.fail(pos, "expression result is not a finite number")
        return value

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
        value, pos = self.binary(pos + 1)
        if pos >= len(self.s) or self.s[pos] != "]":
            self.fail(pos, "expression not closed with ']'")
        self.depth -= 1
        return value, pos + 1

    def binary(self, pos: int, min_prec: int = 0) -> tuple[float, int]:
        """Precedence climbing: one regex match per operator, all operators left-associative (as LinuxCNC)."""
        left, pos = self.unary(pos)
        while True:
            m = _OPERATOR.match(self.s, pos)
            if m is None:
                return left, pos
            op = m.group()
            prec = _PRECEDENCE[op]
            if prec < min_prec:
                return left, pos
            right, after = self.binary(m.end(), prec + 1)
            left = self.apply(op, left, right, pos)
            pos = after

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
        sign = 1.0
        while pos < len(s) and s[pos] in "+-":       # a loop, not recursion: "------1" must not overflow
            sign = -sign if s[pos] == "-" else sign
            pos += 1
        value, end = self.primary(pos)
        return sign * value, end

    def primary(self, pos: int) -> tuple[float, int]:
        s = self.s
        if pos >= len(s):
            self.fail(pos, "expression ends too early")
        ch = s[pos]
        if ch == "[":
            return self.bracket(pos)
        if ch == "#":
            ref, end = self.param_ref(pos)
            return self.params.read(ref, self.col(pos)), end
        m = _NUMBER.match(s, pos)
        if m:
            return float(m.group()), m.end()
        for name in _FUNCS:
            if s.startswith(name, pos):
                return self.function(name, pos)
        self.fail(pos, f"unexpected '{ch}' in expression")

    def param_ref(self, pos: int) -> tuple[object, int]:
        """After '#': a name in < >, or a number, expression or parameter giving the index (##1 is indirect)."""
        if self.params is None:
            raise BlockError("E014", self.col(pos), "# parameters are not available here")
        self.depth += 1
        if self.depth > 50:
            self.fail(pos, "parameters nested too deeply")
        s = self.s
        if s.startswith("<", pos + 1):
            close = s.find(">", pos + 2)
            if close < 0:
                raise BlockError("E014", self.col(pos), "parameter name opened with '<' is not closed with '>'")
            name = s[pos + 2:close].lower()
            if NAME.fullmatch(name) is None:
                raise BlockError("E014", self.col(pos), f"#<{name}> is not a parameter name "
                                                        "(printable characters but '>')")
            self.depth -= 1
            return name, close + 1
        if pos + 1 >= len(s):
            raise BlockError("E014", self.col(pos), "# needs a parameter number or <name> after it")
        value, end = self.unary(pos + 1)
        self.depth -= 1
        return self.params.index(value, self.col(pos)), end

    def function(self, name: str, pos: int) -> tuple[float, int]:
        if name == "EXISTS":
            return self.exists(pos)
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


    def exists(self, pos: int) -> tuple[float, int]:
        start = pos + len("EXISTS")
        if self.params is None:
            raise BlockError("E014", self.col(pos), "# parameters are not available here")
        if not self.s.startswith("[#<", start):
            self.fail(start, "EXISTS needs a named parameter: EXISTS[#<name>]")
        name, after = self.param_ref(start + 1)
        if after >= len(self.s) or self.s[after] != "]":
            self.fail(after, "EXISTS[#<name>] not closed with ']'")
        return float(self.params.exists(name)), after + 1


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

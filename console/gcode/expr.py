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
    fn, end = _compiled("[", s, pos, cols)
    return _finite(fn(params, cols), cols, pos), end


def read_real_value(s: str, pos: int, cols: list[int], params=None) -> tuple[float, int]:
    """A word's value as LinuxCNC reads it: number, [expression], #parameter, FUNC[..], each with a sign."""
    fn, end = _compiled("v", s, pos, cols)
    return _finite(fn(params, cols), cols, pos), end


def read_parameter_ref(s: str, pos: int, cols: list[int], params) -> tuple[object, int]:
    """The parameter named at s[pos] == '#': (index or lower-case name, position after it)."""
    fn, end = _compiled("#", s, pos, cols)
    return fn(params, cols), end


# Each expression is compiled once into closures f(params, cols) and kept by (kind, text, position): loops
# and subroutines evaluate the same text many times. cols only serve error messages, so they are an argument.
_CACHE: dict[tuple[str, str, int], tuple] = {}
_CACHE_MAX = 20000


def _compiled(kind: str, s: str, pos: int, cols: list[int]) -> tuple:
    key = (kind, s, pos)
    hit = _CACHE.get(key)
    if hit is None:
        c = _Compiler(s, cols)
        hit = c.bracket(pos) if kind == "[" else c.unary(pos) if kind == "v" else c.param_ref(pos)
        if len(_CACHE) >= _CACHE_MAX:
            _CACHE.clear()
        _CACHE[key] = hit
    return hit


def _col(cols: list[int], pos: int) -> int:
    return cols[min(pos, len(cols) - 1)] if cols else 1


def _finite(value: float, cols: list[int], pos: int) -> float:
    if not math.isfinite(value):
        raise BlockError("E015", _col(cols, pos), "expression result is not a finite number")
    return value


def _no_params(cols: list[int], pos: int):
    raise BlockError("E014", _col(cols, pos), "# parameters are not available here")


_OPS = {
    "+": lambda a, b: a + b, "-": lambda a, b: a - b, "*": lambda a, b: a * b, "/": lambda a, b: a / b,
    "MOD": lambda a, b: _mod(a, b), "**": lambda a, b: float(a ** b),
    "EQ": lambda a, b: float(a == b), "NE": lambda a, b: float(a != b), "GT": lambda a, b: float(a > b),
    "GE": lambda a, b: float(a >= b), "LT": lambda a, b: float(a < b), "LE": lambda a, b: float(a <= b),
    "AND": lambda a, b: float(bool(a) and bool(b)), "OR": lambda a, b: float(bool(a) or bool(b)),
    "XOR": lambda a, b: float(bool(a) != bool(b)),
}


class _Compiler:
    """Reads the text once; every method returns (closure, position after what it read)."""

    def __init__(self, s: str, cols: list[int]):
        self.s = s
        self.cols = cols
        self.depth = 0

    def fail(self, pos: int, message: str):
        raise BlockError("E015", _col(self.cols, pos), message)

    def deeper(self, pos: int) -> None:
        self.depth += 1
        if self.depth > 50:
            self.fail(pos, "expression nested too deeply")

    def bracket(self, pos: int):
        if pos >= len(self.s) or self.s[pos] != "[":
            self.fail(pos, "expected '[' to open an expression")
        self.deeper(pos)
        fn, pos = self.binary(pos + 1)
        if pos >= len(self.s) or self.s[pos] != "]":
            self.fail(pos, "expression not closed with ']'")
        self.depth -= 1
        return fn, pos + 1

    def binary(self, pos: int, min_prec: int = 0):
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
            left = _apply(op, left, right, pos)
            pos = after

    def unary(self, pos: int):
        s = self.s
        negative = False
        while pos < len(s) and s[pos] in "+-":       # a loop, not recursion: "------1" must not overflow
            negative = negative != (s[pos] == "-")
            pos += 1
        fn, end = self.primary(pos)
        if negative:
            return (lambda p, c: -fn(p, c)), end
        return fn, end

    def primary(self, pos: int):
        s = self.s
        if pos >= len(s):
            self.fail(pos, "expression ends too early")
        ch = s[pos]
        if ch == "[":
            return self.bracket(pos)
        if ch == "#":
            ref, end = self.param_ref(pos)
            return (lambda p, c: p.read(ref(p, c), _col(c, pos)) if p is not None else _no_params(c, pos)), end
        m = _NUMBER.match(s, pos)
        if m:
            value = float(m.group())
            return (lambda p, c: value), m.end()
        for name in _FUNCS:
            if s.startswith(name, pos):
                return self.function(name, pos)
        self.fail(pos, f"unexpected '{ch}' in expression")

    def param_ref(self, pos: int):
        """After '#': a name in < >, or a number, expression or parameter giving the index (##1 is indirect)."""
        self.deeper(pos)
        s = self.s
        if s.startswith("<", pos + 1):
            close = s.find(">", pos + 2)
            if close < 0:
                raise BlockError("E014", _col(self.cols, pos), "parameter name opened with '<' is not closed "
                                                               "with '>'")
            name = s[pos + 2:close].lower()
            if NAME.fullmatch(name) is None:
                raise BlockError("E014", _col(self.cols, pos), f"#<{name}> is not a parameter name "
                                                               "(printable characters but '>')")
            self.depth -= 1
            return (lambda p, c: name if p is not None else _no_params(c, pos)), close + 1
        if pos + 1 >= len(s):
            raise BlockError("E014", _col(self.cols, pos), "# needs a parameter number or <name> after it")
        value, end = self.unary(pos + 1)
        self.depth -= 1
        return (lambda p, c: p.index(value(p, c), _col(c, pos)) if p is not None else _no_params(c, pos)), end

    def function(self, name: str, pos: int):
        if name == "EXISTS":
            return self.exists(pos)
        arg, after = self.bracket(pos + len(name))
        if name == "ATAN":
            if after >= len(self.s) or self.s[after] != "/":
                self.fail(after, "ATAN needs two arguments: ATAN[y]/[x]")
            x, after = self.bracket(after + 1)
            return (lambda p, c: math.degrees(math.atan2(arg(p, c), x(p, c)))), after

        def call(p, c):
            a = arg(p, c)
            try:
                return _call(name, a)
            except (ValueError, OverflowError):
                raise BlockError("E015", _col(c, pos), f"{name}[{a:g}] has no real value") from None

        return call, after

    def exists(self, pos: int):
        start = pos + len("EXISTS")
        if not self.s.startswith("[#<", start):
            self.fail(start, "EXISTS needs a named parameter: EXISTS[#<name>]")
        ref, after = self.param_ref(start + 1)
        if after >= len(self.s) or self.s[after] != "]":
            self.fail(after, "EXISTS[#<name>] not closed with ']'")
        return (lambda p, c: float(p.exists(ref(p, c)))), after + 1


def _apply(op: str, left, right, pos: int):
    fn = _OPS[op]

    def apply(p, c):
        a, b = left(p, c), right(p, c)
        try:
            return fn(a, b)
        except ZeroDivisionError:
            raise BlockError("E015", _col(c, pos), "MOD by zero" if op == "MOD" else
                             "division by zero in expression") from None
        except (OverflowError, ValueError, TypeError):
            raise BlockError("E015", _col(c, pos), f"{op} gives no real number here") from None

    return apply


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
    if b == 0.0:
        raise ZeroDivisionError
    result = math.fmod(a, b)
    return result + abs(b) if result < 0.0 else result

"""Line lexer: comments, block delete, tape markers, spaces; then words (letter, value, column) per dialect."""

from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass

from console.gcode.errors import BlockError
from console.gcode.expr import read_parameter_ref, read_real_value

# ngc: explicit decimals; rs274d: optional sign, digits with the decimal point implied (or explicit)
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)")
LETTERS = frozenset("GMFSTNPQRLXYZIJKHD@^ABC")      # @ ^: polar distance and angle; A B C: rotary.py
OTHER_AXES = frozenset("UVW")
LENGTH_LETTERS = frozenset("XYZIJKRQ@")


@dataclass(frozen=True)
class Word:
    letter: str
    value: float
    col: int      # 1-based column in the source line


@dataclass
class Line:
    """What the lexer found on one source line."""

    words: list[Word]
    block_delete: bool = False
    tape_marker: bool = False


@functools.lru_cache(maxsize=4096)       # loops and calls lex the same lines again
def clean(raw: str) -> tuple[str, list[int], bool, bool]:
    """Drop comments and spaces, upper-case: (compact text, source column of each char, block delete, %)."""
    chars: list[str] = []
    cols: list[int] = []
    block_delete = False
    i, n = 0, len(raw)
    while i < n and raw[i] in " \t\r":
        i += 1
    if i < n and raw[i] == "%":
        return "", [], False, True
    if i < n and raw[i] == "/":
        block_delete = True
        i += 1
    while i < n:
        ch = raw[i]
        if ch == "(":
            close = raw.find(")", i + 1)
            if close < 0:
                raise BlockError("E004", i + 1, "comment opened with '(' is not closed on this line")
            inner = raw.find("(", i + 1, close)
            if inner >= 0:
                raise BlockError("E005", inner + 1, "'(' inside a comment: comments cannot be nested")
            i = close + 1
            continue
        if ch == ";":
            break
        if ch not in " \t\r":
            chars.append(ch)
            cols.append(i + 1)
        i += 1
    return "".join(chars).upper(), cols, block_delete, False


def lex_line(raw: str, dialect: str, implied_decimals: int, feed_implied_decimals: int, params=None) -> Line:
    """Split one source line into words; raise BlockError at the first thing that is not a word.

    With `params` (console.gcode.params.Params), # values are read and `#n=value` settings are queued on it.
    """
    text, cols, block_delete, tape = clean(raw)
    if tape:
        return Line([], tape_marker=True)
    words: list[Word] = []
    pos, n = 0, len(text)
    while pos < n:
        letter = text[pos]
        col = cols[pos]
        if letter == "#" and params is not None:
            pos = _assignment(text, pos, cols, params)
            continue
        _check_letter(letter, col, pos, words)
        value, pos = _value(text, pos + 1, cols, letter, dialect, implied_decimals, feed_implied_decimals, params)
        words.append(Word(letter, value, col))
    return Line(words, block_delete=block_delete)


def _check_letter(letter: str, col: int, pos: int, words: list[Word]) -> None:
    if letter in LETTERS:
        if letter == "N" and words:
            raise BlockError("E034", col, "N (line number) word must come first in the block")
        return
    if letter == "O":
        if not words or (len(words) == 1 and words[0].letter == "N"):   # only MDI hands such a line here
            raise BlockError("E013", col, "O-word lines (sub, call, if, while ...) run in a program file, not in MDI")
        raise BlockError("E013", col, "an O-word must begin its line (O100 sub, O100 call ...), alone "
                                      "with its expressions")
    if letter == "#":
        raise BlockError("E014", col, "# parameters are not supported")
    if letter in OTHER_AXES:
        raise BlockError("E012", col, f"{letter} axis words are not supported: this machine has X, Y and Z only")
    if letter.isalpha() and letter.isascii():
        raise BlockError("E012", col, f"{letter} words are not supported by this controller")
    shown = letter if letter.isprintable() else f"\\x{ord(letter):02x}" if ord(letter) < 256 else repr(letter)
    raise BlockError("E001", col, f"unexpected character '{shown}' where a word letter (G, X, F ...) belongs")


def _assignment(text: str, pos: int, cols: list[int], params) -> int:
    """`#ref=value`: queued on params (it takes effect after the line); returns the position after the value."""
    ref, after = read_parameter_ref(text, pos, cols, params)
    if after >= len(text) or text[after] != "=":
        col = cols[min(after, len(cols) - 1)]
        raise BlockError("E014", col, "a parameter outside a word is a setting: #1=value")
    if after + 1 >= len(text):
        raise BlockError("E014", cols[after], "nothing after '=' in a parameter setting")
    value, end = read_real_value(text, after + 1, cols, params)
    params.assign(ref, value, cols[pos])
    return end


def _value(text: str, pos: int, cols: list[int], letter: str, dialect: str, implied: int,
           feed_implied: int, params=None) -> tuple[float, int]:
    col = cols[pos] if pos < len(cols) else (cols[-1] + 1 if cols else 1)
    if pos >= len(text):
        raise BlockError("E002", col, f"{letter} has no number after it")
    start = pos
    if text[pos] not in _PLAIN_START and _computed(text, pos):
        return read_real_value(text, pos, cols, params)
    m = _NUMBER.match(text, start)
    if m is None:
        raise BlockError("E002", col, f"{letter} has no number after it")
    digits = m.group()
    after = m.end()
    if after < len(text) and (text[after] == "." or text[after] in "+-" and after + 1 < len(text)
                              and (text[after + 1].isdigit() or text[after + 1] == ".")):
        junk = re.match(r"[0-9.+-]*", text[start:start + 40]).group()
        raise BlockError("E003", col, f"{letter}{junk} is not a number: one sign at most, then digits with "
                                      "at most one decimal point")
    value = float(digits)
    if dialect == "rs274d" and "." not in digits:
        if letter in LENGTH_LETTERS:
            value = value / 10 ** implied
        elif letter == "F":
            value = value / 10 ** feed_implied
    if not math.isfinite(value):
        raise BlockError("E026", col, f"{letter}{digits[:20]} is too large")
    return value, m.end()


def _computed(text: str, pos: int) -> bool:
    """A value that is an expression, a parameter or a function (each maybe signed), not a plain number."""
    while pos < len(text) and text[pos] in "+-":
        pos += 1
    if pos >= len(text):
        return False
    ch = text[pos]
    return ch in "[#" or (ch.isalpha() and _FUNCTION.match(text, pos) is not None)


_PLAIN_START = frozenset("0123456789.")     # a value starting so is a plain number (the common case, no call)
_FUNCTION = re.compile(r"(?:ABS|ACOS|ASIN|ATAN|COS|EXP|FIX|FUP|LN|ROUND|SIN|SQRT|TAN|EXISTS)\[")

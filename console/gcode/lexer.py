"""Line lexer: comments, block delete, tape markers, spaces; then words (letter, value, column) per dialect."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from console.gcode.errors import BlockError
from console.gcode.expr import parse_expression

# ngc: explicit decimals; rs274d: optional sign, digits with the decimal point implied (or explicit)
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)")
LETTERS = frozenset("GMFSTNPQRLXYZIJK")
OTHER_AXES = frozenset("ABCUVW")
LENGTH_LETTERS = frozenset("XYZIJKRQ")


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


def lex_line(raw: str, dialect: str, implied_decimals: int, feed_implied_decimals: int) -> Line:
    """Split one source line into words; raise BlockError at the first thing that is not a word."""
    text, cols, block_delete, tape = clean(raw)
    if tape:
        return Line([], tape_marker=True)
    words: list[Word] = []
    pos, n = 0, len(text)
    while pos < n:
        letter = text[pos]
        col = cols[pos]
        _check_letter(letter, col, pos, words)
        value, pos = _value(text, pos + 1, cols, letter, dialect, implied_decimals, feed_implied_decimals)
        words.append(Word(letter, value, col))
    return Line(words, block_delete=block_delete)


def _check_letter(letter: str, col: int, pos: int, words: list[Word]) -> None:
    if letter in LETTERS:
        if letter == "N" and words:
            raise BlockError("E034", col, "N (line number) word must come first in the block")
        return
    if letter == "O":
        raise BlockError("E013", col, "O-words (subroutines, loops, conditions) are not supported")
    if letter == "#":
        raise BlockError("E014", col, "# parameters are not supported")
    if letter in "@^":
        raise BlockError("E012", col, f"polar coordinates ({letter}) are not supported")
    if letter in OTHER_AXES:
        raise BlockError("E012", col, f"{letter} axis words are not supported: this machine has X, Y and Z only")
    if letter.isalpha() and letter.isascii():
        raise BlockError("E012", col, f"{letter} words are not supported by this controller")
    shown = letter if letter.isprintable() else f"\\x{ord(letter):02x}" if ord(letter) < 256 else repr(letter)
    raise BlockError("E001", col, f"unexpected character '{shown}' where a word letter (G, X, F ...) belongs")


def _value(text: str, pos: int, cols: list[int], letter: str, dialect: str, implied: int,
           feed_implied: int) -> tuple[float, int]:
    col = cols[pos] if pos < len(cols) else (cols[-1] + 1 if cols else 1)
    if pos >= len(text):
        raise BlockError("E002", col, f"{letter} has no number after it")
    sign = 1.0
    start = pos
    if text[pos] in "+-" and pos + 1 < len(text) and text[pos + 1] == "[":
        sign = -1.0 if text[pos] == "-" else 1.0
        pos += 1
    if text[pos] == "[":
        value, end = parse_expression(text, pos, cols)
        return sign * value, end
    if text[pos] == "#":
        raise BlockError("E014", col, "# parameters are not supported")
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

"""Vectorised lexer for plain lines: the whole file's bytes at once with numpy, one value column per word.

A plain line holds only the words N G X Y Z I J K R F (each at most once, N first), spaces anywhere, and
numbers of the form [+-]digits[.digits] with at most 15 digits. Its values are exactly what float() gives
for the same text: mantissa and decimal exponent are integers below 2**53, so mantissa / 10**d is the
correctly rounded decimal, as float() is. Every other line is marked for the full interpreter.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

LETTERS = "NGXYZIJKRF"
MAX_DIGITS = 15
WINDOW = MAX_DIGITS + 2      # sign, digits and a decimal point

_CLASS = np.zeros(256, dtype=np.int8)      # 0 bad, 1 space, 2 digit, 3 dot, 4 sign, 5 letter, 6 newline
_CLASS[[ord(" "), ord("\t"), ord("\r")]] = 1
_CLASS[ord("0"):ord("9") + 1] = 2
_CLASS[ord(".")] = 3
_CLASS[[ord("+"), ord("-")]] = 4
_CLASS[ord("\n")] = 6
_COLUMN = np.full(256, -1, dtype=np.int8)   # byte -> word column (upper and lower case)
for _k, _ch in enumerate(LETTERS):
    _CLASS[ord(_ch)] = _CLASS[ord(_ch.lower())] = 5
    _COLUMN[ord(_ch)] = _COLUMN[ord(_ch.lower())] = _k


@dataclass
class Columns:
    plain: np.ndarray               # (lines,) bool
    values: dict[str, np.ndarray]   # letter -> (lines,) float64, NaN where the word is absent


def lex_columns(data: bytes, n_lines: int) -> Columns:
    """Per-line word values for the plain lines of `data` (lines split on \\n, n_lines of them)."""
    raw = np.frombuffer(data, dtype=np.uint8)
    cls = _CLASS[raw]
    plain = np.ones(n_lines + 1, dtype=bool)
    bad = np.flatnonzero(cls == 0)
    if len(bad):
        plain[np.searchsorted(np.flatnonzero(cls == 6), bad)] = False
    keep = cls != 1                                 # spaces mean nothing in G-code (as LinuxCNC reads it)
    c_cls, c_raw = cls[keep], raw[keep]
    n = len(c_cls)
    newlines = np.flatnonzero(c_cls == 6)
    line_starts = np.concatenate(([0], newlines + 1))[: n_lines + 1]
    # a line must begin with a word letter (or be empty); anything else is for the interpreter
    first = c_cls[np.minimum(line_starts, n - 1)] if n else np.zeros(0, dtype=np.int8)
    plain[: len(first)] &= (first == 5) | (first == 6) | (line_starts >= n)
    is_letter = c_cls == 5
    starts = np.flatnonzero(is_letter)
    cs_newline = np.cumsum(c_cls == 6, dtype=np.int32)
    tok_line = cs_newline[starts] if n else np.zeros(0, dtype=np.int32)
    line_end = np.append(newlines, n)
    # a word ends at the next letter or at the end of its line, whichever comes first
    ends = np.minimum(np.append(starts[1:], n), line_end[tok_line])
    a = starts + 1
    values, ok = _numbers(c_raw, a, ends)
    tok_col = _COLUMN[c_raw[starts]].astype(np.int64)
    tok_line = tok_line.astype(np.int64)
    plain[tok_line[~ok]] = False
    # duplicates, and N anywhere but first, are for the interpreter to report
    key = tok_line * 16 + tok_col
    counts = np.bincount(key, minlength=(n_lines + 1) * 16)
    plain[np.flatnonzero(counts > 1) // 16] = False
    first_of_line = np.ones(len(starts), dtype=bool)
    first_of_line[1:] = tok_line[1:] != tok_line[:-1]
    plain[tok_line[(tok_col == 0) & ~first_of_line]] = False
    return Columns(plain[:n_lines], _scatter(values, tok_line, tok_col, ok, n_lines))


_POW10 = 10.0 ** np.arange(MAX_DIGITS + 2)
_DIGIT = np.zeros(256)
_DIGIT[48:58] = np.arange(10.0)


def _numbers(c_raw, a, ends) -> tuple[np.ndarray, np.ndarray]:
    """Each word's number from a fixed window of its characters: (values, well-formed mask).

    value = mantissa / 10**decimals, both exact integers (at most 15 digits), so it equals float(text).
    """
    length = ends - a
    width = max(1, min(WINDOW, int(length.max()))) if len(a) else 1
    cols = np.arange(width)
    idx = np.minimum(a[:, None] + cols, len(c_raw) - 1) if len(c_raw) else np.zeros((0, width), dtype=np.int64)
    window = c_raw[idx]
    valid = cols < length[:, None]
    kind = np.where(valid, _CLASS[window], 0)
    digit = kind == 2
    dot = kind == 3
    n_digits = digit.sum(axis=1)
    has_sign = kind[:, 0] == 4
    ok = ((length <= WINDOW) & (n_digits >= 1) & (n_digits <= MAX_DIGITS) & (dot.sum(axis=1) <= 1)
          & ((kind == 4).sum(axis=1) == has_sign))
    after = np.cumsum(digit[:, ::-1], axis=1)[:, ::-1] - digit        # digits to the right of each one
    terms = np.where(digit, _DIGIT[window] * _POW10[np.minimum(after, MAX_DIGITS + 1)], 0.0)
    mantissa = terms.sum(axis=1)
    decimals = (digit & (np.cumsum(dot, axis=1) > 0)).sum(axis=1)
    value = mantissa / _POW10[np.minimum(decimals, MAX_DIGITS + 1)]
    negative = has_sign & (window[:, 0] == ord("-"))
    return np.where(negative, -value, value), ok


def _scatter(values, tok_line, tok_col, ok, n_lines) -> dict[str, np.ndarray]:
    out = {}
    for k, letter in enumerate(LETTERS):
        column = np.full(n_lines + 1, np.nan)
        sel = ok & (tok_col == k)
        column[tok_line[sel]] = values[sel]
        out[letter] = column[:n_lines]
    return out

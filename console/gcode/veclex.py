"""Vectorised lexer for plain lines: the whole file's bytes at once with numpy, one value column per word.

A plain line holds only the words N G X Y Z I J K R F (each at most once, N first), each letter directly
followed by its number ([+-]digits[.digits]), spaces between words. Character classes, word starts and
the runs of number characters are whole-array operations; the numbers are then read in one C call
(bytes.translate, then numpy's text parser, which rounds exactly as float() does: the tests compare
both), run by run only when some run is not a number. Every other line is marked for the full interpreter.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

LETTERS = "NGXYZIJKRF"

# byte classes: 0 other, 1 space, 2 digit, 3 dot, 4 sign, 5 word letter, 6 newline
_CLASS = np.zeros(256, dtype=np.int8)
_CLASS[[ord(" "), ord("\t"), ord("\r")]] = 1
_CLASS[ord("0"):ord("9") + 1] = 2
_CLASS[ord(".")] = 3
_CLASS[[ord("+"), ord("-")]] = 4
_CLASS[ord("\n")] = 6
_COLUMN = np.full(256, -1, dtype=np.int8)   # byte -> word column (upper and lower case)
for _k, _ch in enumerate(LETTERS):
    _CLASS[ord(_ch)] = _CLASS[ord(_ch.lower())] = 5
    _COLUMN[ord(_ch)] = _COLUMN[ord(_ch.lower())] = _k
_IS_NUMBER = np.zeros(256, dtype=bool)
_IS_NUMBER[[ord(c) for c in "0123456789.+-"]] = True
_ONLY_NUMBERS = bytes(b if _IS_NUMBER[b] else 32 for b in range(256))    # translate table: rest -> space


@dataclass
class Columns:
    plain: np.ndarray               # (lines,) bool
    values: dict[str, np.ndarray]   # letter -> (lines,) float64, NaN where the word is absent
    newlines: np.ndarray            # byte offset of each \n (line k ends at newlines[k])

    def lines_text(self, data: bytes, which: np.ndarray) -> bytes:
        """The lines `which` (indices) of data, each ending in \n."""
        ends = np.r_[self.newlines, len(data)]
        starts = np.r_[0, self.newlines + 1]
        return b"\n".join(data[starts[k]:ends[k]] for k in which.tolist()) + b"\n"


def lex_columns(data: bytes, n_lines: int) -> Columns:
    """Per-line word values for the plain lines of `data` (lines split on \\n, n_lines of them)."""
    raw = np.frombuffer(data, dtype=np.uint8)
    n = len(raw)
    cls = _CLASS[raw]
    is_newline = cls == 6
    newlines = np.flatnonzero(is_newline)
    line_of = np.cumsum(is_newline, dtype=np.int32 if n < 2**31 else np.int64)   # the line of each byte but \n
    plain = np.ones(n_lines + 1, dtype=bool)
    plain[line_of[cls == 0]] = False
    starts = np.flatnonzero(cls == 5)
    tok_line = line_of[starts]
    is_num = _IS_NUMBER[raw]
    run_starts = np.flatnonzero(is_num & ~np.concatenate(([False], is_num[:-1])))
    # a run of number characters that does not follow a letter ("X 1", "1 G1") is for the interpreter
    stray = run_starts[(run_starts == 0) | (cls[np.maximum(run_starts - 1, 0)] != 5)]
    plain[line_of[stray]] = False
    a = starts + 1
    has_run = is_num[np.minimum(a, n - 1)] & (a < n) if n else np.zeros(0, dtype=bool)
    plain[tok_line[~has_run]] = False                # a letter with no number right after it
    tok_col = _COLUMN[raw[starts]].astype(np.int64)
    _check_words(plain, tok_line, tok_col, n_lines)
    good = np.flatnonzero(has_run)
    run_of = np.searchsorted(run_starts, a[good]) if len(stray) else np.arange(len(good))
    numbers = data.translate(_ONLY_NUMBERS)
    values, parsed = _parse_all(numbers, len(run_starts), run_of)
    plain[tok_line[good[~parsed]]] = False
    keep = good[parsed]
    return Columns(plain[:n_lines], _scatter(values[parsed], tok_line[keep], tok_col[keep], n_lines), newlines)


def _check_words(plain, tok_line, tok_col, n_lines) -> None:
    """Duplicate words, and N anywhere but first, are for the interpreter to report."""
    if not len(tok_line):
        return
    first_of_line = np.ones(len(tok_line), dtype=bool)
    first_of_line[1:] = tok_line[1:] != tok_line[:-1]
    plain[tok_line[(tok_col == 0) & ~first_of_line]] = False
    # a letter twice on a line: the sum of the letters' bits differs from their OR
    bits = np.left_shift(1, tok_col)
    heads = np.flatnonzero(first_of_line)
    twice = np.add.reduceat(bits, heads) != np.bitwise_or.reduceat(bits, heads)
    plain[tok_line[heads[twice]]] = False


def _parse_all(numbers: bytes, n_runs: int, run_of: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """All runs in one numpy text parse when every run is a good number; else run by run."""
    if n_runs:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("error")
                every = np.fromstring(numbers, dtype=np.float64, sep=" ")
            if len(every) == n_runs:
                return every[run_of], np.ones(len(run_of), dtype=bool)
        except (ValueError, DeprecationWarning):
            pass
    return _parse(numbers.split(), run_of)


def _parse(runs: list[bytes], run_of: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(values, parsed mask) of the selected runs; malformed ones ("1.2.3", "-") are not parsed."""
    if not len(run_of):
        return np.zeros(0), np.zeros(0, dtype=bool)
    texts = np.array(runs, dtype=np.bytes_)[run_of]
    try:
        return texts.astype(np.float64), np.ones(len(texts), dtype=bool)
    except ValueError:
        values = np.full(len(texts), np.nan)
        parsed = np.zeros(len(texts), dtype=bool)
        for k, text in enumerate(texts.tolist()):
            try:
                values[k], parsed[k] = float(text), True
            except ValueError:
                pass
        return values, parsed


def _scatter(values, tok_line, tok_col, n_lines) -> dict[str, np.ndarray]:
    table = np.full((n_lines + 1, len(LETTERS)), np.nan)
    table[tok_line, tok_col] = values
    return {letter: table[:n_lines, k] for k, letter in enumerate(LETTERS)}

"""Vectorised lexer for plain lines: the whole file's bytes at once with numpy, one value column per word.

A plain line holds only the words N G X Y Z I J K R F (each at most once, N first), each letter directly
followed by its number ([+-]digits[.digits]), spaces between words. Character classes, word starts and
the runs of number characters are whole-array operations, and so is reading the numbers (digits as an
exact integer over an exact power of ten: float()'s double, the tests compare both); only a run that is
not such a number goes to float() on its own. Every other line is marked for the full interpreter.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

LETTERS = "NGXYZIJKRF"
PIECE_BYTES = 256 * 1024        # lexed at a time (cache-sized): 0.02 s less CPU than 2 MB on the 100k-line bench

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
_CLASS_OF = _CLASS.tobytes()                # bytes.translate table: classes without an index array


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
    """Per-line word values for the plain lines of `data` (lines split on \\n, n_lines of them).

    Lexed in pieces of whole lines of about PIECE_BYTES (everything here is line by line, so the
    columns are the same): the temporaries of a piece stay in the CPU's caches.
    """
    if len(data) <= 2 * PIECE_BYTES:
        return _lex(data, n_lines)
    parts, begin = [], 0
    while begin < len(data):
        cut = data.find(b"\n", begin + PIECE_BYTES) + 1 or len(data)
        piece = data[begin:cut]
        lines = None if cut < len(data) else n_lines - sum(len(c.plain) for c, _ in parts)
        parts.append((_lex(piece, lines), begin))
        begin = cut
    return Columns(np.concatenate([c.plain for c, _ in parts]),
                   {k: np.concatenate([c.values[k] for c, _ in parts]) for k in LETTERS},
                   np.concatenate([c.newlines + at for c, at in parts]))


def _lex(data: bytes, n_lines: int | None) -> Columns:
    """lex_columns of one piece; n_lines None: a piece of whole lines each ending in \\n."""
    raw = np.frombuffer(data, dtype=np.uint8)
    n = len(raw)
    cls = np.frombuffer(data.translate(_CLASS_OF), dtype=np.int8)   # _CLASS[raw] without an 8-byte index each
    is_newline = cls == 6
    newlines = np.flatnonzero(is_newline)
    n_lines = len(newlines) if n_lines is None else n_lines
    line_of = np.cumsum(is_newline, dtype=np.int32 if n < 2**31 else np.int64)   # the line of each byte but \n
    plain = np.ones(n_lines + 1, dtype=bool)
    plain[line_of[cls == 0]] = False
    starts = np.flatnonzero(cls == 5)
    tok_line = line_of.take(starts)
    is_num = (cls >= 2) & (cls <= 4)
    run_starts, run_values, run_parsed = _run_values(data, raw, is_num)
    # a run of number characters that does not follow a letter ("X 1", "1 G1") is for the interpreter
    stray = run_starts[(run_starts == 0) | (cls.take(np.maximum(run_starts - 1, 0)) != 5)]
    plain[line_of.take(stray)] = False
    a = starts + 1
    has_run = is_num.take(np.minimum(a, n - 1)) & (a < n) if n else np.zeros(0, dtype=bool)
    plain[tok_line[~has_run]] = False                # a letter with no number right after it
    tok_col = _COLUMN.take(raw.take(starts)).astype(np.int64)
    _check_words(plain, tok_line, tok_col, n_lines)
    good = np.flatnonzero(has_run)
    run_of = np.searchsorted(run_starts, a[good]) if len(stray) else np.arange(len(good))
    values, parsed = run_values.take(run_of), run_parsed.take(run_of)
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


_POW10 = (10 ** np.arange(19)).astype(np.int64)     # exact integers: the mantissa of up to 15 digits
_SCALE = 10.0 ** np.arange(16)                      # exact doubles: the divisor of up to 15 fraction digits
MAX_DIGITS = 15                                     # a mantissa below 10**15 < 2**53 is an exact double


def _run_values(data: bytes, raw: np.ndarray, is_num: np.ndarray):
    """(start offset, value, parsed) of every run of number characters, as float() reads it.

    A run of [+-]digits[.digits] with at most 15 digits is its digits as one exact integer divided by
    an exact power of ten: one correctly rounded IEEE division, so the same double as float(), computed
    on whole arrays. Other runs (a stray sign, two dots, more digits) go to float() one by one.
    """
    at = np.flatnonzero(is_num)
    if not len(at):
        return at, np.zeros(0), np.zeros(0, dtype=bool)
    nb = raw.take(at)
    first = np.empty(len(at), dtype=bool)              # the first character of a run
    first[0] = True
    np.not_equal(at[1:], at[:-1] + 1, out=first[1:])
    head = np.flatnonzero(first)
    tail = np.empty_like(head)                          # the last character of each run
    tail[:-1] = head[1:] - 1
    tail[-1] = len(at) - 1
    run_of = np.cumsum(first, dtype=np.int32)
    run_of -= 1
    digit = nb - np.uint8(48)
    is_digit = digit < 10
    digit *= is_digit
    done = np.cumsum(is_digit, dtype=np.int32)          # digits up to and including each character
    done_at_tail = done.take(tail)
    n_digits = done_at_tail - done.take(head) + is_digit.take(head)
    after = done_at_tail.take(run_of) - done           # digits after each character in its run
    np.minimum(after, len(_POW10) - 1, out=after)
    # the mantissa: a running sum of digit * 10**after, differenced at the runs' ends (wraps exactly)
    total = np.cumsum(_POW10.take(after) * digit)
    mantissa = total.take(tail)
    mantissa[1:] -= total.take(tail[:-1])
    dots = np.flatnonzero(nb == 46)
    dot_run = run_of.take(dots)
    n_dots = np.bincount(dot_run, minlength=len(head))
    fraction = np.zeros(len(head), dtype=np.int64)
    fraction[dot_run] = done_at_tail.take(dot_run) - done.take(dots)
    signs = np.flatnonzero((nb == 43) | (nb == 45))
    simple = (n_digits >= 1) & (n_digits <= MAX_DIGITS) & (n_dots <= 1)
    simple[run_of.take(signs[~first.take(signs)])] = False     # a sign inside a run
    values = mantissa / _SCALE.take(np.minimum(fraction, len(_SCALE) - 1))
    values *= np.where(nb.take(head) == 45, -1.0, 1.0)  # exact, and -0 as float("-0"); faster than where=
    parsed = simple.copy()
    starts = at.take(head)
    for k in np.flatnonzero(~simple).tolist():
        try:
            values[k], parsed[k] = float(data[starts[k]:at[tail[k]] + 1]), True
        except ValueError:
            pass
    return starts, values, parsed


def _scatter(values, tok_line, tok_col, n_lines) -> dict[str, np.ndarray]:
    table = np.full((n_lines + 1, len(LETTERS)), np.nan)
    table.ravel()[tok_line * len(LETTERS) + tok_col] = values      # flat: faster than a 2-D index
    return {letter: table[:n_lines, k] for k, letter in enumerate(LETTERS)}

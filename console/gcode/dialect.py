"""Which dialect a program is read in: given, or detected from how its numbers are written; never silent.

rs274d (the seed's fixed format, Fig. 3.8 and Fig. 3.10) writes every length as a signed or
zero-padded integer with the decimal point implied (X+01317 = 1.317 in); ngc writes the point.
"auto" reads a file as rs274d only when every length word looks like that, otherwise as ngc, and
says so in a warning on the line that decided it. A given dialect that the text contradicts gets a
warning too, and rs274d text that mixes both ways of writing a number is an error.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from console.gcode.errors import BlockError, GcodeError
from console.gcode.lexer import LENGTH_LETTERS, clean

DIALECTS = ("auto", "ngc", "rs274d")
_WORD = re.compile(r"([A-Z])([+-]?[0-9.]*)")
_FIXED = re.compile(r"[+-][0-9]+|0[0-9]+")      # signed, or zero-padded: the fixed format's integers
_NGC_SYNTAX = re.compile(r"[#\[]|^(?:N[0-9.]*)?O")   # parameters, expressions, O-words


@dataclass(frozen=True)
class DialectChoice:
    dialect: str          # "ngc" | "rs274d": how the file is read
    source: str           # "given" (--dialect / caller), "profile" (the profile's [gcode] dialect) or "detected"
    reason: str           # one sentence for the report
    line: int = 0         # the line of the word that decided it (0: none)
    col: int = 0


@dataclass(frozen=True)
class _Word:
    line: int
    col: int
    text: str             # letter and number as written, e.g. "X+01317"

    @property
    def number(self) -> str:
        return self.text[1:]


@dataclass
class _Scan:
    """What the length words of a file look like (first example of each way of writing them)."""

    fixed: _Word | None = None        # X+01317, X00500
    bare: _Word | None = None         # X1: an integer, neither signed nor zero-padded
    decimal: _Word | None = None      # X1.5
    syntax: tuple[int, int] | None = None   # (line, col) of #, [ or an O-word: ngc only
    example: _Word | None = None      # the first fixed word that is not zero (to show what it means)


def compact_lines(lines: list[str]):
    """(line number, compact text, source columns, block delete) of each line that holds words.

    Blank, comment-only and % lines are skipped, and so are lines whose comment is broken
    (the interpreter reports those).
    """
    for n, raw in enumerate(lines, start=1):
        if not raw or raw.isspace():
            continue
        try:
            text, cols, block_delete, tape = clean(raw)
        except BlockError:
            continue
        if text and not tape:
            yield n, text, cols, block_delete


def _words(lines: list[str], letters: frozenset[str]):
    """(line, col, text) of each word with one of `letters`, comments and spaces removed."""
    for n, text, cols, _ in compact_lines(lines):
        m = _NGC_SYNTAX.search(text)
        if m is not None:
            yield n, source_col(cols, m.start()), None
        for w in _WORD.finditer(text):
            if w.group(1) in letters:
                yield n, source_col(cols, w.start()), w.group()


def source_col(cols: list[int], k: int) -> int:
    """Column of compact character k (upper-casing can lengthen a line: 'ß' -> 'SS')."""
    return cols[min(k, len(cols) - 1)] if cols else 1


def _scan(lines: list[str], letters: frozenset[str], stop_at_first_non_fixed: bool) -> _Scan:
    found = _Scan()
    for n, col, text in _words(lines, letters):
        if text is None:
            found.syntax = found.syntax or (n, col)
        else:
            number = text[1:]
            kind = "decimal" if "." in number else "fixed" if _FIXED.fullmatch(number) else "bare"
            if getattr(found, kind) is None:
                setattr(found, kind, _Word(n, col, text))
            if kind == "fixed" and found.example is None and number.strip("+-0"):
                found.example = _Word(n, col, text)
        if stop_at_first_non_fixed and (found.syntax or found.bare or found.decimal):
            break
    return found


def implied_letters(profile) -> frozenset[str]:
    """Letters whose integers carry implied decimals in rs274d (F only when the profile gives it decimals)."""
    return LENGTH_LETTERS | ({"F"} if profile.feed_implied_decimals > 0 else set())


def choose_dialect(lines: list[str], requested: str | None, profile) -> tuple[DialectChoice, list[GcodeError],
                                                                               list[GcodeError]]:
    """(choice, errors, warnings) for a whole program. requested None means the profile's dialect."""
    source = "given" if requested else "profile"
    wanted = requested or profile.dialect
    if wanted == "auto":
        return _detect(lines, profile)
    if wanted == "rs274d":
        return _given_rs274d(lines, profile, source)
    return _given_ngc(lines, source)


def _example(w: _Word, profile) -> str:
    digits = w.number.lstrip("+-") or "0"
    value = int(digits) / 10 ** profile.implied_decimals
    unit = "mm" if profile.units == "mm" else "in"
    return f"{w.text} means {value:g} {unit} with {profile.implied_decimals} implied decimals"


def _detect(lines: list[str], profile) -> tuple[DialectChoice, list[GcodeError], list[GcodeError]]:
    s = _scan(lines, LENGTH_LETTERS, stop_at_first_non_fixed=True)
    if s.syntax:
        n, col = s.syntax
        return DialectChoice("ngc", "detected", f"line {n} uses #, [ ] or an O-word, which only ngc has",
                             n, col), [], []
    other = s.decimal or s.bare
    if other is not None:
        why = "has a decimal point" if other is s.decimal else "is an integer without sign or zero padding"
        return DialectChoice("ngc", "detected", f"{other.text} on line {other.line} {why}", other.line,
                             other.col), [], []
    if s.fixed is None:
        return DialectChoice("ngc", "detected", "no length words to tell by"), [], []
    full = _scan(lines, implied_letters(profile), stop_at_first_non_fixed=False)
    choice = DialectChoice("rs274d", "detected", "every length word is a signed or zero-padded integer "
                           f"without a decimal point, as the fixed format writes them ({s.fixed.text} on "
                           f"line {s.fixed.line})", s.fixed.line, s.fixed.col)
    w = s.example or s.fixed
    warn = GcodeError(w.line, w.col, "W010", f"read as rs274d, detected: {_example(w, profile)} "
                      "(give --dialect ngc if this is wrong)")
    return choice, _mixing(full, profile), [warn]


def _given_rs274d(lines, profile, source) -> tuple[DialectChoice, list[GcodeError], list[GcodeError]]:
    s = _scan(lines, implied_letters(profile), stop_at_first_non_fixed=False)
    whose = "--dialect rs274d" if source == "given" else "the profile's dialect"
    choice = DialectChoice("rs274d", source, f"{whose} is rs274d")
    warnings = []
    if s.bare is not None and s.fixed is None and s.decimal is None:
        w = s.bare
        warnings.append(GcodeError(w.line, w.col, "W011", f"read as rs274d ({whose}) though {w.text} is not "
                                   f"written in the fixed format: {_example(w, profile)}; give --dialect ngc "
                                   "if that is wrong"))
    return choice, _mixing(s, profile), warnings


def _given_ngc(lines, source) -> tuple[DialectChoice, list[GcodeError], list[GcodeError]]:
    whose = "--dialect ngc" if source == "given" else "the profile's dialect"
    choice = DialectChoice("ngc", source, f"{whose} is ngc")
    s = _scan(lines, LENGTH_LETTERS, stop_at_first_non_fixed=True)
    if s.fixed is None or s.bare or s.decimal or s.syntax:
        return choice, [], []
    w = s.example or s.fixed
    if not w.number.lstrip("+-").startswith("0") or len(w.number.lstrip("+-")) < 2:
        return choice, [], []          # a sign alone is ordinary ngc; zero padding is the tell
    return choice, [], [GcodeError(w.line, w.col, "W011", f"read as ngc ({whose}): {w.text} is "
                                   f"{float(w.number):g} as written, though every length word looks like "
                                   "the rs274d fixed format; give --dialect rs274d if that is wrong")]


def _mixing(s: _Scan, profile) -> list[GcodeError]:
    """rs274d text with both decimal-point numbers and integers: refuse, naming the later line."""
    integer = s.fixed or s.bare
    if s.decimal is None or integer is None:
        return []
    first, later = sorted((s.decimal, integer), key=lambda w: (w.line, w.col))
    return [GcodeError(later.line, later.col, "E050",
                       f"{later.text} mixes the two ways of writing numbers with {first.text} on line "
                       f"{first.line}: in rs274d an integer has {profile.implied_decimals} implied decimals "
                       f"and a number with a point is read as written; write every number one way")]


def mdi_dialect(requested: str | None) -> str:
    """MDI is typed by a person today, so it is ngc unless the operator chose rs274d."""
    return requested if requested in ("ngc", "rs274d") else "ngc"

"""O-word lines (LinuxCNC's sub/call/if/while/do/repeat ..., Fanuc's bare O-number) and M98/M99 lines, parsed.

The expressions of an O-word are only located here (bracket matching); the flow evaluates them when the
line runs, with the parameters of that moment.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from console.gcode.errors import BlockError
from console.gcode.expr import NAME
from console.gcode.lexer import clean

KEYWORDS = ("ENDSUB", "ENDWHILE", "ENDREPEAT", "ENDIF", "ELSEIF", "ELSE", "SUB", "CALL", "RETURN", "IF",
            "WHILE", "DO", "REPEAT", "BREAK", "CONTINUE")
_ONE_EXPR = ("if", "elseif", "while", "repeat")
_MAYBE_EXPR = ("return", "endsub")
_ANY_EXPRS = ("call",)
_N_WORD = re.compile(r"N[0-9]+(?:\.[0-9]*)?")
_O_NUMBER = re.compile(r"[0-9]+")
_M98_99 = re.compile(r"M0*9[89](?![0-9.])")
_FANUC_WORD = re.compile(r"([A-Z])([+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+))")
CANDIDATE = re.compile(r"[oO]|[mM][ \t0]*9[ \t]*[89]")     # where an O-word or M98/M99 may be
M98_TAIL = re.compile(r"[ \t0]*9[ \t]*[89]")                # after the M of M98 / M99


@dataclass(frozen=True)
class OLine:
    label: str                   # "100" (numbers without leading zeros) or a lower-case name
    keyword: str                 # lower case; "" for a bare Fanuc program number (O1000)
    exprs: tuple[int, ...]       # positions of the '[' of each expression in text
    text: str                    # the cleaned line (upper case, no spaces or comments)
    cols: tuple[int, ...]        # source column of each char of text
    col: int                     # column of the O

    def shown(self) -> str:
        name = self.label if self.label.isdigit() else f"<{self.label}>"
        return f"O{name} {self.keyword}".rstrip()


@dataclass(frozen=True)
class FanucCall:
    """An M98 (call: program number P, repeat count L) or M99 (return) line."""

    m: int                       # 98 or 99
    program: int | None          # P
    repeat: int                  # L (1 if absent)
    col: int


def might_be_control(raw: str) -> bool:
    """Cheap test on the raw line before cleaning it: could it be an O-word or an M98/M99 line?"""
    return CANDIDATE.search(raw) is not None


def parse_control(raw: str) -> OLine | FanucCall | None:
    """The line's O-word or M98/M99, or None for any other line; BlockError for a malformed one."""
    try:
        text, cols, block_delete, tape = clean(raw)
    except BlockError:
        return None                  # a lexical error: the interpreter reports it when the line runs
    if tape or not text:
        return None
    pos = 0
    m = _N_WORD.match(text)
    if m:
        pos = m.end()
    if pos < len(text) and text[pos] == "O":
        if block_delete:
            raise BlockError("E013", cols[0], "block delete '/' cannot skip an O-word line")
        return _oline(text, cols, pos)
    if _M98_99.search(text):
        return _fanuc(text, cols, block_delete)
    return None


def _oline(text: str, cols: list[int], pos: int) -> OLine:
    col = cols[pos]
    pos += 1
    if text.startswith("<", pos):
        close = text.find(">", pos)
        if close < 0:
            raise BlockError("E013", col, "O-word name opened with '<' is not closed with '>'")
        label = text[pos + 1:close].lower()
        if NAME.fullmatch(label) is None:
            raise BlockError("E013", col, f"O<{label}> is not a valid O-word name (printable characters but '>')")
        pos = close + 1
    else:
        m = _O_NUMBER.match(text, pos)
        if m is None:
            raise BlockError("E013", col, "O needs a number or a <name> after it")
        label = str(int(m.group()))
        pos = m.end()
    keyword = next((k for k in KEYWORDS if text.startswith(k, pos)), None)
    if keyword is None:
        if pos == len(text) and label.isdigit():
            return OLine(label, "", (), text, tuple(cols), col)
        where = cols[pos] if pos < len(cols) else col
        raise BlockError("E013", where, "O-word needs a keyword: sub, endsub, call, return, if, elseif, else, "
                                        "endif, while, endwhile, do, repeat, endrepeat, break or continue")
    keyword = keyword.lower()
    pos += len(keyword)
    exprs = _expressions(text, cols, pos, keyword, col)
    return OLine(label, keyword, exprs, text, tuple(cols), col)


def _expressions(text: str, cols: list[int], pos: int, keyword: str, col: int) -> tuple[int, ...]:
    starts = []
    while pos < len(text):
        if text[pos] != "[":
            raise BlockError("E013", cols[pos], f"unexpected '{text[pos]}' after O-word {keyword}: only "
                                                "[expressions] may follow it")
        starts.append(pos)
        pos = _matching(text, cols, pos)
    if keyword in _ONE_EXPR and len(starts) != 1:
        raise BlockError("E013", col, f"O-word {keyword} needs one [condition]" if keyword != "repeat"
                         else "O-word repeat needs one [count]")
    if keyword in _MAYBE_EXPR and len(starts) > 1:
        raise BlockError("E013", cols[starts[1]], f"O-word {keyword} takes at most one [value]")
    if keyword not in _ONE_EXPR + _MAYBE_EXPR + _ANY_EXPRS and starts:
        raise BlockError("E013", cols[starts[0]], f"O-word {keyword} takes no expression")
    return tuple(starts)


def _matching(text: str, cols: list[int], pos: int) -> int:
    """Position after the ']' closing the '[' at pos."""
    depth = 0
    for k in range(pos, len(text)):
        if text[k] == "[":
            depth += 1
        elif text[k] == "]":
            depth -= 1
            if depth == 0:
                return k + 1
    raise BlockError("E015", cols[pos], "expression not closed with ']'")


def _fanuc(text: str, cols: list[int], block_delete: bool) -> FanucCall:
    """M98 P.. L.. or M99, alone on the line (with an N word): anything else beside them is refused."""
    words: dict[str, tuple[float, int]] = {}
    pos = 0
    while pos < len(text):
        m = _FANUC_WORD.match(text, pos)
        if m is None:
            raise BlockError("E013", cols[pos], "M98/M99 must stand alone on their line: M98 P<program> "
                                                "[L<repeats>] or M99 (numbers only)")
        words[m.group(1)] = (float(m.group(2)), cols[pos])
        pos = m.end()
    number = round(words["M"][0])
    m_col = words["M"][1]
    if block_delete:
        raise BlockError("E013", m_col, f"block delete '/' cannot skip M{number}")
    extra = sorted(set(words) - ({"N", "M", "P", "L"} if number == 98 else {"N", "M"}))
    if extra:
        raise BlockError("E013", words[extra[0]][1], f"{extra[0]} word beside M{number}: M98 takes P and L, "
                                                     "M99 nothing; put other words on their own line")
    if number == 99:
        return FanucCall(99, None, 1, m_col)
    if "P" not in words:
        raise BlockError("E013", m_col, "M98 needs P: the number of the O-program to call")
    p, p_col = words["P"]
    repeat, l_col = words.get("L", (1.0, m_col))
    if p != int(p) or p < 0:
        raise BlockError("E027", p_col, f"M98 P is a program number, a whole number (P{p:g})")
    if repeat != int(repeat) or repeat < 0:
        raise BlockError("E027", l_col, f"M98 L is a repeat count, a whole number (L{repeat:g})")
    return FanucCall(98, int(p), int(repeat), m_col)

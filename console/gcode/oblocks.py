"""The block structure of a program's O-words, found once before it runs: which line closes which, where subs are.

Numbers are 0-based line indexes. A structural mistake (an endif that closes nothing, a while without its
endwhile) is kept as a problem of its line and reported when that line runs, as LinuxCNC reports it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from console.gcode.errors import BlockError
from console.gcode.lexer import clean
from console.gcode.owords import M98_TAIL, FanucCall, OLine, might_be_control, parse_control

LOOPS = ("while", "do", "repeat")
_CLOSES = {"endsub": "sub", "endif": "if", "endwhile": "while", "endrepeat": "repeat"}


@dataclass
class Structure:
    controls: dict[int, OLine | FanucCall] = field(default_factory=dict)
    problems: dict[int, BlockError] = field(default_factory=dict)
    partner: dict[int, int] = field(default_factory=dict)     # opener -> its closer (do -> its while)
    opener: dict[int, int] = field(default_factory=dict)      # closer, elseif, else, break, continue, return
    next_branch: dict[int, int] = field(default_factory=dict)  # if / elseif -> the next elseif, else or endif
    subs: dict[str, int] = field(default_factory=dict)        # label -> its sub line
    programs: dict[int, int] = field(default_factory=dict)    # Fanuc O-number -> its O line (body up to M99)
    program_number: int | None = None                         # a bare O-number that opens the main program
    unclosed: dict[int, BlockError] = field(default_factory=dict)   # opener -> error, raised when its end is needed

    def jump(self, table: dict[int, int], i: int) -> int:
        """table[i] (partner or next_branch); an opener never closed is an error only now (as LinuxCNC)."""
        if i in table:
            return table[i]
        opener = self.opener.get(i, i)
        raise self.unclosed.get(opener) or self.unclosed.get(i) or BlockError("E013", 1, "O-word block not closed")

    def definition_lines(self) -> set[int]:
        """Lines inside sub ... endsub and Fanuc O ... M99 definitions (never run in sequence)."""
        spans = [(start, self.partner[start]) for start in list(self.subs.values()) + list(self.programs.values())
                 if start in self.partner]
        return {k for a, b in spans for k in range(a, b + 1)}


def uses_control(lines: list[str]) -> bool:
    """Does any line hold an O-word or M98/M99 (the program then needs the flow, not plain sequence)?

    str.find over the whole text finds the candidate lines: a Python loop over 170k lines, or one regex over
    the text, costs 0.2-0.8 s; this costs a few ms when the file has no O and no M9x.
    """
    text = "\n".join(lines)
    checked: set[int] = set()
    for k in _candidates(text):
        start = text.rfind("\n", 0, k) + 1
        if start in checked:
            continue
        checked.add(start)
        end = text.find("\n", k)
        try:
            if parse_control(text[start:end if end >= 0 else len(text)]) is not None:
                return True
        except BlockError:
            return True
    return False


def _candidates(text: str):
    for ch in "oOmM":
        k = text.find(ch)
        while k >= 0:
            if ch in "oO" or M98_TAIL.match(text, k + 1):
                yield k
            k = text.find(ch, k + 1)


def scan(lines: list[str]) -> Structure:
    s = Structure()
    builder = _Builder(s, lines)
    for i, raw in enumerate(lines):
        if not might_be_control(raw):
            continue
        try:
            control = parse_control(raw)
        except BlockError as exc:
            s.problems[i] = exc
            continue
        if control is None:
            continue
        s.controls[i] = control
        try:
            builder.add(i, control)
        except BlockError as exc:
            s.problems[i] = exc
    builder.finish()
    return s


class _Builder:
    def __init__(self, s: Structure, lines: list[str]):
        self.s = s
        self.lines = lines
        self.stack: list[int] = []           # open sub / if / while / do / repeat lines
        self.branch_tail: dict[int, int] = {}
        self.fanuc_open: int | None = None

    def kind(self, i: int) -> str:
        return self.s.controls[i].keyword

    def label(self, i: int) -> str:
        return self.s.controls[i].label

    def add(self, i: int, c) -> None:
        if isinstance(c, FanucCall):
            self.fanuc(i, c)
        elif c.keyword == "":
            self.program_number(i, c)
        elif c.keyword in ("sub", "if", "do", "repeat") or (c.keyword == "while" and not self.closes_do(c)):
            self.open(i, c)
        elif c.keyword == "while":
            self.close(i, self.stack[-1])
        elif c.keyword in _CLOSES:
            self.close(i, self.top(c, _CLOSES[c.keyword]))
        elif c.keyword in ("elseif", "else"):
            self.branch(i, c)
        elif c.keyword in ("break", "continue"):
            loop = next((k for k in reversed(self.stack) if self.kind(k) in LOOPS and self.label(k) == c.label), None)
            if loop is None:
                raise BlockError("E013", c.col, f"{c.shown()} is not inside an O{_name(c.label)} while or do")
            if self.kind(loop) == "repeat":          # rs274: "no matching while/do label"
                raise BlockError("E013", c.col, f"{c.shown()}: break and continue work in while and do loops, "
                                                "not in repeat (as LinuxCNC)")
            self.s.opener[i] = loop
        elif c.keyword == "return":
            if not self.stack or self.kind(self.stack[0]) != "sub":
                raise BlockError("E013", c.col, f"{c.shown()} outside a subroutine")
            self.s.opener[i] = self.stack[0]

    def closes_do(self, c: OLine) -> bool:
        return bool(self.stack) and self.kind(self.stack[-1]) == "do" and self.label(self.stack[-1]) == c.label

    def open(self, i: int, c: OLine) -> None:
        if c.keyword == "sub":
            if self.stack or self.fanuc_open is not None:
                raise BlockError("E013", c.col, f"{c.shown()} inside another block: subroutines are defined at "
                                                "the top level of the file")
            if c.label in self.s.subs:
                raise BlockError("E013", c.col, f"O{_name(c.label)} sub is defined twice (first on line "
                                                f"{self.s.subs[c.label] + 1})")
        self.stack.append(i)
        if c.keyword == "if":
            self.branch_tail[i] = i

    def top(self, c: OLine, kind: str) -> int:
        if not self.stack or self.kind(self.stack[-1]) != kind or self.label(self.stack[-1]) != c.label:
            inner = (f"; the innermost open block is {self.s.controls[self.stack[-1]].shown()} on line "
                     f"{self.stack[-1] + 1}") if self.stack else ""
            raise BlockError("E013", c.col, f"{c.shown()} closes no open O{_name(c.label)} {kind}{inner}")
        return self.stack[-1]

    def close(self, i: int, start: int) -> None:
        self.stack.pop()
        self.s.partner[start] = i
        self.s.opener[i] = start
        kind = self.kind(start)
        if kind == "sub":
            self.s.subs[self.label(start)] = start
        elif kind == "if":
            self.s.next_branch[self.branch_tail.pop(start)] = i

    def branch(self, i: int, c: OLine) -> None:
        start = self.top(c, "if")
        tail = self.branch_tail[start]
        if self.kind(tail) == "else":
            raise BlockError("E013", c.col, f"{c.shown()} after the else of line {tail + 1}")
        self.s.next_branch[tail] = i
        self.branch_tail[start] = i
        self.s.opener[i] = start

    def program_number(self, i: int, c: OLine) -> None:
        if self.stack:
            raise BlockError("E013", c.col, f"O{c.label} (a program number) inside an O-word block")
        if not self.content_before(i):
            self.s.program_number = i            # O1000 heading the file: the main program's number
            return
        self.fanuc_open = i                      # a subprogram, if an M99 closes it

    def fanuc(self, i: int, c: FanucCall) -> None:
        if c.m != 99:
            return
        if any(self.kind(k) == "sub" for k in self.stack[:1]):
            raise BlockError("E013", c.col, "M99 inside an O-sub: end it with endsub (M99 ends M98 subprograms)")
        if self.fanuc_open is not None and not self.stack:
            start = self.fanuc_open
            number = int(self.label(start))
            if number in self.s.programs:
                raise BlockError("E013", self.s.controls[start].col, f"O{number} is defined twice")
            self.s.programs[number] = start
            self.s.partner[start] = i
            self.fanuc_open = None

    def content_before(self, i: int) -> bool:
        for raw in self.lines[:i]:
            try:
                text, _, _, tape = clean(raw)
            except BlockError:
                return True
            if text and not tape:
                return True
        return False

    def finish(self) -> None:
        for start in self.stack:
            c = self.s.controls[start]
            closer = {"sub": "endsub", "if": "endif", "while": "endwhile", "do": "while",
                      "repeat": "endrepeat"}[c.keyword]
            self.s.unclosed[start] = BlockError("E013", c.col, f"{c.shown()} has no matching "
                                                               f"O{_name(c.label)} {closer}")


def _name(label: str) -> str:
    return label if label.isdigit() else f"<{label}>"

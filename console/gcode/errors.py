"""G-code diagnostics: the GcodeError record and the stable code table (docs/gcode-errors.md mirrors it)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class GcodeError:
    """One error or warning: 1-based file line and column, stable code, machinist-readable message."""

    line: int
    col: int
    code: str
    message: str

    def to_json(self) -> dict:
        return {"line": self.line, "col": self.col, "code": self.code, "message": self.message}

    def __str__(self) -> str:
        return f"line {self.line}, col {self.col}: {self.code} {self.message}"


class BlockError(Exception):
    """Raised inside the interpreter while checking one block; becomes a GcodeError for that line."""

    def __init__(self, code: str, col: int, message: str):
        super().__init__(message)
        self.code = code
        self.col = col
        self.message = message


# code -> short title. The message of each error says what is wrong in that block.
CODES: dict[str, str] = {
    "E001": "unexpected character",
    "E002": "word letter without a number",
    "E003": "badly formed number",
    "E004": "comment not closed on this line",
    "E005": "comment inside a comment",
    "E006": "the same word twice in one block",
    "E007": "two codes of one modal group in one block",
    "E008": "unknown G-code",
    "E009": "G-code not supported by this controller",
    "E010": "unknown M-code",
    "E011": "M-code not supported by this controller",
    "E012": "word letter not supported (axis not on this machine, or unknown word)",
    "E013": "O-word misplaced or malformed (block not closed, closer without opener, bad keyword)",
    "E014": "bad parameter use (number out of range, name not defined, read-only or unknown system value)",
    "E015": "bad expression in [ ]",
    "E016": "feed move with zero feed rate",
    "E017": "arc without R, I, J or K",
    "E018": "arc: radius to end differs from radius to start",
    "E019": "arc: zero radius",
    "E020": "arc: R-format arc ends where it starts",
    "E021": "arc: radius too small to reach the end point",
    "E022": "arc: wrong centre words (R mixed with I/J/K, or an offset normal to the plane)",
    "E023": "rs274d arc: no sign combination of I/J puts the centre at equal distance",
    "E024": "axis words with no motion to use them",
    "E025": "two codes in one block both use the axis words",
    "E026": "value out of range",
    "E027": "value must be a whole number",
    "E028": "G4 dwell without a P word",
    "E029": "G92 without axis words",
    "E030": "G53 used wrongly",
    "E031": "canned cycle: missing or inconsistent R, Z, P or Q",
    "E032": "canned cycle outside the XY plane (G17)",
    "E033": "word with no code in the block that uses it",
    "E034": "N word not at the start of the block",
    "E035": "code not available in the rs274d dialect",
    "E050": "rs274d program mixes integers (implied decimals) with decimal-point numbers",
    "E051": "'%' tape mark in the middle of the program",
    "E052": "axis words, but the program produced no motion",
    "E080": "program does not end: [gcode] loop_limit lines run, or calls nested too deep",
    "E081": "subroutine or subprogram not found (in the file or on the subroutine path)",
    "E060": "tool not in the tool table",
    "E061": "tool length offset or M61 used wrongly",
    "E062": "G10 used wrongly (missing or bad L, P, R)",
    "E068": "polar coordinates (@, ^) with X or Y, or in G7 diameter mode",
    "E069": "M72 with nothing saved, or a modal restore that would switch cutter compensation",
    "E070": "G5.2 ... G5.3 NURBS used wrongly (points, weights, order, or not closed)",
    "E071": "G5 / G5.1 spline used wrongly (missing I J or P Q, not in G17, Z given)",
    "E067": "not available in a turned coordinate system (G10 L2 R): G18/G19 arcs, rs274d arcs",
    "E063": "G28.1/G30.1 used wrongly",
    "E064": "cutter compensation: entry move too short or not a straight line",
    "E065": "cutter compensation: the tool would gouge (corner or arc tighter than the tool)",
    "E066": "code not allowed with cutter radius compensation in this state",
    "E098": "internal decoder error (a bug: please report it with the program)",
    "E099": "too many errors: checking stopped",
    "W001": "program has no M2 or M30 end",
    "W002": "text after the program end is ignored",
    "W003": "G64 blend tolerance ignored: this controller stops at every block end",
    "W004": "rapid (G0) at the programmed feed limited to the machine's rapid rate",
    "W005": "program leaves the soft limits",
    "W006": "time estimate unavailable",
    "W010": "dialect detected from the text (auto), not given",
    "W011": "the given dialect does not match how the numbers are written",
    "W012": "no tool table: a tool is LinuxCNC rs274's standalone sample (T1-T3)",
    "W080": "M99 in the main program ends it (Fanuc and Mach3 would start it again)",
}

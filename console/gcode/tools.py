"""The tool table: LinuxCNC's tool.tbl text (`T1 P1 Z0.511 D0.125 ;comment`) read into Tool records."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace

_FIELD = re.compile(r"([A-Za-z])\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)")
_USED = frozenset("TPXYZD")
_IGNORED = frozenset("ABCUVWIJQ")      # rotary/lathe fields LinuxCNC allows; a 3-axis mill has no use for them
# What LinuxCNC's standalone rs274 holds when it is given no tool table (probed: T1-T3, T4 "not found"):
# number, Z length (in), diameter (in). The same three tools as its sim configs' tool.tbl.
_RS274_SAMPLE_INCH = ((1, 0.511, 0.125), (2, 0.1, 0.0625), (3, 1.273, 0.201))
SAMPLE_COMMENT = "rs274's standalone sample tool"


class ToolTableError(ValueError):
    """A tool table that cannot be read: every problem with its line, as a profile error lists its keys."""

    def __init__(self, source: str, problems: list[str]):
        super().__init__(f"{source}: " + "; ".join(problems))
        self.source = source
        self.problems = problems


@dataclass(frozen=True)
class Tool:
    number: int
    pocket: int = 0
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)   # X Y Z length offsets, machine units
    diameter: float = 0.0
    comment: str = ""


@dataclass(frozen=True)
class ToolTable:
    """Tools by number, machine units. `source` names the file (or why there is none) for error messages."""

    tools: dict[int, Tool] = field(default_factory=dict)
    source: str = "no tool table"
    present: bool = False           # read from a file (an empty file is a table with no tools)
    sample: bool = False            # no file: LinuxCNC rs274's standalone tools 1-3 stand in (with a warning)

    def get(self, number: int) -> Tool | None:
        if number == 0:
            return self.tools.get(0, Tool(0, comment="no tool"))    # T0: the empty spindle, as LinuxCNC
        return self.tools.get(number)

    def with_tool(self, tool: Tool) -> "ToolTable":
        """A copy with one entry set (G10 L1/L10): the table a block started with stays as it was."""
        return replace(self, tools={**self.tools, tool.number: tool})

    def comments(self) -> dict[int, str]:
        return {n: t.comment for n, t in self.tools.items()}

    def or_rs274_sample(self, metric: bool) -> "ToolTable":
        """With no table file: what standalone rs274 uses then (tools 1-3), so lengths match LinuxCNC's."""
        if self.present or self.sample:
            return self
        sc = 25.4 if metric else 1.0
        tools = {n: Tool(n, n, (0.0, 0.0, z * sc), d * sc, SAMPLE_COMMENT) for n, z, d in _RS274_SAMPLE_INCH}
        return replace(self, tools={**tools, **self.tools}, sample=True,
                       source=f"{self.source}; only rs274's standalone sample tools 1-3")


def parse_tool_table(text: str, source: str = "tool table") -> ToolTable:
    """Read tool.tbl text; raises ToolTableError naming every bad line."""
    tools: dict[int, Tool] = {}
    problems: list[str] = []
    for n, raw in enumerate(text.split("\n"), start=1):
        body, _, comment = raw.partition(";")
        if not body.strip():
            continue
        try:
            tool = _parse_line(body, comment.strip())
        except ValueError as exc:
            problems.append(f"line {n}: {exc}")
            continue
        if tool.number in tools:
            problems.append(f"line {n}: T{tool.number} is listed twice")
        tools[tool.number] = tool
    if problems:
        raise ToolTableError(source, problems)
    return ToolTable(tools, source, present=True)


def _parse_line(body: str, comment: str) -> Tool:
    values: dict[str, float] = {}
    pos = 0
    text = body.strip()
    while pos < len(text):
        if text[pos].isspace():
            pos += 1
            continue
        m = _FIELD.match(text, pos)
        if m is None:
            raise ValueError(f"cannot read {text[pos:pos + 12]!r}: expected a letter and a number (T1 P1 Z0.5 ...)")
        letter, number = m.group(1).upper(), float(m.group(2))
        if letter not in _USED and letter not in _IGNORED:
            raise ValueError(f"{letter} is not a tool table field (T P X Y Z A B C U V W D I J Q)")
        if letter in values:
            raise ValueError(f"{letter} appears twice")
        if not math.isfinite(number):
            raise ValueError(f"{letter}{m.group(2)} is not a finite number")
        values[letter] = number
        pos = m.end()
    if "T" not in values:
        raise ValueError("no T (tool number)")
    number = values["T"]
    if number != int(number) or number < 0:
        raise ValueError(f"T{number:g}: a tool number is a whole number, 0 or more")
    if values.get("D", 0.0) < 0:
        raise ValueError(f"D{values['D']:g}: a diameter cannot be negative")
    return Tool(int(number), int(values.get("P", 0)),
                (values.get("X", 0.0), values.get("Y", 0.0), values.get("Z", 0.0)), values.get("D", 0.0), comment)


def format_tool_table(table: ToolTable) -> str:
    """tool.tbl text of a table (G10 L1 changes written back), one tool a line in number order."""
    out = []
    for n in sorted(table.tools):
        t = table.tools[n]
        fields = [f"T{t.number}", f"P{t.pocket}"] + [f"{a}{v:+.6f}" for a, v in zip("XYZ", t.offset) if v]
        fields.append(f"D{t.diameter:.6f}")
        out.append(" ".join(fields) + (f" ;{t.comment}" if t.comment else ""))
    return "\n".join(out) + ("\n" if out else "")

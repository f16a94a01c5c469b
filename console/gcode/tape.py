"""Tape marks (%), the byte-order mark and the end of a program: where text may legally stop being read.

A `%` line may open the program (the first non-blank line, as LinuxCNC) and close it (the last line
that holds words). Any other `%` line is an error: taken as the closing mark it would silently drop
the rest of the program (Fusion's MPCNC post writes `% vfd enable` in its start code).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from console.gcode.canon import Kind
from console.gcode.dialect import compact_lines, source_col
from console.gcode.errors import BlockError, GcodeError
from console.gcode.lexer import clean

BOM = b"\xef\xbb\xbf"
_AXIS = re.compile(r"[XYZ][+\-.0-9\[#]")
_OFFSET_SETTING = re.compile(r"G0*(?:92|10)(?![0-9])")     # G92 / G10 take axis words without moving


@dataclass(frozen=True)
class TapeMarks:
    opening: int | None     # 0-based index of the opening % line
    closing: int | None     # 0-based index of the closing % line


def strip_bom(data: bytes) -> bytes:
    """A UTF-8 byte-order mark (Windows editors, some posts) is not part of the program."""
    return data[len(BOM):] if data.startswith(BOM) else data


def is_tape_line(raw: str) -> bool:
    return raw.lstrip(" \t\r").startswith("%")


def holds_words(raw: str) -> bool:
    """True when a line is more than blanks, comments and tape marks (an unclosed comment counts)."""
    if not raw or raw.isspace():
        return False
    try:
        text, _, _, tape = clean(raw)
    except BlockError:
        return True
    return bool(text) and not tape


def find_marks(text: str, lines: list[str]) -> TapeMarks:
    """Where the legal opening and closing % lines are (None where there is none)."""
    if "%" not in text:
        return TapeMarks(None, None)
    opening = next((i for i, raw in enumerate(lines) if raw.strip()), None)
    if opening is not None and not is_tape_line(lines[opening]):
        opening = None
    closing = None
    for i in range(len(lines) - 1, -1, -1):
        if is_tape_line(lines[i]):
            closing = i if i != opening else None
            break
        if holds_words(lines[i]):
            break
    return TapeMarks(opening, closing)


def misplaced_mark(line: int) -> GcodeError:
    return GcodeError(line, 1, "E051", "'%' tape mark in the middle of the program: a % line may only open the "
                                       "program (first line) or close it (last line); read as the end, it would "
                                       "drop the rest of the file")


def first_words_after(lines: list[str], i: int) -> int | None:
    """0-based index of the first line from i on that holds words (the text after an end), or None."""
    return next((j for j in range(i, len(lines)) if holds_words(lines[j])), None)


def motion_words_line(lines: list[str]) -> tuple[int, int] | None:
    """(line, col) of the first axis word that should move something (not G92/G10, not block-deleted)."""
    for n, text, cols, block_delete in compact_lines(lines):
        if block_delete or _OFFSET_SETTING.search(text):
            continue
        m = _AXIS.search(text)
        if m is not None:
            return n, source_col(cols, m.start())
    return None


def no_motion_error(lines: list[str], blocks) -> GcodeError | None:
    """A file with motion words never verifies OK with zero motion blocks (something was dropped)."""
    if len(blocks) and bool((blocks["kind"] <= int(Kind.ARC)).any()):
        return None
    where = motion_words_line(lines)
    if where is None:
        return None
    return GcodeError(where[0], where[1], "E052", "this line has axis words, but the program produced no motion at "
                                                  "all: something ended it before any move (see the warnings)")

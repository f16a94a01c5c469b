"""Step 1 of a block (grbl's gc_execute_line shape): read its words, check groups and values, change nothing."""

from __future__ import annotations

from dataclasses import dataclass, field

from console.gcode.codes import G_GROUPS, G_REFUSED, M_GROUPS, M_REFUSED, MOTION, NON_MODAL, g_name
from console.gcode.errors import BlockError
from console.gcode.lexer import Word

AXIS_LETTERS = ("X", "Y", "Z")
CYCLES = (730, 810, 820, 830, 850, 890)
AXIS_NONMODAL = (100, 280, 300, 920)      # G10, G28, G30, G92 take the axis words for themselves
DWELL_CYCLES = (820, 890)                 # P is the dwell at the bottom
PECK_CYCLES = (730, 830)                  # Q is the peck depth


@dataclass
class Block:
    """The words of one block, sorted by kind; G codes are x10 integers."""

    g: dict[int, tuple[int, int]] = field(default_factory=dict)   # group -> (code x10, col)
    m: dict[int, tuple[int, int]] = field(default_factory=dict)   # group -> (M number, col)
    w: dict[str, Word] = field(default_factory=dict)              # other letters -> word
    first_col: int = 1

    def has_axes(self) -> bool:
        w = self.w
        return "X" in w or "Y" in w or "Z" in w

    def gcode(self, group: int) -> int | None:
        entry = self.g.get(group)
        return entry[0] if entry else None

    def motion_col(self) -> int:
        """Column of the block's motion G code (errors about the motion point there), else its first word."""
        entry = self.g.get(MOTION)
        return entry[1] if entry else self.first_col

    def axes_taken(self) -> bool:
        """The axis words belong to a non-motion code of the block (G10, G28, G30, G92, G43.1, G43.2)."""
        return self.gcode(NON_MODAL) in AXIS_NONMODAL or self.gcode(8) in (431, 432)

    def col_of(self, letter: str, default: int | None = None) -> int:
        word = self.w.get(letter)
        return word.col if word else (default if default is not None else self.first_col)


def collect(words: list[Word]) -> Block:
    block = Block(first_col=words[0].col if words else 1)
    for word in words:
        if word.letter == "G":
            _add_g(block, word)
        elif word.letter == "M":
            _add_m(block, word)
        elif word.letter in block.w:
            raise BlockError("E006", word.col, f"{word.letter} appears twice in this block")
        else:
            block.w[word.letter] = word
    _check_values(block)
    return block


def _add_g(block: Block, word: Word) -> None:
    code10 = round(word.value * 10)
    if abs(word.value * 10 - code10) > 1e-6 or word.value < 0:
        raise BlockError("E008", word.col, f"G{word.value:g} is not a G-code")
    if code10 in G_REFUSED:
        raise BlockError("E009", word.col, f"{g_name(code10)} ({G_REFUSED[code10]}) is not supported "
                                           "by this controller")
    group = G_GROUPS.get(code10)
    if group is None:
        raise BlockError("E008", word.col, f"{g_name(code10)} is not a G-code this controller knows")
    if group == MOTION and group in block.g and 800 in (code10, block.g[group][0]):
        if code10 != 800:                # G80 beside another motion code: the other wins (as LinuxCNC)
            block.g[group] = (code10, word.col)
        return
    if group in block.g:
        other = g_name(block.g[group][0])
        raise BlockError("E007", word.col, f"{g_name(code10)} and {other} are in the same modal group: "
                                           "use only one of them in a block")
    block.g[group] = (code10, word.col)


def _add_m(block: Block, word: Word) -> None:
    number = round(word.value)
    if abs(word.value - number) > 1e-9 or word.value < 0:
        raise BlockError("E010", word.col, f"M{word.value:g} is not an M-code")
    if number in M_REFUSED:
        raise BlockError("E011", word.col, f"M{number} ({M_REFUSED[number]}) is not supported by this controller")
    group = M_GROUPS.get(number)
    if group is None:
        raise BlockError("E010", word.col, f"M{number} is not an M-code this controller knows")
    if group in block.m:
        raise BlockError("E007", word.col, f"M{number} and M{block.m[group][0]} are in the same modal group: "
                                           "use only one of them in a block")
    block.m[group] = (number, word.col)


def _check_values(block: Block) -> None:
    w = block.w
    for letter in ("F", "S", "P"):
        if letter in w and w[letter].value < 0:
            raise BlockError("E026", w[letter].col, f"{letter} cannot be negative ({letter}{w[letter].value:g})")
    for letter in ("T", "L"):
        if letter in w:
            value = w[letter].value
            if value < 0 or value != int(value) or value > 1e9:
                raise BlockError("E027", w[letter].col, f"{letter} must be a whole number, 0 or more "
                                                        f"({letter}{value:g})")
    if block.has_axes() and block.axes_taken() and MOTION in block.g and block.g[MOTION][0] != 800:
        other = block.gcode(NON_MODAL) if block.gcode(NON_MODAL) in AXIS_NONMODAL else block.gcode(8)
        raise BlockError("E025", block.g[MOTION][1], f"{g_name(block.g[MOTION][0])} and {g_name(other)} both use "
                                                     "the axis words: put them in separate blocks")


def uses(block: Block, motion: int) -> None:
    """Reject I/J/K/R/P/Q/L/H/D words that no code of the block (or the modal motion) uses."""
    w = block.w
    nonmodal = block.gcode(NON_MODAL)
    free = nonmodal not in AXIS_NONMODAL
    arc = motion in (20, 30) and free
    cycle = motion in CYCLES and free
    nurbs = motion == 52 and free             # G5.2: P weights, L order
    spline = motion in (50, 51) and free      # G5: I J P Q; G5.1: I J
    g10 = nonmodal == 100
    for letter in ("I", "J", "K"):
        if letter in w and not (arc or spline and letter != "K"):
            raise BlockError("E033", w[letter].col, f"{letter} word with no G2 or G3 to use it")
    if "R" in w and not (arc or cycle or g10):
        raise BlockError("E033", w["R"].col, "R word with no G2, G3, G10 or canned cycle to use it")
    if "P" in w and not (arc or nurbs or motion == 50 and spline or nonmodal == 40 or g10 or motion in DWELL_CYCLES and cycle or block.gcode(13) == 640):
        raise BlockError("E033", w["P"].col, "P word with no G2, G3, G4, G10, G64, G82 or G89 to use it")
    if "Q" in w and not ((motion in PECK_CYCLES and cycle) or motion == 50 and spline or block.gcode(13) == 640 or block.m.get(6, (0,))[0] == 61):
        raise BlockError("E033", w["Q"].col, "Q word with no G73, G83, G64 or M61 to use it")
    if "L" in w and not (cycle or g10 or nurbs):
        raise BlockError("E033", w["L"].col, "L word with no G10 or canned cycle to use it")
    if "H" in w and block.gcode(8) not in (430, 432):
        raise BlockError("E033", w["H"].col, "H word with no G43 or G43.2 to use it")
    if "D" in w and block.gcode(7) not in (410, 420, 411, 421):
        raise BlockError("E033", w["D"].col, "D word with no G41, G42, G41.1 or G42.1 to use it")

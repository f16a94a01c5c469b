"""LinuxCNC parameters: numbered #1-#5602, named locals per call level, globals, and the pending writes of a line."""

from __future__ import annotations

from console.gcode.errors import BlockError
from console.gcode.sysparams import READ_ONLY_NUMBERED, named_system, numbered_system

NUMBERED_MAX = 5602
CALL_ARGS = 30                  # #1..#30 are a call's arguments, saved and restored around it


def display(ref) -> str:
    """How a parameter is written in a message: #12 or #<name> (LinuxCNC's names are case-insensitive)."""
    return f"#<{ref.lower()}>" if isinstance(ref, str) else f"#{ref}"


class Params:
    """Parameter values; reads see the state before the line, writes wait in `pending` until the line is done."""

    def __init__(self, interp):
        self.interp = interp                         # system parameters read its committed modal state
        self.numbered: dict[int, float] = {}         # unset numbered parameters read 0
        self.globals: dict[str, float] = {}          # #<_name>
        self.frames: list[dict[str, float]] = [{}]   # #<name>, one dict per call level
        self.modal_saves: list = [None]                # M70/M73 state per call level (console/gcode/modal_save.py)
        self.pending: list[tuple[object, float]] = []

    # --- references ---
    def index(self, value: float, col: int) -> int:
        """A numbered parameter's index from the value after '#' (must be a whole number 1..5602)."""
        number = round(value)
        if abs(value - number) > 1e-6 or not 1 <= number <= NUMBERED_MAX:
            raise BlockError("E014", col, f"parameter number {value:g} is out of range (#1 to #{NUMBERED_MAX})")
        return number

    # --- reading ---
    def read(self, ref, col: int) -> float:
        if isinstance(ref, str):
            return self.read_named(ref, col)
        value = numbered_system(ref, self.interp, col)
        if value is not None:
            return value
        return self.numbered.get(ref, 0.0)

    def read_named(self, name: str, col: int) -> float:
        if name.startswith("_"):
            value = named_system(name, self.interp, col)
            if value is not None:
                return value
            table = self.globals
        else:
            table = self.frames[-1]
        if name not in table:
            raise BlockError("E014", col, f"named parameter {display(name)} is not defined")
        return table[name]

    def exists(self, name: str) -> bool:
        if name.startswith("_"):
            return name in self.globals or named_system(name, self.interp, 1) is not None
        return name in self.frames[-1]

    # --- writing: after the line ---
    def assign(self, ref, value: float, col: int) -> None:
        if isinstance(ref, str):
            if name_is_system(ref, self.interp):
                raise BlockError("E014", col, f"{display(ref)} is read-only: the controller sets it")
        elif ref in READ_ONLY_NUMBERED:
            raise BlockError("E014", col, f"#{ref} is read-only here: {READ_ONLY_NUMBERED[ref]}")
        self.pending.append((ref, value))

    def commit(self) -> None:
        """The line succeeded: its assignments take effect, in the order written (LinuxCNC's rule)."""
        for ref, value in self.pending:
            self.store(ref, value)
        self.pending = []

    def discard(self) -> None:
        self.pending = []

    def store(self, ref, value: float) -> None:
        if isinstance(ref, str):
            (self.globals if ref.startswith("_") else self.frames[-1])[ref] = value
        else:
            self.numbered[ref] = value

    # --- call levels ---
    def enter_call(self, args: list[float]) -> list[float]:
        """New level: #1..#30 hold the arguments (the rest 0), fresh named locals; returns the caller's #1..#30."""
        saved = [self.numbered.get(k, 0.0) for k in range(1, CALL_ARGS + 1)]
        for k in range(1, CALL_ARGS + 1):
            self.numbered[k] = args[k - 1] if k <= len(args) else 0.0
        self.frames.append({})
        self.modal_saves.append(None)
        return saved

    def leave_call(self, saved: list[float]):
        """Back to the caller's level; returns the level's M70/M73 save (M73's is restored by the caller)."""
        for k, value in enumerate(saved, start=1):
            self.numbered[k] = value
        self.frames.pop()
        return self.modal_saves.pop()

    @property
    def call_level(self) -> int:
        return len(self.frames) - 1


def name_is_system(name: str, interp) -> bool:
    return name.startswith("_") and named_system(name, interp, 1) is not None

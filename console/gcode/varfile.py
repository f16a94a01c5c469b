"""The persistent parameters of LinuxCNC's .var file: G28/G30 positions, G92 and the G54-G59.3 offsets.

Values are in machine units (as LinuxCNC's are in the machine's units). Only the XYZ members are used by
this 3-axis machine; the other members of a group read from a file are written back unchanged.
"""

from __future__ import annotations

import math

from console.gcode.state import COORD_SYSTEMS, ModalState

G28_HOME = 5161             # #5161-#5163 X Y Z (#5164-#5169 A B C U V W)
G30_HOME = 5181
G92_ENABLED = 5210
G92_OFFSET = 5211           # #5211-#5213
COORD_BASE = 5221           # G54 X = #5221; each system has 20 parameters (G55 X = #5241 ... G59.3 X = #5381)
COORD_STRIDE = 20
ROTATION = 9               # #5230 = G54 R (G10 L2 R, degrees), #5250 G55 R ...
LAST_PERSISTENT = COORD_BASE + COORD_STRIDE * COORD_SYSTEMS - 1     # #5400


class VarFileError(ValueError):
    def __init__(self, source: str, problems: list[str]):
        super().__init__(f"{source}: " + "; ".join(problems))
        self.source = source
        self.problems = problems


def parse_var(text: str, source: str = "parameter file") -> dict[int, float]:
    """`NUMBER VALUE` per line (LinuxCNC's format); blank lines skipped; raises VarFileError naming bad lines."""
    params: dict[int, float] = {}
    problems = []
    for n, raw in enumerate(text.split("\n"), start=1):
        parts = raw.split()
        if not parts:
            continue
        try:
            number, value = int(parts[0]), float(parts[1])
            if len(parts) != 2 or not math.isfinite(value) or not 1 <= number <= 5602:
                raise ValueError
        except (ValueError, IndexError):
            problems.append(f"line {n}: expected a parameter number 1..5602 and a number, got {raw.strip()[:40]!r}")
            continue
        params[number] = value
    if problems:
        raise VarFileError(source, problems)
    return params


def format_var(params: dict[int, float]) -> str:
    return "".join(f"{n}\t{params[n]:.6f}\n" for n in sorted(params))


def _xyz(params: dict[int, float], base: int) -> tuple[float, float, float]:
    return (params.get(base, 0.0), params.get(base + 1, 0.0), params.get(base + 2, 0.0))


def apply_params(st: ModalState, params: dict[int, float] | None) -> None:
    """Power-on: the stored positions and offsets of the .var file into the modal state."""
    if not params:
        return
    st.home28 = _xyz(params, G28_HOME)
    st.home30 = _xyz(params, G30_HOME)
    st.g92_saved = _xyz(params, G92_OFFSET)
    st.g92 = st.g92_saved if params.get(G92_ENABLED, 0.0) else (0.0, 0.0, 0.0)
    st.coord_offsets = tuple(_xyz(params, COORD_BASE + COORD_STRIDE * k) for k in range(COORD_SYSTEMS))
    st.coord_rotations = tuple(params.get(COORD_BASE + COORD_STRIDE * k + ROTATION, 0.0) for k in range(COORD_SYSTEMS))


def params_of(st: ModalState, previous: dict[int, float] | None = None) -> dict[int, float]:
    """The persistent parameters after a program (the .var file to write); other entries of `previous` kept."""
    out = dict(previous or {})

    def put(base, xyz):
        for i, v in enumerate(xyz):
            out[base + i] = float(v)

    put(G28_HOME, st.home28)
    put(G30_HOME, st.home30)
    put(G92_OFFSET, st.g92_saved)
    out[G92_ENABLED] = 1.0 if any(st.g92) else 0.0
    for k, xyz in enumerate(st.coord_offsets):
        put(COORD_BASE + COORD_STRIDE * k, xyz)
        if st.coord_rotations[k] or COORD_BASE + COORD_STRIDE * k + ROTATION in out:
            out[COORD_BASE + COORD_STRIDE * k + ROTATION] = float(st.coord_rotations[k])
    return out

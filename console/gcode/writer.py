"""Canonical blocks back to ngc text (machine units, absolute, G90.1 centres), for round-trip checks and export."""

from __future__ import annotations

import numpy as np

from console.gcode.arcs import PLANE_AXES, PLANE_OFFSETS
from console.gcode.canon import Kind

_PLANE_CODE = {17: "G17", 18: "G18", 19: "G19"}


def num(value: float) -> str:
    """Shortest decimal that reads back as exactly this float, never in exponent form."""
    return np.format_float_positional(float(value), unique=True, trim="-")


def write_ngc(blocks: np.ndarray, units: str) -> str:
    """One line per block; the decoder reads it back to the same blocks (offsets must be zero)."""
    out = ["G21" if units == "mm" else "G20", "G90 G90.1 G94"]
    plane = None
    for r in blocks:
        kind = Kind(int(r["kind"]))
        xyz = " ".join(f"{a}{num(v)}" for a, v in zip("XYZ", r["end"]))
        if kind == Kind.RAPID:
            out.append(f"G0 {xyz}")
        elif kind == Kind.LINE:
            out.append(f"G1 {xyz} F{num(r['feed'])}")
        elif kind == Kind.ARC:
            code = int(r["plane"])
            prefix = f"{_PLANE_CODE[code]} " if code != plane else ""
            plane = code
            l1, l2, _ = PLANE_OFFSETS[code * 10]
            a1, a2, _ = PLANE_AXES[code * 10]
            turns = f" P{int(r['turns'])}" if int(r["turns"]) != 1 else ""
            out.append(f"{prefix}{'G2' if r['direction'] < 0 else 'G3'} {xyz} {l1}{num(r['center'][a1])} "
                       f"{l2}{num(r['center'][a2])}{turns} F{num(r['feed'])}")
        elif kind == Kind.DWELL:
            out.append(f"G4 P{num(r['p'])}")
        elif kind == Kind.SPINDLE:
            d = int(r["direction"])
            out.append("M5" if d == 0 else f"S{num(r['p'])} {'M3' if d > 0 else 'M4'}")
        elif kind == Kind.COOLANT:
            out.append({0: "M9", 1: "M8", 2: "M7"}[int(r["p"])])
        elif kind == Kind.TOOL_CHANGE:
            out.append(f"T{int(r['p'])} M6")
        elif kind == Kind.PATH_MODE:
            tol = "".join(f" {k}{num(v)}" for k, v in zip("PQ", r["center"][:2]) if v >= 0)
            out.append(f"G{num(r['p'])}{tol}")
        elif kind in (Kind.STOP, Kind.OPTIONAL_STOP, Kind.END):
            out.append({Kind.STOP: "M0", Kind.OPTIONAL_STOP: "M1", Kind.END: "M2"}[kind])
    return "\n".join(out) + "\n"

"""Readable text of canonical blocks and diagnostics (golden files, debugging), like LinuxCNC's `rs274 -g`."""

from __future__ import annotations

from console.gcode.arcs import PLANE_AXES
from console.gcode.canon import Kind


def _xyz(v) -> str:
    return ", ".join(f"{float(c):.4f}" for c in v)


def format_block(r) -> str:
    kind = Kind(int(r["kind"]))
    line = int(r["line"])
    head = f"{line:5d} {kind.name}"
    if kind in (Kind.RAPID, Kind.LINE):
        return f"{head}({_xyz(r['end'])}) F{float(r['feed']):.4f}"
    if kind == Kind.ARC:
        plane = int(r["plane"]) * 10
        i1, i2, _ = PLANE_AXES[plane]
        centre = f"{float(r['center'][i1]):.4f}, {float(r['center'][i2]):.4f}"
        return (f"{head}({_xyz(r['end'])}) centre({centre}) G{plane // 10} "
                f"{'cw' if int(r['direction']) < 0 else 'ccw'} turns={int(r['turns'])} F{float(r['feed']):.4f}")
    if kind == Kind.SPINDLE:
        return f"{head}(S{float(r['p']):.1f} dir={int(r['direction'])})"
    if kind == Kind.OFFSETS:
        return f"{head}(G{float(r['p']):g} {_xyz(r['center'])})"
    if kind == Kind.TOOL_OFFSET:
        return f"{head}(T{int(r['p'])} {_xyz(r['center'])})"
    if kind in (Kind.DWELL, Kind.COOLANT, Kind.TOOL_CHANGE):
        return f"{head}({float(r['p']):g})"
    return head


def format_program(program) -> str:
    """Blocks, then errors and warnings, one per line (the golden files' format)."""
    out = [format_block(r) for r in program.blocks]
    out += [f"ERROR {e.line}:{e.col} {e.code} {e.message}" for e in program.errors]
    out += [f"WARNING {e.line}:{e.col} {e.code} {e.message}" for e in program.warnings]
    return "\n".join(out) + "\n"

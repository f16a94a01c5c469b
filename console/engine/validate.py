"""What the engine accepts from anyone: canonical blocks and axis parameters checked against the bounds table.

Every sender (the console's MDI, a wizard, a program load, a raw client) goes
through these checks in the engine, so a block the decoder would never write
is refused before it reaches the planner. A refusal names the block's line and
the reason; nothing moves.
"""

from __future__ import annotations

import numpy as np

from console.gcode.arcs import PLANE_AXES
from console.gcode.canon import Kind, Plane
from console.gcode.extents import geometry
from console.profile import AXES
from console.profile.bounds import AXIS_PARAMS, BOUNDS, unit_scale

LIMIT_EPS = 1e-9
FEED_KINDS = (Kind.RAPID, Kind.LINE, Kind.ARC)
COOLANT_CODES = (0, 1, 2)


class BlockRefused(ValueError):
    """The reason a block cannot be run (names the line)."""


def check_values(blocks: np.ndarray, profile) -> None:
    """Kinds, planes, directions and every number inside its bound (vectorised: cheap per chunk)."""
    if len(blocks) == 0:
        return
    scale = unit_scale(profile.units)
    kind = blocks["kind"].astype(np.int64)
    _first(kind > max(Kind), blocks, lambda r: f"unknown block kind {int(r['kind'])}")
    _first(~np.isin(blocks["plane"], [int(p) for p in Plane]), blocks, lambda r: f"unknown plane {int(r['plane'])}")
    _first(np.abs(blocks["direction"].astype(np.int64)) > 1, blocks,
           lambda r: f"direction {int(r['direction'])} (expected -1, 0 or 1)")
    for field in ("end", "center"):
        values = blocks[field]
        bad = ~np.isfinite(values).all(axis=1)
        _first(bad, blocks, lambda r, f=field: f"{f} is not a finite position: {list(r[f])}")
        _range(np.abs(values).max(axis=1), "block.position", scale, blocks, field)
    moves = np.isin(kind, [int(k) for k in FEED_KINDS])
    _range(blocks["feed"], "block.feed_per_min", scale, blocks, "feed", moves)
    arcs = kind == Kind.ARC
    _range(blocks["turns"].astype(np.float64), "block.arc_turns", 1.0, blocks, "arc turns", arcs)
    _range(blocks["p"], "block.dwell_s", 1.0, blocks, "dwell seconds", kind == Kind.DWELL)
    _range(blocks["p"], "block.spindle_rpm", 1.0, blocks, "spindle rpm", kind == Kind.SPINDLE)
    _range(blocks["p"], "block.tool", 1.0, blocks, "tool number", kind == Kind.TOOL_CHANGE)
    _first((kind == Kind.COOLANT) & ~np.isin(blocks["p"], COOLANT_CODES), blocks,
           lambda r: f"coolant code {r['p']:g} (expected 0, 1 or 2)")
    _first(~np.isfinite(blocks["p"]), blocks, lambda r: f"P value {r['p']} is not finite")
    if arcs.any():
        _arc_radius(blocks[arcs], profile)


def check_soft_limits(blocks: np.ndarray, profile, start) -> None:
    """Every move, arcs by their true extent (as verify measures them), inside the soft limits."""
    geo = geometry(blocks, start)
    check_boxes(geo.lo, geo.hi, geo.line, profile, start)


def check_run_limits(blocks: np.ndarray, first: int, boxes, profile, start) -> None:
    """A run from block `first` at `start`: the boxes of a loaded program (engine/program_boxes.py,
    measured as it loaded) hold for every move but the first, whose box depends on where the machine
    stands now."""
    j = boxes.first_move_at_or_after(first)
    if j >= boxes.moves:
        return
    row = boxes.move_row(j)
    head = geometry(blocks[row:row + 1], start)
    check_boxes(head.lo, head.hi, head.line, profile, start)
    boxes.check_from(j + 1, profile, start)


def limit_box(profile, start) -> tuple[np.ndarray, np.ndarray]:
    """(lowest, highest) point a move may reach from `start`, per axis: the soft limits, widened to
    where the machine stands when it stands beyond one (it may not go further out)."""
    lo = [min(profile.axes[n].soft_min, float(start[i])) - LIMIT_EPS for i, n in enumerate(AXES)]
    hi = [max(profile.axes[n].soft_max, float(start[i])) + LIMIT_EPS for i, n in enumerate(AXES)]
    return np.array(lo), np.array(hi)


def check_boxes(lo: np.ndarray, hi: np.ndarray, line: np.ndarray, profile, start) -> None:
    """Per-move boxes inside the soft limits; the refusal names the first move (in program order)
    that leaves them. A move may start outside (the machine sits beyond a limit, as homing can leave
    it): it may then not go further out than where it starts."""
    if len(lo) == 0:
        return
    unit = profile.unit_name
    lo_lim, hi_lim = limit_box(profile, start)
    first = None
    for i, name in enumerate(AXES):
        axis = profile.axes[name]
        for values, beyond, limit, word in ((lo[:, i], lo[:, i] < lo_lim[i], axis.soft_min, "below"),
                                            (hi[:, i], hi[:, i] > hi_lim[i], axis.soft_max, "above")):
            bad = np.flatnonzero(beyond)
            if len(bad) and (first is None or bad[0] < first[0]):
                k = int(bad[0])
                first = (k, f"line {int(line[k])}: {name.upper()} goes to {values[k]:.4f} {unit}, "
                            f"{word} the soft limit {limit:.4f} {unit}")
    if first is not None:
        raise BlockRefused(first[1])


def check_axis_params(params: dict, profile) -> dict:
    """set_axis values against the loader's bounds: {name: float}, or ValueError naming the first bad one."""
    scale = unit_scale(profile.units)
    out = {}
    for name, value in params.items():
        key = AXIS_PARAMS.get(name)
        if key is None:
            continue
        problem = BOUNDS[key].problem(value, scale)
        if problem:
            raise ValueError(f"{name}: {problem}")
        out[name] = float(value)
    return out


def _first(bad: np.ndarray, blocks: np.ndarray, reason) -> None:
    rows = np.flatnonzero(bad)
    if len(rows):
        rec = blocks[int(rows[0])]
        raise BlockRefused(f"line {int(rec['line'])}: {reason(rec)}")


def _range(values: np.ndarray, key: str, scale: float, blocks: np.ndarray, what: str, where=None) -> None:
    b = BOUNDS[key].kwargs(scale)
    bad = ~np.isfinite(values)
    if b["minval"] is not None:
        bad |= values < b["minval"]
    if b["maxval"] is not None:
        bad |= values > b["maxval"]
    if b["above"] is not None:
        bad |= values <= b["above"]
    if where is not None:
        bad &= where
    text = BOUNDS[key].text(scale)
    _first(bad, blocks, lambda r: f"{what} {_shown(r, what)} is out of range (expected {text})")


def _shown(rec, what: str) -> str:
    field = {"feed": "feed", "arc turns": "turns", "end": "end", "center": "center"}.get(what, "p")
    value = rec[field]
    return f"{value:g}" if np.ndim(value) == 0 else str([float(v) for v in value])


def _arc_radius(arcs: np.ndarray, profile) -> None:
    """An arc whose centre sits on its end point has no radius: the planner cannot draw it."""
    for plane10, (i1, i2, _) in PLANE_AXES.items():
        sel = arcs[arcs["plane"] == plane10 // 10]
        if not len(sel):
            continue
        r = np.hypot(sel["end"][:, i1] - sel["center"][:, i1], sel["end"][:, i2] - sel["center"][:, i2])
        _first(r < profile.blu / 2, sel, lambda rec: "arc has no radius (centre on its end point)")

"""Leadscrew pitch compensation as LinuxCNC COMP_FILE type 1: per-axis forward/reverse trims added to the servo reference."""

from __future__ import annotations

import math
from bisect import bisect_right

from console.profile.schema import AXES, PitchPoint

TRIM_RATE_FRACTION = 0.1     # the applied trim slews at most this fraction of the axis's max speed


def validate_pitch_map(rows, max_trim: float) -> tuple[PitchPoint, ...]:
    """The map as PitchPoints, or ValueError with the reason (row shape, increasing positions, finite, size)."""
    if rows is None:
        return ()
    try:
        rows = list(rows)
    except TypeError:
        raise ValueError(f"pitch_map must be a list of [position, forward, reverse] rows, got {rows!r}") from None
    out = []
    for k, row in enumerate(rows):
        if isinstance(row, PitchPoint):
            row = (row.pos, row.fwd, row.rev)
        if isinstance(row, (str, bytes)) or not hasattr(row, "__len__") or len(row) != 3:
            raise ValueError(f"pitch_map row {k}: expected [position, forward, reverse], got {row!r}")
        vals = []
        for v in row:
            if isinstance(v, bool):
                raise ValueError(f"pitch_map row {k}: {v!r} is not a number")
            try:
                f = float(v)
            except (TypeError, ValueError):
                raise ValueError(f"pitch_map row {k}: {v!r} is not a number") from None
            if not math.isfinite(f):
                raise ValueError(f"pitch_map row {k}: {v!r} is not finite")
            vals.append(f)
        if abs(vals[1]) > max_trim or abs(vals[2]) > max_trim:
            raise ValueError(f"pitch_map row {k}: a trim larger than {max_trim:g} (one leadscrew pitch) "
                             "is surely a wrong table")
        out.append(PitchPoint(*vals))
    for k in range(1, len(out)):
        if not out[k].pos > out[k - 1].pos:
            raise ValueError(f"pitch_map positions must increase strictly (row {k}: {out[k].pos:g} "
                             f"after {out[k - 1].pos:g})")
    return tuple(out)


def _interp(pos: list[float], col: list[float], x: float) -> float:
    """Linear between points, held at the end values outside (plain floats: this runs every sample)."""
    if x <= pos[0]:
        return col[0]
    if x >= pos[-1]:
        return col[-1]
    k = bisect_right(pos, x)
    x0, x1 = pos[k - 1], pos[k]
    return col[k - 1] + (col[k] - col[k - 1]) * (x - x0) / (x1 - x0)


class PitchComp:
    """Per-axis trims: interpolated in the commanded position, forward column moving +, reverse moving -.

    The direction is that of the commanded position's last change (held while
    still). The trim applies only to a homed axis (the map is in machine
    coordinates); the applied trim slews toward its target at a bounded rate,
    as LinuxCNC's backlash filter does, so a reversal, a new map or the end of
    homing never steps the servo reference.
    """

    def __init__(self, profile):
        self.tables: list[tuple[list[float], list[float], list[float]] | None] = [None, None, None]
        self.trim = [0.0, 0.0, 0.0]            # applied now (units), added to the reference
        self.direction = [1, 1, 1]
        self._last = [None, None, None]        # commanded position of the previous sample
        self.step_max = [0.0, 0.0, 0.0]        # largest change of the applied trim per sample
        from console.engine.faults import axis_max_feed
        for i, name in enumerate(AXES):
            ax = profile.axes[name]
            self.step_max[i] = TRIM_RATE_FRACTION * axis_max_feed(profile, ax) / 60.0 * profile.period_s
            try:
                points = validate_pitch_map(ax.pitch_map, ax.pitch)
            except ValueError as exc:
                raise ValueError(f"profile axes.{name}.{exc}") from None
            self.set_map(i, points)

    @property
    def active(self) -> bool:
        return any(t is not None for t in self.tables) or any(self.trim)

    def set_map(self, axis: int, points: tuple[PitchPoint, ...]) -> None:
        if not points:
            self.tables[axis] = None
            return
        self.tables[axis] = ([p.pos for p in points], [p.fwd for p in points], [p.rev for p in points])

    def target(self, axis: int, pos: float, homed: bool, direction: int) -> float:
        table = self.tables[axis]
        if table is None or not homed:
            return 0.0
        return _interp(table[0], table[1] if direction > 0 else table[2], pos)

    def follow(self, cmd_pos, homed) -> None:
        """One sample with the amps on: the direction from the command, then slew the trim to its target."""
        self._follow_direction(cmd_pos)
        trim, tables = self.trim, self.tables
        if tables[0] is None and tables[1] is None and tables[2] is None and not (trim[0] or trim[1] or trim[2]):
            return                                  # no map and nothing to slew: the usual machine
        last, direction = self._last, self.direction
        for i in range(3):
            if tables[i] is None and trim[i] == 0.0:
                continue
            want = self.target(i, last[i], homed[i], direction[i])
            step = self.step_max[i]
            d = want - trim[i]
            trim[i] = want if -step <= d <= step else trim[i] + (step if d > 0 else -step)

    def _follow_direction(self, cmd_pos) -> None:
        """The direction of each axis's last commanded change, written out for the three axes (every sample)."""
        last, direction = self._last, self.direction
        x0, x1, x2 = float(cmd_pos[0]), float(cmd_pos[1]), float(cmd_pos[2])
        p0, p1, p2 = last
        if p0 is not None and x0 != p0:
            direction[0] = 1 if x0 > p0 else -1
        if p1 is not None and x1 != p1:
            direction[1] = 1 if x1 > p1 else -1
        if p2 is not None and x2 != p2:
            direction[2] = 1 if x2 > p2 else -1
        last[0], last[1], last[2] = x0, x1, x2

    def seat(self, cmd_pos, homed) -> None:
        """Amps off: the trim is what the present position would get, at once (nothing follows a reference)."""
        for i in range(3):
            x = float(cmd_pos[i])
            self._last[i] = x
            self.trim[i] = self.target(i, x, homed[i], self.direction[i])

    def shift(self, axis: int, delta: float) -> None:
        """Homing re-seated the axis's counts: the commanded position moved with them (not a motion)."""
        if self._last[axis] is not None:
            self._last[axis] += delta

"""What verify measures of the blocks, chunk by chunk: extents, feed and rapid lengths, the first soft-limit hits.

add() takes the blocks in program order, in one array or in many (the streaming verify
hands each decoded chunk on and keeps only these sums); the results do not depend on how
the blocks were cut, but for the lengths' float sums (summed per chunk: within 1e-12).
"""

from __future__ import annotations

import numpy as np

from console.gcode.canon import Kind
from console.gcode.errors import GcodeError
from console.gcode.extents import geometry

AXIS_NAMES = ("X", "Y", "Z")
LIMIT_EPS = 1e-9


class Measure:
    def __init__(self, profile, units: str, start=(0.0, 0.0, 0.0)):
        self.profile = profile
        self.unit = "mm" if units == "mm" else "in"
        self.start = np.asarray(start, dtype=np.float64)
        self.pos = tuple(float(v) for v in start)
        self.lo = self.start.copy()
        self.hi = self.start.copy()
        self.feed_length = 0.0
        self.rapid_length = 0.0
        self.blocks = 0
        self.moves = 0
        self.hits: dict[tuple[int, str], GcodeError] = {}     # (axis, "above"/"below") -> its first move

    def add(self, blocks: np.ndarray) -> None:
        self.blocks += len(blocks)
        geo = geometry(blocks, self.pos)
        if not len(geo.kind):
            return
        self.moves += len(geo.kind)
        self.lo = np.minimum(self.lo, geo.lo.min(axis=0))
        self.hi = np.maximum(self.hi, geo.hi.max(axis=0))
        rapid = geo.kind == Kind.RAPID
        self.feed_length += float(geo.length[~rapid].sum())
        self.rapid_length += float(geo.length[rapid].sum())
        self._soft_limits(geo)
        moves = np.flatnonzero(blocks["kind"] <= int(Kind.ARC))
        self.pos = tuple(float(v) for v in blocks["end"][moves[-1]])

    def limit_warnings(self) -> list[GcodeError]:
        """One warning per axis side: the first move that leaves the soft limits (X above, X below, Y ...)."""
        return [self.hits[key] for key in sorted(self.hits, key=lambda k: (k[0], k[1] != "above"))]

    def _soft_limits(self, geo) -> None:
        unit = self.unit
        for a, name in enumerate(AXIS_NAMES):
            axis = self.profile.axes[name.lower()]
            for values, limit, beyond, word in ((geo.hi[:, a], axis.soft_max, np.greater, "above"),
                                                (geo.lo[:, a], axis.soft_min, np.less, "below")):
                if (a, word) in self.hits:
                    continue
                bad = np.flatnonzero(beyond(values, limit + (LIMIT_EPS if word == "above" else -LIMIT_EPS)))
                if len(bad):
                    i = int(bad[0])
                    self.hits[(a, word)] = GcodeError(
                        int(geo.line[i]), 1, "W005", f"{name} goes to {values[i]:.4f} {unit}, {word} the soft "
                        f"limit {limit:.4f} {unit} (machine coordinates, work offset applied)")

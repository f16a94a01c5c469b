"""Fixtures for the simulator tests: profiles, and a minimal reference generator standing in for a planner."""

import math

import numpy as np
import pytest

from console.gcode.canon import Block, Kind, blocks_to_array
from console.profile import load_profile


@pytest.fixture(scope="session")
def lc30a():
    return load_profile("lc30a")


class LineRefs:
    """Straight lines at constant feed with a trapezoid of the profile's accel (LINE blocks only)."""

    def __init__(self, profile, blocks, start):
        self.period_s = profile.period_s
        self.accel = profile.accel
        self.blocks = blocks
        self.here = np.array(start, dtype=float)
        self.ref = self.here.copy()
        self.path_ref = self.ref
        self.vel = np.zeros(3)
        self.acc = np.zeros(3)
        self.block_index = -1
        self._samples = []
        for i, b in enumerate(blocks):
            self._samples.extend(self._plan(i, b))
        self._k = 0

    def _plan(self, i, b):
        end = np.asarray(b["end"], dtype=float)
        d = end - self.here
        length = float(np.linalg.norm(d))
        u = d / length
        v = b["feed"] / 60.0
        t_acc = v / self.accel
        if v * t_acc > length:
            t_acc = math.sqrt(length / self.accel)
            v = self.accel * t_acc
        total = 2 * t_acc + (length - v * t_acc) / v
        n = int(math.ceil(total / self.period_s))
        out = []
        for k in range(1, n + 1):
            t = min(k * self.period_s, total)
            if t < t_acc:
                s, sv, sa = 0.5 * self.accel * t * t, self.accel * t, self.accel
            elif t < total - t_acc:
                s, sv, sa = 0.5 * v * t_acc + v * (t - t_acc), v, 0.0
            else:
                r = total - t
                s, sv, sa = length - 0.5 * self.accel * r * r, self.accel * r, -self.accel
            out.append((i, self.here + u * s, u * sv, u * sa))
        self.here = end
        return out

    def tick(self) -> bool:
        if self._k >= len(self._samples):
            self.vel = np.zeros(3)
            self.acc = np.zeros(3)
            return False
        self.block_index, self.ref, self.vel, self.acc = self._samples[self._k]
        self.path_ref = self.ref
        self._k += 1
        return True


def line_blocks(start, moves, feed_per_min):
    """LINE blocks from start through each (dx, dy, dz) in turn."""
    here = list(start)
    out = []
    for n, d in enumerate(moves, 1):
        here = [h + v for h, v in zip(here, d)]
        out.append(Block(Kind.LINE, n, end=tuple(here), feed=feed_per_min))
    return blocks_to_array(out)


@pytest.fixture
def line_refs():
    return LineRefs

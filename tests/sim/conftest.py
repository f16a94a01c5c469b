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
    """A stand-in planner: lines and full/partial arcs (XY/XZ/YZ) at constant feed, trapezoid of the
    profile's accel, no backlash compensation. vel/acc are exact derivatives of the reference."""

    PAIRS = {17: (0, 1), 18: (2, 0), 19: (1, 2)}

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

    def _geometry(self, b):
        """length and a function s -> (point, unit tangent, curvature vector)."""
        start = self.here.copy()
        end = np.asarray(b["end"], dtype=float)
        if int(b["kind"]) != 2:
            d = end - start
            length = float(np.linalg.norm(d))
            u = d / length
            return length, lambda s: (start + u * s, u, np.zeros(3))
        i, j = self.PAIRS[int(b["plane"])]
        c = np.asarray(b["center"], dtype=float)
        r = math.hypot(start[i] - c[i], start[j] - c[j])
        th0 = math.atan2(start[j] - c[j], start[i] - c[i])
        th1 = math.atan2(end[j] - c[j], end[i] - c[i])
        ccw = int(b["direction"]) > 0
        sweep = (th1 - th0) % (2 * math.pi) if ccw else (th0 - th1) % (2 * math.pi)
        sweep = sweep or 2 * math.pi
        sgn = 1.0 if ccw else -1.0

        def at(s):
            th = th0 + sgn * s / r
            p = start.copy()
            p[i], p[j] = c[i] + r * math.cos(th), c[j] + r * math.sin(th)
            t = np.zeros(3)
            t[i], t[j] = -sgn * math.sin(th), sgn * math.cos(th)
            k = np.zeros(3)
            k[i], k[j] = -math.cos(th) / r, -math.sin(th) / r
            return p, t, k
        return r * sweep, at

    def _plan(self, i, b):
        length, at = self._geometry(b)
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
            p, tan, curv = at(min(s, length))
            out.append((i, p, tan * sv, tan * sa + curv * sv * sv))
        self.here = np.asarray(b["end"], dtype=float).copy()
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

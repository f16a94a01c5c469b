"""Backlash compensation (seed §3.4.3): takeup moves with R0/R1/R2, and a ramped offset (LinuxCNC).

Sign convention (the seed's): at start-up the backlash is taken up in the positive
direction on every axis, so the motor-side offset is 0 while an axis last moved +
and -backlash once it has moved -. `ref = path_ref + offset`.
"""

from __future__ import annotations

import math


def offset_for(direction: int, backlash: float) -> float:
    """Motor-side offset that keeps the nut against the screw moving in `direction`."""
    return 0.0 if direction > 0 else -backlash


class TakeupTracker:
    """The seed's takeup routine: R2 -> R1 is the last motion of an axis, R1 -> R0 the next.

    The seed keeps three positions per axis and updates them only when the axis
    moved; what it compares is the sign of R1-R2 against the sign of R0-R1, so we
    keep exactly those signs (`last_dir`) and the offset they imply.
    """

    def __init__(self, backlash):
        self.backlash = tuple(float(b) for b in backlash)
        self.last_dir = [1, 1, 1]          # "taken up in the positive direction" initially
        self.offset = [0.0, 0.0, 0.0]

    def before_move(self, dirs_next, dirs_after=None):
        """Offsets (from, to) for a takeup before a move starting with `dirs_next`, or None.

        `dirs_after` is the first direction of each axis in the move after this one:
        an axis that stands still in this move but reverses in the next one is taken
        up now (the two-move look-ahead of Fig. 3.8: X/Y before the Z plunge).
        """
        new = list(self.offset)
        changed = False
        for i in range(3):
            if self.backlash[i] <= 0.0:
                continue
            d = dirs_next[i]
            if d == 0 and dirs_after is not None:
                d = dirs_after[i]
            if d != 0 and d != self.last_dir[i]:
                self.last_dir[i] = d
                new[i] = offset_for(d, self.backlash[i])
                changed = True
        if not changed:
            return None
        before, self.offset = tuple(self.offset), new
        return before, tuple(new)

    def after_move(self, dirs_end) -> None:
        """R2 <- R1 <- R0: remember the last direction of every axis that moved."""
        for i in range(3):
            if dirs_end[i] != 0:
                self.last_dir[i] = dirs_end[i]


def ramp_samples(backlash: float, speed_per_s: float, accel_per_s2: float, sample_hz: float) -> int:
    """Samples of the raised-cosine offset ramp for a full backlash within speed and accel limits."""
    if backlash <= 0.0:
        return 0
    # (1 - cos(pi x))/2 over t: peak speed pi/2 * b/t, peak accel pi^2/2 * b/t^2
    t_speed = math.pi * backlash / (2.0 * speed_per_s)
    t_accel = math.pi * math.sqrt(backlash / (2.0 * accel_per_s2))
    return max(1, math.ceil(max(t_speed, t_accel) * sample_hz - 1e-9))


class OffsetRamp:
    """Per-sample ramped offset on reversal (LinuxCNC's way): fixed-length raised-cosine ramps."""

    __slots__ = ("backlash", "n", "last_dir", "offset", "frm", "to", "k", "eps", "active")

    def __init__(self, backlash, n_samples, eps: float):
        self.backlash = tuple(float(b) for b in backlash)
        self.n = tuple(int(n) for n in n_samples)
        self.last_dir = [1, 1, 1]
        self.offset = [0.0, 0.0, 0.0]
        self.frm = [0.0, 0.0, 0.0]
        self.to = [0.0, 0.0, 0.0]
        self.k = [0, 0, 0]
        self.eps = eps                      # path steps smaller than this carry no direction
        self.active = 0                     # number of axes ramping

    def update(self, dx: float, dy: float, dz: float) -> None:
        """One sample: the path moved by (dx, dy, dz); advance every ramp one sample."""
        eps = self.eps
        for i, d in ((0, dx), (1, dy), (2, dz)):
            if self.backlash[i] <= 0.0:
                continue
            if d > eps or d < -eps:
                s = 1 if d > 0 else -1
                if s != self.last_dir[i]:
                    self.last_dir[i] = s
                    if self.k[i] == 0:
                        self.active += 1
                    self.frm[i] = self.offset[i]
                    self.to[i] = offset_for(s, self.backlash[i])
                    self.k[i] = 1
                    self._set(i)
                    continue
            if self.k[i]:
                self.k[i] += 1
                self._set(i)

    def _set(self, i: int) -> None:
        k, n = self.k[i], self.n[i]
        if k >= n:
            self.offset[i] = self.to[i]
            self.k[i] = 0
            self.active -= 1
        else:
            x = 0.5 - 0.5 * math.cos(math.pi * k / n)
            self.offset[i] = self.frm[i] + (self.to[i] - self.frm[i]) * x

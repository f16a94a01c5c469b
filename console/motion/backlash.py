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


def brake_samples(n: int) -> int:
    """Samples a ramp of n samples may need to brake the offset from any speed it reaches to rest."""
    # a raised cosine over n samples moves at most pi/2 b/n a sample and accelerates at most pi^2/2 b/n^2:
    # braking at that peak takes floor(n / pi) samples of motion and one at rest
    return math.floor(n / math.pi) + 1 if n > 0 else 0


def ramp_span(n: int) -> int:
    """Samples from a reversal to the end of its ramp, always (brake, ramp, hold): the tail stays countable."""
    return n + brake_samples(n) if n > 0 else 0


class OffsetRamp:
    """Per-sample ramped offset on reversal (LinuxCNC's way): raised-cosine ramps from rest.

    A ramp from rest takes n samples (ramp_samples) for any distance up to the backlash, so
    its speed and acceleration stay within the full ramp's peaks (pi/2 b/n, pi^2/2 b/n^2).
    A reversal while the offset still moves first brakes that motion to rest at that peak
    deceleration (steps v - peak, v - 2 peak, ..., then one at rest), then ramps from there: the
    offset's speed never steps and its acceleration stays within the peak (a restart from
    rest, as before, stepped the speed: Cereal's z take-up reached 1,705 mm/s^2). Braking at
    the peak from the ramp's speed stops within the backlash (the overshoot past
    b (1 - cos(pi x))/2 is at most b sin^2(pi x)/4), so the offset stays between 0 and -b.
    After the ramp the axis counts as active for what the brake did not take of brake_samples(n), so every
    reversal ends exactly ramp_span(n) samples later, whatever the offset was doing: the
    program's tail is counted from the last reversals alone (estimate._offset_tail).
    """

    __slots__ = ("backlash", "n", "span", "peak", "last_dir", "offset", "frm", "to", "phase", "left", "step",
                 "dv", "k", "eps", "active")

    def __init__(self, backlash, n_samples, eps: float):
        self.backlash = tuple(float(b) for b in backlash)
        self.n = tuple(int(n) for n in n_samples)
        self.span = tuple(ramp_span(n) for n in self.n)
        # the full ramp's peak acceleration per sample^2: the bound of every ramp and brake
        self.peak = tuple(0.5 * math.pi ** 2 * b / (n * n) if n > 0 else 0.0 for b, n in zip(self.backlash, self.n))
        self.last_dir = [1, 1, 1]
        self.offset = [0.0, 0.0, 0.0]
        self.frm = [0.0, 0.0, 0.0]
        self.to = [0.0, 0.0, 0.0]
        self.phase = [_IDLE, _IDLE, _IDLE]
        self.left = [0, 0, 0]               # samples left from this one to the end of the reversal's span
        self.k = [0, 0, 0]                  # samples of the raised cosine done
        self.step = [0.0, 0.0, 0.0]         # the offset's change in the last sample
        self.dv = [0.0, 0.0, 0.0]           # the brake's change of step per sample
        self.eps = eps                      # path steps smaller than this carry no direction
        self.active = 0                     # number of axes ramping, braking or holding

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
                    self.to[i] = offset_for(s, self.backlash[i])
                    self._reverse(i)
                    continue
            if self.phase[i] != _IDLE:
                self._advance(i)

    def _reverse(self, i: int) -> None:
        """A new target: ramp there from rest, or brake the offset's motion first."""
        v = 0.0
        if self.phase[i] == _IDLE:
            self.active += 1
        else:
            v = self.step[i]
        self.left[i] = self.span[i]
        if v != 0.0:
            self.phase[i], self.dv[i] = _BRAKE, math.copysign(self.peak[i], v)
        else:
            self.phase[i], self.frm[i], self.k[i] = _RAMP, self.offset[i], 0
        self._advance(i)

    def _advance(self, i: int) -> None:
        self.left[i] -= 1
        old = self.offset[i]
        phase = self.phase[i]
        if phase == _BRAKE:                              # steps v - peak, v - 2 peak, ..., then one at rest
            v = self.step[i] - self.dv[i]
            if v * self.dv[i] <= 0.0:
                v = 0.0
                self.phase[i], self.frm[i], self.k[i] = _RAMP, old, 0
            self.offset[i] = old + v
        elif phase == _RAMP:
            self.k[i] += 1
            k, n = self.k[i], self.n[i]
            if k >= n:
                self.offset[i] = self.to[i]
                self.phase[i] = phase = _HOLD
            else:
                x = 0.5 - 0.5 * math.cos(math.pi * k / n)
                self.offset[i] = self.frm[i] + (self.to[i] - self.frm[i]) * x
        self.step[i] = self.offset[i] - old
        if phase == _HOLD and self.left[i] <= 0:
            self.phase[i] = _IDLE
            self.active -= 1


_IDLE, _BRAKE, _RAMP, _HOLD = 0, 1, 2, 3

"""The seed's trapezoidal speed profile (§3.3.2, eqs 3.1-3.8), in BLU and samples.

Everything here is per sample: RATE in BLU/sample, ACL and DCL in BLU/sample^2,
DELTA in BLU. The speed during sample k (1-based) is the staircase that lies
*under* the ideal ramp (Fig. 3.6), which is where the seed's quantisation
AREA_quantized = 0.5*RATE per phase (eq. 3.5) comes from:

    acceleration  k = 1..n1:           v_k = (k-1)*ACL            (n1 = ceil(PT1))
    constant      k = n1+1..n1+n2:     v_k = RATE                 (n2 = floor(PT2))
    deceleration  j = 1..n3:           v   = RATE - j*DCLMOD'     (n3 = floor(PT3MOD))

and the position advances by v_k each sample, so the block is exactly
n1 + n2 + n3 samples long and sum(v_k) == DELTA (see docs/decisions.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

FEED_REDUCTION = 0.9        # §3.3.2: "reduces the feedrate to 90% of the present feedrate"
MAX_REDUCTIONS = 400        # 0.9^400 ~ 5e-19: any DELTA > 0 fits long before this
MIN_DELTA_BLU = 1e-9        # shorter moves are treated as no move at all
MIN_RATE_BLU = 1e-9         # slower than this is standing still (the planner crawls online)


@dataclass(frozen=True)
class Trapezoid:
    """One planned move: the seed's named quantities plus the integer sample counts."""

    delta_blu: float        # DELTA, eq. 3.10 (or the arc length)
    rate_blu: float         # RATE actually used (after any 90% reductions), BLU/sample
    acl_blu: float          # ACL, BLU/sample^2
    dcl_blu: float          # DCL, BLU/sample^2
    pt1: float              # eq. 3.1
    pt3: float              # eq. 3.1
    area1: float            # eq. 3.2
    area3: float            # eq. 3.2
    area2: float            # eq. 3.3 (with the quantised AREA1, see below)
    pt2: float              # eq. 3.4
    area3m: float           # eq. 3.6, plus the fractional remainder of PT2
    dclmod: float           # eq. 3.7
    pt3mod: float           # eq. 3.8
    dcl_last: float         # DCLMOD solved so the staircase with the scaled last step sums exactly
    n1: int                 # acceleration samples
    n2: int                 # constant-speed samples
    n3: int                 # deceleration samples (the last one is the scaled last sample)
    reductions: int         # how many times the feed was cut to 90%

    @property
    def samples(self) -> int:
        return self.n1 + self.n2 + self.n3

    def speed_blu(self, k: int) -> float:
        """Speed during sample k (1-based), BLU/sample: the staircase of the module docstring."""
        if k <= self.n1:
            return (k - 1) * self.acl_blu
        if k <= self.n1 + self.n2:
            return self.rate_blu
        j = k - self.n1 - self.n2
        return max(self.rate_blu - j * self.dcl_last, 0.0)

    def distance_blu(self, k: int) -> float:
        """Distance travelled after k samples (closed form, BLU)."""
        n1, n2 = self.n1, self.n2
        if k <= n1:
            return self.acl_blu * k * (k - 1) / 2.0
        s1 = self.acl_blu * n1 * (n1 - 1) / 2.0
        if k <= n1 + n2:
            return s1 + (k - n1) * self.rate_blu
        j = min(k - n1 - n2, self.n3)
        return s1 + n2 * self.rate_blu + j * self.rate_blu - self.dcl_last * j * (j + 1) / 2.0


def _phases(delta: float, rate: float, acl: float, dcl: float):
    """Eqs 3.1-3.4 for one RATE; returns (pt1, pt3, area1, area3, area2q, n1, s1)."""
    pt1 = rate / acl                                  # eq. 3.1
    pt3 = rate / dcl
    area1 = 0.5 * pt1 * rate                          # eq. 3.2
    area3 = 0.5 * pt3 * rate
    n1 = max(math.ceil(pt1 - 1e-9), 1)
    s1 = acl * n1 * (n1 - 1) / 2.0                    # the staircase under the ramp: AREA1 - 0.5*RATE
    # eq. 3.3 with the quantised areas: DELTA - (AREA1 - Aq) - (AREA3 + Aq); equal to
    # eq. 3.3 when PT1 is a whole number (the seed's 6..24 in/min at 1 in/s^2 and 150 Hz).
    area2 = delta - s1 - area3 - 0.5 * rate
    return pt1, pt3, area1, area3, area2, n1, s1


def plan(delta_blu: float, rate_blu: float, acl_blu: float, dcl_blu: float) -> Trapezoid | None:
    """Plan one move of DELTA BLU at RATE; None when the move is too short to be a move."""
    if delta_blu < MIN_DELTA_BLU or rate_blu < MIN_RATE_BLU:
        return None
    rate = rate_blu
    reductions = 0
    # AREA2 <= DELTA - RATE^2 (1/2ACL + 1/2DCL) (the staircase holds at least the ramp's
    # area less 0.5*RATE), so above this RATE the 90% cut is certain: skip evaluating it.
    certain = math.sqrt(delta_blu / (0.5 / acl_blu + 0.5 / dcl_blu)) * (1.0 + 1e-9)
    while rate > certain and reductions < MAX_REDUCTIONS:
        rate *= FEED_REDUCTION
        reductions += 1
    while True:
        pt1, pt3, area1, area3, area2, n1, s1 = _phases(delta_blu, rate, acl_blu, dcl_blu)
        if area2 >= 0.0 or reductions >= MAX_REDUCTIONS:
            break
        rate *= FEED_REDUCTION                        # §3.3.2: AREA2 negative -> 90% and recompute
        reductions += 1
    area2 = max(area2, 0.0)
    pt2 = area2 / rate                                # eq. 3.4
    n2 = int(math.floor(pt2 + 1e-12))
    remaining = delta_blu - s1 - n2 * rate            # what the deceleration must cover
    area3m = remaining + 0.5 * rate                   # eq. 3.6 (AREA3 + RATE, + PT2's fraction)
    dclmod = 0.5 * rate * rate / area3m               # eq. 3.7
    pt3mod = rate / dclmod                            # eq. 3.8
    n3 = max(int(math.floor(pt3mod + 1e-12)), 1)
    # The seed scales the last step by PT3MOD's fraction; with that staircase the sum
    # overshoots by DCLMOD*f*(1-f)/2. Solving sum_{j=1..n3}(RATE - j*d) = remaining for d
    # instead lands exactly, with d within 1/(4*n3*(n3+1)) of DCLMOD and never above DCL.
    dcl_last = 2.0 * (n3 * rate - remaining) / (n3 * (n3 + 1))
    return Trapezoid(delta_blu, rate, acl_blu, dcl_blu, pt1, pt3, area1, area3, area2, pt2,
                     area3m, dclmod, pt3mod, dcl_last, n1, n2, n3, reductions)


def rate_blu_per_sample(feed_per_min: float, period_s: float, blu: float) -> float:
    """Feed in units/min -> RATE in BLU/sample (the DPU's conversion, §3.3.2)."""
    return feed_per_min / 60.0 * period_s / blu


def accel_blu_per_sample2(accel_per_s2: float, period_s: float, blu: float) -> float:
    """Acceleration in units/s^2 -> ACL in BLU/sample^2."""
    return accel_per_s2 * period_s * period_s / blu

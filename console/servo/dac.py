"""DAC quantising and clipping: a controller output in DAC counts to the integer the DAC takes."""

from __future__ import annotations

import math


def quantise_dac(value_counts: float, max_counts: int) -> int:
    """Round to the nearest count (halves away from zero) and clip to +-max_counts.

    An 8-bit bipolar DAC takes -127..127 for +-10 V (seed §2.3.4); -128 is not
    used so the range is symmetric.
    """
    if value_counts != value_counts:      # NaN: never drive anything
        return 0
    if value_counts >= 0.0:
        q = math.floor(value_counts + 0.5)
    else:
        q = -math.floor(-value_counts + 0.5)
    if q > max_counts:
        return max_counts
    if q < -max_counts:
        return -max_counts
    return int(q)

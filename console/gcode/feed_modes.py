"""G93 inverse time, G94 units per minute, G95 units per revolution: the feed rate each move runs at, per minute.

The blocks carry units per minute whatever the mode: G95 multiplies F by S, G93 divides the move's length by the
time 1/F. As LinuxCNC (rs274 probed): every G93/G94/G95 word sets the feed to zero (F must be given again, even after G94 in G94), G93 needs
F on every feed move, G95 with S0 cannot feed, and canned cycles are refused in G93.
"""

from __future__ import annotations

import math

from console.gcode.arcs import PLANE_AXES, sweep_rad
from console.gcode.errors import BlockError

GROUP = 5
INVERSE, PER_MINUTE, PER_REV = 930, 940, 950


def set_mode_and_f(st, block, sc: float) -> None:
    """The block's G93/G94/G95, then its F (before S: G95's rate is fixed per move, after S)."""
    entry = block.g.get(GROUP)
    if entry is not None:                # even G94 in G94: LinuxCNC zeroes the feed on every G93/G94/G95
        st.feed_mode = entry[0]
        st.feed_per_min = st.feed_per_rev = 0.0
    st.inverse_f = None
    f = block.w.get("F")
    if f is None:
        return
    if st.feed_mode == PER_MINUTE:
        st.feed_per_min = f.value * sc
    elif st.feed_mode == PER_REV:
        st.feed_per_rev = f.value * sc
    else:
        st.inverse_f = f.value


def per_rev_rate(st) -> None:
    """G95: units per minute from units per revolution at the S in effect (after the block's S)."""
    if st.feed_mode == PER_REV:
        st.feed_per_min = st.feed_per_rev * st.speed_rpm


def check(st, block, name: str, col: int) -> None:
    """What a feed move needs in the mode in force (need_feed calls this first)."""
    if st.feed_mode == INVERSE and st.inverse_f is None:
        raise BlockError("E016", col, f"{name} in inverse time (G93) needs an F word on its own line: "
                                      "1/F minutes is how long the move takes")
    if st.feed_mode == INVERSE and st.inverse_f <= 0:
        raise BlockError("E016", block.col_of("F", col), f"{name} in inverse time (G93) with F0: it would never end")
    if st.feed_mode == PER_REV and st.speed_rpm <= 0 and st.feed_per_rev > 0:
        raise BlockError("E016", col, f"{name} in feed per revolution (G95) with spindle speed 0: give an S word")


def line_rate(st, start, end) -> float:
    """Units per minute of a straight feed move: G93's length x F, else the modal rate."""
    if st.feed_mode != INVERSE:
        return st.feed_per_min
    return max(math.dist(start, end), 1e-9) * st.inverse_f


def arc_rate(st, start, end, centre, clockwise: bool, turns: int) -> float:
    """Units per minute of an arc (helix length x F in G93)."""
    if st.feed_mode != INVERSE:
        return st.feed_per_min
    i1, i2, n = PLANE_AXES[st.plane]
    radius = math.hypot(start[i1] - centre[i1], start[i2] - centre[i2])
    sweep = sweep_rad(start[i1], start[i2], end[i1], end[i2], centre[i1], centre[i2], clockwise)
    sweep += 2.0 * math.pi * (turns - 1)
    return max(math.hypot(radius * sweep, end[n] - start[n]), 1e-9) * st.inverse_f

"""Speed along a move sample by sample when the operator intervenes (override, hold, abort).

The seed's trapezoid (trapezoid.py) is planned once per move; this is the online
counterpart: accelerate or decelerate toward a target speed by at most ACL/DCL a
sample, and never faster than the speed from which the rest of the move can
still be stopped exactly at its end with steps of DCL.
"""

from __future__ import annotations

import math


def stop_speed_blu(remaining_blu: float, dcl_blu: float) -> float:
    """Largest speed this sample so the remaining distance is stoppable in steps of DCL.

    After a sample at speed v the rest must hold the staircase v-D, v-2D, ..., so
    v + sum(max(v - jD, 0)) <= X. For q = floor(v/D) that sum is q*v - D*q*(q+1)/2,
    which inverts to v = (X + D*q*(q+1)/2) / (q+1) with D*q*(q+1)/2 <= X. Following
    this cap the speeds fall by exactly D a sample and the last one lands on the end.
    """
    if remaining_blu <= 0.0:
        return 0.0
    x = remaining_blu / dcl_blu
    q = int((math.sqrt(1.0 + 8.0 * x) - 1.0) * 0.5)
    if (q + 1) * (q + 2) * 0.5 <= x:       # guard the float floor near whole numbers
        q += 1
    elif q * (q + 1) * 0.5 > x:
        q -= 1
    return (remaining_blu + dcl_blu * q * (q + 1) * 0.5) / (q + 1)


def next_speed_blu(v: float, remaining_blu: float, target: float, acl: float, dcl: float) -> float:
    """The speed for the next sample, BLU/sample."""
    if v < target:
        w = v + acl
        if w > target:
            w = target
    else:
        w = v - dcl
        if w < target:
            w = target
    cap = stop_speed_blu(remaining_blu, dcl)
    if w > cap:
        w = cap
    return w if w > 0.0 else 0.0

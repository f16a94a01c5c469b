"""A small host loop (CLU on a ramped reference) run against any Card, for the serial-card tests."""

from __future__ import annotations

from console.servo.clu import Clu

MOVE_COUNTS = (2400, -1800, 600)      # x, y, z; with 12-bit counters x and y wrap


def closed_loop_move(card, profile, *, ramp_periods: int = 300, settle_periods: int = 150, readings=None):
    """Read/CLU/write once per period while the reference ramps by MOVE_COUNTS, then settles.

    Returns the CLU's final actual counts (unwrapped). `readings` (a list) receives every reading.
    """
    clu = Clu(profile)
    first = card.read()
    clu.reset(first.counters, [0, 0, 0])
    total = ramp_periods + settle_periods
    for k in range(total):
        reading = first if k == 0 else card.read()
        if readings is not None:
            readings.append(reading)
        frac = min(1.0, k / ramp_periods)
        ref = [m * frac for m in MOVE_COUNTS]
        dac = clu.update_list(reading.counters, ref)
        card.write(dac, True)
    last = card.read()
    if readings is not None:
        readings.append(last)
    clu.update_list(last.counters, MOVE_COUNTS)
    return [float(v) for v in clu.actual_counts]


def fast_homing(profile):
    """Homing that latches quickly (host side only: the card does not know homing speeds)."""
    import dataclasses
    axes = {n: dataclasses.replace(a, homing=dataclasses.replace(
        a.homing, latch_vel=12.0, search_vel=24.0 if a.homing.search_vel > 0 else -24.0))
        for n, a in profile.axes.items()}
    return dataclasses.replace(profile, axes=axes)

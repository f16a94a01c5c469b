"""Helpers of the serial-card tests: a tiny fake plant, a CLU host loop on a ramp, fast homing."""

from __future__ import annotations

import subprocess

from console.cards.base import CardReading, CardStatus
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
            readings.append(_copy(reading))
        frac = min(1.0, k / ramp_periods)
        ref = [m * frac for m in MOVE_COUNTS]
        dac = clu.update_list(reading.counters, ref)
        card.write(dac, True)
    last = card.read()
    if readings is not None:
        readings.append(_copy(last))
    clu.update_list(last.counters, MOVE_COUNTS)
    return [float(v) for v in clu.actual_counts]


def _copy(reading):
    """The SimCard refills one reading in place (issue 17): keep what it said then."""
    import copy
    return copy.deepcopy(reading)


def fast_homing(profile):
    """Homing that latches quickly (host side only: the card does not know homing speeds)."""
    import dataclasses
    axes = {n: dataclasses.replace(a, homing=dataclasses.replace(
        a.homing, latch_vel=12.0, search_vel=24.0 if a.homing.search_vel > 0 else -24.0))
        for n, a in profile.axes.items()}
    return dataclasses.replace(profile, axes=axes)


class FakePlant:
    """A Card whose axes integrate the DAC (counts per period = dac / 4); raw counters wrap at counter_bits."""

    name = "fake"

    def __init__(self, profile):
        self.mask = (1 << profile.counter_bits) - 1
        self.pos = [1000.0, 2000.0, 3000.0]
        self.armed = [False] * 3
        self.latched = [False] * 3
        self.writes = 0

    def open(self) -> None:
        pass

    def read(self) -> CardReading:
        return CardReading(counters=[int(p) & self.mask for p in self.pos],
                           index_latched=list(self.latched),
                           index_counts=[int(p) & self.mask if l else 0 for p, l in zip(self.pos, self.latched)],
                           table_pos=[p * 1e-4 for p in self.pos], status=CardStatus())

    def write(self, dac_counts, enable) -> None:
        self.writes += 1
        for a in range(3):
            if enable:
                self.pos[a] += dac_counts[a] / 4.0
            if self.armed[a] and int(self.pos[a]) % 100 == 0:
                self.latched[a], self.armed[a] = True, False

    def arm_index(self, axis: int) -> None:
        self.armed[axis], self.latched[axis] = True, False

    def close(self) -> None:
        pass


def stop_process(proc) -> None:
    """Terminate a child (an emulator), kill it if it will not go, close its pipes."""
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    for pipe in (proc.stdout, proc.stderr):
        if pipe is not None:
            pipe.close()

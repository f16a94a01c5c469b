"""The latency test (after LinuxCNC's latency-test): the bare clock and the full cycle side by side, a verdict."""

from __future__ import annotations

import multiprocessing as mp
import os
import time
from dataclasses import dataclass

import numpy as np

from console.engine.ipc import GC_COLLECTIONS, OVERRUNS, TIMING_DTYPE, TIMING_WRITTEN
from console.engine.keep_awake import keep_cpu_awake
from console.engine.rt import freeze_collector, setup_realtime, wait_until

HISTOGRAM_EDGES_US = (0, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, float("inf"))
# Verdict thresholds, as fractions of the sample period (docs/decisions.md "latency verdict")
FIT_FRACTION = 0.5          # worst lateness + worst CPU inside half the period: the PC closes the loops
CARD_FRACTION = 1.0         # p99.9 lateness inside one period: a card that closes its own loop can be fed


@dataclass
class Figures:
    p50_us: float
    p99_us: float
    p999_us: float
    max_us: float

    @classmethod
    def of(cls, values_us: np.ndarray) -> "Figures":
        p50, p99, p999 = np.percentile(values_us, [50, 99, 99.9])
        return cls(float(p50), float(p99), float(p999), float(values_us.max()))

    def to_json(self) -> dict:
        return {"p50_us": self.p50_us, "p99_us": self.p99_us, "p999_us": self.p999_us, "max_us": self.max_us}


def bare_clock_samples(rate_hz: float, seconds: float, out=None, keep_awake: bool = True) -> np.ndarray:
    """The clock alone, in its own process with the engine's real-time setup: lateness per wake-up (us)."""
    policy, _warning = setup_realtime()
    keeper, awake = keep_cpu_awake(keep_awake)
    policy += awake
    freeze_collector()
    period_s = 1.0 / rate_hz
    late = np.zeros(max(1, int(rate_hz * seconds)))
    deadline = time.perf_counter() + period_s
    for i in range(len(late)):
        late[i] = (wait_until(deadline) - deadline) * 1e6
        deadline += period_s
    keeper.stop()
    if out is not None:
        out.put((policy, late))
    return late


def run_bare_clock(rate_hz: float, seconds: float, keep_awake: bool = True) -> tuple[str, np.ndarray]:
    ctx = mp.get_context("spawn")
    out = ctx.Queue()
    proc = ctx.Process(target=bare_clock_samples, args=(rate_hz, seconds, out, keep_awake),
                       name="latency-bare-clock")
    proc.start()
    policy, late = out.get(timeout=seconds + 60.0)
    proc.join(5.0)
    return policy, late


def jog_back_and_forth(client, seconds: float, each=None) -> None:
    """Keep the cycle busy for `seconds`: x jogs, renewed every 50 ms, reversing each second."""
    direction, t0 = 1, time.monotonic()
    flip = t0 + 1.0
    while time.monotonic() - t0 < seconds:
        client.jog("x", direction)
        if time.monotonic() > flip:
            direction, flip = -direction, time.monotonic() + 1.0
        time.sleep(0.05)
        if each is not None:
            each(time.monotonic() - t0)


def run_cycle(profile, seconds: float, progress=None, keep_awake: bool = True) -> dict:
    """The engine process on the simulated card, x jogging back and forth; every sample's timing row.

    The client keeps its threads off the engine's CPU itself (off_cpu.py), as the console's does.
    "lateness" and "cpu" (us) as arrays; "rows": the whole timing rows (ipc.TIMING_DTYPE, with the phases).
    """
    from console.engine import connect
    client = connect(profile, "sim", virtual=False, keep_awake=keep_awake)
    rows, got = client.shm.rows, []
    try:
        client.estop_reset()
        client.machine_on()
        read = int(client.shm.ctrl[TIMING_WRITTEN])
        start_overruns = int(client.shm.ctrl[OVERRUNS])
        state = {"read": read}

        def each(elapsed_s):
            state["read"] = _collect(client.shm, state["read"], rows, got)
            if progress is not None:
                progress(elapsed_s)

        jog_back_and_forth(client, seconds, each)
        _collect(client.shm, state["read"], rows, got)
        overruns = int(client.shm.ctrl[OVERRUNS]) - start_overruns
        collections = int(client.shm.ctrl[GC_COLLECTIONS])
        status = client.status()
    finally:
        client.close()
    timing = np.concatenate(got) if got else np.zeros(1, TIMING_DTYPE)
    return {"lateness": timing["lateness_us"].astype(np.float64), "cpu": timing["cpu_us"].astype(np.float64),
            "rows": timing, "overruns": overruns, "policy": status.loop.policy, "fault": status.fault,
            "gc_collections": collections}


def _collect(shm, read: int, rows: int, got: list) -> int:
    """Rows written since `read` (the ring keeps `rows`; we poll often enough never to lose any)."""
    written = int(shm.ctrl[TIMING_WRITTEN])
    first = max(read, written - rows)
    if written > first:
        got.append(shm.timing[np.arange(first, written) % rows].copy())
    return written


def verdict(rate_hz: float, cycle: Figures, cpu: Figures, overruns: int) -> tuple[str, str]:
    """LinuxCNC's question: can this PC keep the period? Three answers, each with the numbers behind it."""
    period_us = 1e6 / rate_hz
    worst = cycle.max_us + cpu.max_us
    if overruns == 0 and worst <= FIT_FRACTION * period_us:
        return "fit", (f"worst lateness {cycle.max_us:.0f} us + worst cycle CPU {cpu.max_us:.0f} us = {worst:.0f} us "
                       f"is within half the {period_us:.0f} us period, no overruns: fit for {rate_hz:g} Hz with "
                       f"the PC closing the loops (simulated card)")
    if cycle.p999_us + cpu.p99_us <= CARD_FRACTION * period_us:
        return "needs a card that closes its own loop", (
            f"p99.9 lateness {cycle.p999_us:.0f} us + p99 CPU {cpu.p99_us:.0f} us fit in the {period_us:.0f} us "
            f"period, but the worst case ({worst:.0f} us, {overruns} overruns) does not fit in half of it: feed "
            f"setpoints to a card that closes its own position loop, or lower the rate")
    return "not fit", (f"p99.9 lateness {cycle.p999_us:.0f} us + p99 CPU {cpu.p99_us:.0f} us exceed the "
                       f"{period_us:.0f} us period: this PC cannot keep {rate_hz:g} Hz")


def histogram(values_us: np.ndarray) -> list[int]:
    counts, _ = np.histogram(values_us, bins=np.array(HISTOGRAM_EDGES_US))
    return counts.tolist()

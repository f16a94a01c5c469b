"""Engine loop figures on the real clock: 10 s at 150 Hz and at 1 kHz on the simulated card (quick: 2 s)."""

from __future__ import annotations

import dataclasses
import multiprocessing as mp
import os
import time

import numpy as np

from console.engine import connect
from console.engine.ipc import OVERRUNS
from console.engine.rt import bare_clock_lateness_us
from console.profile import load_profile

GOAL_1KHZ = "goal at 1 kHz: p99.9 lateness < 100 us, no overruns, CPU per sample < 100 us"
SEED = "seed (1988, 80286): the cycle used about half of its 6.7 ms period (~3300 us)"


def _measure(profile, seconds: float) -> dict:
    client = connect(profile, "sim", virtual=False)
    try:
        client.estop_reset()
        client.machine_on()
        direction, t_end = 1, time.monotonic() + seconds
        flip = time.monotonic() + 1.0
        while time.monotonic() < t_end:        # keep the cycle busy: jog x back and forth, renewed
            client.jog("x", direction)
            if time.monotonic() > flip:
                direction, flip = -direction, time.monotonic() + 1.0
            time.sleep(0.05)
        timing = client.shm.recent_timing()
        n = min(len(timing), int(seconds * profile.sample_hz))
        timing = timing[-n:]
        status = client.status()
        overruns = int(client.shm.ctrl[OVERRUNS])
    finally:
        client.close()
    late = timing["lateness_us"].astype(float)
    cpu = timing["cpu_us"].astype(float)
    return {"policy": status.loop.policy, "samples": n, "fault": status.fault,
            "late": np.percentile(late, [50, 99, 99.9]).tolist() + [float(late.max())],
            "overruns": overruns, "cpu": np.percentile(cpu, [50, 99]).tolist()}


def _virtual_cpu_us(profile, samples: int) -> float:
    """The same cycle on the virtual clock, for comparison: CPU per sample with no clock and no IPC."""
    client = connect(profile, virtual=True)
    client.estop_reset()
    client.machine_on()
    client.jog_increment("x", 1.0)
    t0 = time.process_time()
    client.cycles(samples)
    return (time.process_time() - t0) / samples * 1e6


def _bare_clock(hz: float, seconds: float) -> list[float]:
    """The peer: the same clock in its own real-time process, doing nothing but waking up."""
    ctx = mp.get_context("spawn")
    out = ctx.Queue()
    proc = ctx.Process(target=bare_clock_lateness_us, args=(hz, seconds, out))
    proc.start()
    figures = out.get(timeout=seconds + 30.0)
    proc.join(5.0)
    return figures


def run(quick: bool = False) -> None:
    base = load_profile("lc30a")
    seconds = 2.0 if quick else 10.0
    print(f"engine process on the simulated card, {seconds:g} s per rate, x jogging back and forth")
    print(f"{'rate':>7} {'lateness p50':>13} {'p99':>8} {'p99.9':>8} {'max':>8} {'overruns':>9} "
          f"{'cpu p50':>8} {'cpu p99':>8} {'virtual cpu':>12}  policy")
    for hz in (150.0, 1000.0):
        profile = dataclasses.replace(base, sample_hz=hz)
        m = _measure(profile, seconds)
        v = _virtual_cpu_us(profile, int(hz * min(seconds, 2.0)))
        p50, p99, p999, mx = m["late"]
        print(f"{hz:>5.0f}Hz {p50:>10.1f} us {p99:>5.1f} us {p999:>5.1f} us {mx:>5.1f} us {m['overruns']:>9d} "
              f"{m['cpu'][0]:>5.1f} us {m['cpu'][1]:>5.1f} us {v:>9.1f} us  {m['policy']}"
              + (f"  FAULT: {m['fault']}" if m["fault"] else ""))
        b50, b99, b999, bmax = _bare_clock(hz, seconds)
        print(f"{'':>7} {b50:>10.1f} us {b99:>5.1f} us {b999:>5.1f} us {bmax:>5.1f} us {'':>9} {'':>8} {'':>8} "
              f"{'':>12}  peer: the bare clock, no cycle (platform jitter)")
    print(f"load average while measuring: {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
    print(GOAL_1KHZ)
    print(SEED)


if __name__ == "__main__":
    run()

"""Engine loop figures on the real clock, per rate: lateness beside the bare clock's, CPU per sample and its phases."""

from __future__ import annotations

import dataclasses
import os
import sys
import time

import numpy as np

from console.engine import connect
from console.engine.latency import Figures, run_bare_clock, run_cycle
from console.engine.phases import PHASES
from console.profile import load_profile

# (rate, keep the CPU awake): the default at each rate, and at 1 kHz the CPU allowed to idle beside it
RUNS = ((150.0, True), (1000.0, True), (1000.0, False))
CARD_PHASES = ("read", "write")      # the card's own work (here the simulated plant) and the frame gap
CPU_P50_GOAL_US, CPU_P99_GOAL_US, LATENESS_RATIO_GOAL = 30.0, 60.0, 1.2
GOAL_1KHZ = (f"goals at 1 kHz: CPU per sample p50 < {CPU_P50_GOAL_US:g} us and p99 < {CPU_P99_GOAL_US:g} us; "
             f"lateness p99.9 <= {LATENESS_RATIO_GOAL:g}x the bare clock's; 0 overruns")


def clock_step_us(reads: int = 100_000) -> float:
    """What one clock read costs here: the spin's step, below which two latenesses cannot be told apart."""
    t0 = time.perf_counter()
    for _ in range(reads):
        time.perf_counter()
    return (time.perf_counter() - t0) / reads * 1e6


def goal_lines(cpu_us: np.ndarray, late: Figures, bare: Figures, overruns: int, step_us: float) -> list[str]:
    """Each 1 kHz goal against this run's figures: met or not, with the numbers."""
    c50, c99 = np.percentile(cpu_us, [50, 99])
    ratio = late.p999_us / bare.p999_us if bare.p999_us > 0 else float("inf")
    within_step = late.p999_us - bare.p999_us <= step_us
    lateness_met = ratio <= LATENESS_RATIO_GOAL or within_step
    why = (f"{ratio:.2f}x" + (f", {late.p999_us - bare.p999_us:.2f} us apart: within one clock read "
                                f"({step_us:.2f} us), the spin's step" if within_step and ratio > LATENESS_RATIO_GOAL
                                else ""))

    def verdict(ok: bool) -> str:
        return "met" if ok else "NOT met"

    return [f"  CPU per sample p50 {c50:.1f} us (goal < {CPU_P50_GOAL_US:g}): {verdict(c50 < CPU_P50_GOAL_US)}",
            f"  CPU per sample p99 {c99:.1f} us (goal < {CPU_P99_GOAL_US:g}): {verdict(c99 < CPU_P99_GOAL_US)}",
            f"  lateness p99.9 {late.p999_us:.2f} us against the bare clock's {bare.p999_us:.2f} us ({why}; goal "
            f"<= {LATENESS_RATIO_GOAL:g}x): {verdict(lateness_met)}",
            f"  overruns {overruns} (goal 0): {verdict(overruns == 0)}"]
SEED = "seed (1988, 80286): the cycle used about half of its 6.7 ms period (~3300 us)"


def _virtual(profile, samples: int) -> tuple[float, dict]:
    """The same cycle on the virtual clock, for comparison: CPU per sample with no clock and no IPC, then
    (a second run of as many samples, each phase kept) the phases' p50 in us."""
    client = connect(profile, virtual=True)
    try:
        client.estop_reset()
        client.machine_on()
        client.jog_increment("x", 1.0)
        t0 = time.process_time()
        client.cycles(samples)
        cpu_us = (time.process_time() - t0) / samples * 1e6
        kept: list = []

        def keep(eng):
            kept.append(list(eng.phase_ns))

        client.on_cycle = keep
        client.cycles(samples)
        return cpu_us, dict(zip(PHASES, (np.median(np.array(kept), axis=0) / 1e3).tolist()))
    finally:
        client.close()


def _us(values) -> str:
    return " ".join(f"{v:>8.1f}" for v in values)


def _print_rate(label: str, m: dict, bare: Figures, virtual_us: float, virtual_phases: dict,
                goals_step_us: float | None = None) -> None:
    late = Figures.of(m["lateness"])
    cpu = m["cpu"]
    ratio = late.p999_us / bare.p999_us if bare.p999_us > 0 else float("inf")
    print(f"\n{label}, {len(cpu)} samples, {m['policy']}"
          + (f"  FAULT: {m['fault']}" if m["fault"] else ""))
    print(f"  {'lateness (us)':<22}{'p50':>8} {'p99':>8} {'p99.9':>8} {'max':>8}")
    print(f"  {'engine':<22}{_us((late.p50_us, late.p99_us, late.p999_us, late.max_us))}"
          f"   overruns {m['overruns']}")
    print(f"  {'bare clock (peer)':<22}{_us((bare.p50_us, bare.p99_us, bare.p999_us, bare.max_us))}"
          f"   engine p99.9 / bare p99.9 = {ratio:.2f}")
    print(f"  {'CPU per sample (us)':<22}{'p50':>8} {'p99':>8} {'p99.9':>8} {'max':>8}   virtual clock p50")
    print(f"  {'whole sample':<22}{_us(np.percentile(cpu, [50, 99, 99.9]).tolist() + [cpu.max()])}"
          f"   {virtual_us:8.1f} (mean)")
    rows = m["rows"]
    for name in PHASES:
        ph = rows[f"{name}_ns"].astype(np.float64) / 1e3
        print(f"  {'  ' + name:<22}{_us(np.percentile(ph, [50, 99, 99.9]).tolist() + [ph.max()])}"
              + (f"   {virtual_phases[name]:8.1f}" if name != "publish" else "   (none: no IPC)"))
    own = sum(rows[f"{name}_ns"].astype(np.float64) for name in PHASES if name not in CARD_PHASES) / 1e3
    print(f"  {'  all but the card':<22}{_us(np.percentile(own, [50, 99, 99.9]).tolist() + [own.max()])}"
          f"   (without read and write, which are the simulated card's)")
    print(f"  garbage collections at idle points during the run: {m['gc_collections']}")
    if goals_step_us is not None:
        print("  the issue's goals in this run:")
        print("\n".join(goal_lines(cpu, late, bare, m["overruns"], goals_step_us)))


def run(quick: bool = False) -> None:
    base = load_profile("lc30a")
    seconds = 2.0 if quick else 10.0
    load0 = os.getloadavg()[0]
    step_us = clock_step_us()
    print(f"engine process on the simulated card ({base.name}), {seconds:g} s per rate, x jogging back and forth;"
          f" the peer: the bare clock (same real-time setup, no cycle) right after it")
    print(f"interpreter: CPython {sys.version.split()[0]} ({os.path.realpath(sys.executable)}; "
          f"`make bench ARGS=python` compares the ones on this PC)")
    for hz, keep_awake in RUNS:
        profile = dataclasses.replace(base, sample_hz=hz)
        m = run_cycle(profile, seconds, keep_awake=keep_awake)
        _policy, bare = run_bare_clock(hz, seconds, keep_awake=keep_awake)
        label = f"{hz:.0f} Hz" + ("" if keep_awake else " beside it: the same with keep_awake off (not the default)")
        _print_rate(label, m, Figures.of(bare), *_virtual(profile, int(hz * min(seconds, 2.0))),
                    goals_step_us=step_us if hz == 1000.0 else None)
    print(f"\nload average (1 min) before / after: {load0:.1f} / {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
    print(GOAL_1KHZ + " (checked under each 1 kHz run above)")
    print(SEED)


if __name__ == "__main__":
    run()

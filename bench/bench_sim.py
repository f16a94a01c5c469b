"""Simulation speed: the seed's Fig. 3.10 program on the simulated mill, as multiples of real time.

Runs the offline simulator (planner + CLU + SimCard on a virtual clock) on
lc30a (150 Hz) and bench-mill-mm (1 kHz, three axes); goal >= 50x real time
at 1 kHz. Also prints the per-sample cost of each piece the engine's 1 kHz
loop uses (budget < 100 us CPU per sample for everything), beside the
seed's own figure: its 80286 was about 50% busy at 150 Hz (§3.4), ~3.3 ms.
Speeds are from CPU time (process_time), so a busy machine does not skew
them; wall-clock figures are printed beside.
"""

from __future__ import annotations

import time
from pathlib import Path

from console.cards.sim import SimCard
from console.gcode import decode_file
from console.motion import Planner, PlannerState
from console.offline.runner import default_start, simulate
from console.profile import load_profile
from console.servo import Clu

PROGRAM = Path(__file__).resolve().parents[1] / "tests" / "data" / "fig3_10_logo.nc"
QUICK_S = 20.0              # --quick: simulate at most this long per profile
DIALECT = "rs274d"          # the SmartCAM post of Fig. 3.10, on both profiles


def run(quick: bool = False) -> None:
    print(f"program: {PROGRAM.name} (seed Fig. 3.10){'  [quick: first %g s]' % QUICK_S if quick else ''}")
    print(f"{'profile':<15}{'rate':>8}{'samples':>10}{'sim s':>9}{'cpu s':>8}{'wall s':>8}"
          f"{'x real (cpu)':>14}{'x real (wall)':>15}{'us/sample':>11}")
    for name in ("lc30a", "bench-mill-mm"):
        _program_speed(name, quick)
    print("\nper-sample cost, us CPU (engine budget: < 100 us for everything at 1 kHz; "
          "seed: ~3300 us of its 6667 us period on an 80286)")
    print(f"{'profile':<15}{'SimCard.read':>14}{'SimCard.write':>15}{'Clu.update':>12}{'Planner.tick':>14}{'sum':>8}")
    for name in ("lc30a", "bench-mill-mm"):
        _piece_costs(name, 5000 if quick else 50000)
    print("\ngoal: >= 50x real time at 1 kHz with three axes (bench-mill-mm row, cpu)")


def _blocks(profile):
    start = default_start(profile)
    return decode_file(PROGRAM, profile, DIALECT, start=start).blocks, start


def _program_speed(name: str, quick: bool) -> None:
    profile = load_profile(name)
    blocks, start = _blocks(profile)
    cpu0, wall0 = time.process_time(), time.perf_counter()
    res = simulate(profile, blocks, start=start, estimate=False, dialect=DIALECT,
                   max_sim_s=QUICK_S if quick else 24 * 3600.0)
    cpu, wall = time.process_time() - cpu0, time.perf_counter() - wall0
    print(f"{name:<15}{profile.sample_hz:>6.0f}Hz{res.samples:>10}{res.sim_time_s:>9.1f}{cpu:>8.2f}{wall:>8.2f}"
          f"{res.sim_time_s / cpu:>13.0f}x{res.sim_time_s / wall:>14.0f}x{cpu / res.samples * 1e6:>11.1f}")


def _piece_costs(name: str, n: int) -> None:
    profile = load_profile(name)
    card, clu = SimCard(profile), Clu(profile)
    reading = card.read()
    clu.reset(reading.counters, card.power_on_counts())
    ref = [float(c) + 3.0 for c in card.power_on_counts()]
    read = _per_call(card.read, n)
    write = _per_call(lambda: card.write([3, -2, 1], True), n)
    update = _per_call(lambda: clu.update_list(reading.counters, ref), n)
    tick = _planner_tick(profile, n)
    print(f"{name:<15}{read:>14.2f}{write:>15.2f}{update:>12.2f}{tick:>14.2f}{read + write + update + tick:>8.2f}")


def _per_call(fn, n: int) -> float:
    t0 = time.process_time()
    for _ in range(n):
        fn()
    return (time.process_time() - t0) / n * 1e6


def _planner_tick(profile, n: int) -> float:
    blocks, start = _blocks(profile)
    planner = Planner(profile, blocks, start, dialect=DIALECT)
    done = 0
    t0 = time.process_time()
    while done < n and planner.tick():
        if planner.state is PlannerState.STOPPED:
            planner.resume()
        planner.ref_tuple
        done += 1
    return (time.process_time() - t0) / max(done, 1) * 1e6


if __name__ == "__main__":
    run()

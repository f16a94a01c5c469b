"""Planner throughput (samples/s) and estimate speed on a generated 100,000-line program."""

from __future__ import annotations

import math
import time

from console.gcode.canon import Block, Kind, Plane, blocks_to_array
from console.motion import Planner, estimate_time_s
from console.motion.chord import profile_chord_bound
from console.profile import load_profile


def make_program(n_lines: int, size: float, feed: float, seed: int = 1) -> "np.ndarray":
    """A pocket-like program: short lines and arcs zig-zagging inside a size x size square."""
    import random
    rnd = random.Random(seed)
    blocks, pos = [], [0.0, 0.0, 0.0]
    step = size / 50.0
    for n in range(1, n_lines + 1):
        if n % 5 == 0:
            r = step * (0.5 + rnd.random())
            cx, cy = pos[0] + r, pos[1]
            th = rnd.uniform(-math.pi, math.pi)
            end = (cx + r * math.cos(th), cy + r * math.sin(th), pos[2])
            blocks.append(Block(Kind.ARC, n, end=end, center=(cx, cy, 0.0), plane=Plane.XY,
                                direction=rnd.choice((-1, 1)), turns=1, feed=feed))
        else:
            end = (min(max(pos[0] + rnd.uniform(-step, step), 0.0), size),
                   min(max(pos[1] + rnd.uniform(-step, step), 0.0), size),
                   pos[2] if n % 7 else -rnd.uniform(0, step))
            blocks.append(Block(Kind.LINE, n, end=end, feed=feed))
        pos = list(blocks[-1].end)
    return blocks_to_array(blocks)


def _measure(name: str, n_lines: int, size: float, feed: float) -> None:
    prof = load_profile(name)
    blocks = make_program(n_lines, size, feed)
    t0 = time.process_time()
    est = estimate_time_s(prof, blocks, (0.0, 0.0, 0.0))
    t_est = time.process_time() - t0
    pl = Planner(prof, blocks, (0.0, 0.0, 0.0))
    tick = pl.tick
    t0 = time.process_time()
    n = 0
    while tick():
        n += 1
    dt = time.process_time() - t0          # CPU time: the machine may be shared
    # per-tick cost where blocks change (the next trapezoid is planned inside a tick)
    pl = Planner(prof, blocks[: min(2000, n_lines)], (0.0, 0.0, 0.0))
    times, change, clock = [], [], time.perf_counter
    last, prev_dt, since, fetch = -1, 0.0, 0, {1: [], 2: []}
    while True:
        a = clock()
        more = pl.tick()
        dt_tick = clock() - a
        times.append(dt_tick)
        since += 1
        if pl.block_index != last:          # the tick before finished a block and started this one
            change.append(prev_dt)
            last, since = pl.block_index, 0
        elif since in (1, 2):               # samples 2 and 3 of a move prepare the next block
            fetch[since].append(dt_tick)
        prev_dt = dt_tick
        if not more:
            break
    times.sort()
    change.sort()
    p99, p999 = times[int(0.99 * len(times))], times[int(0.999 * len(times))]
    chg = change[len(change) // 2]
    pre = [sorted(f)[len(f) // 2] if f else 0.0 for f in fetch.values()]
    cb = profile_chord_bound(prof)
    print(f"{name:14s} {prof.sample_hz:6.0f} Hz  {n_lines:7d} lines  {n:9d} samples  "
          f"{n / dt:10.0f} samples/s  {dt / n * 1e6:6.2f} us/sample  tick p99 {p99 * 1e6:.1f} us "
          f"p99.9 {p999 * 1e6:.1f} us max {times[-1] * 1e6:.0f} us, block-change tick median {chg * 1e6:.1f} us, "
          f"prefetch ticks median {pre[0] * 1e6:.1f} + {pre[1] * 1e6:.1f} us "
          f"(wall clock)  "
          f"backlash={prof.backlash_mode}")
    print(f"{'':14s} estimate_time_s {est:9.1f} s program time in {t_est:.2f} s CPU "
          f"({t_est / n_lines * 1e6:.1f} us/line), samples match: {round(est * prof.sample_hz) == n}")
    print(f"{'':14s} chord bound at {cb.feed_per_min:g} {prof.unit_name}/min: segment {cb.segment_len:.5f} "
          f"{prof.unit_name}, error < 1 BLU above r = {cb.min_radius_seed:.4f} (seed's tangent step), "
          f"{cb.min_radius_chord:.4f} (our chords)")


def run(quick: bool = False) -> None:
    n = 5_000 if quick else 100_000
    print(f"planner throughput on a generated {n}-line program (lines + arcs, 20% arcs)")
    _measure("lc30a", n, 2.0, 18.0)              # moves of ~0.04 in: ~100 samples each at 150 Hz
    _measure("bench-mill-mm", n, 50.0, 3000.0)   # moves of ~1 mm: ~50 samples each at 1 kHz


if __name__ == "__main__":
    import sys
    run(quick="--quick" in sys.argv)

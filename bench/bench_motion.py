"""Planner throughput (samples/s), estimate speed, and continuous contouring (issue 13): stellabee1, a polygon."""

from __future__ import annotations

import dataclasses
import math
import time
from pathlib import Path

import numpy as np

from console.gcode.canon import Block, Kind, Plane, blocks_to_array
from console.motion import Planner, estimate_time_s
from console.motion.breakdown import breakdown
from console.motion.chord import profile_chord_bound
from console.motion.estimate import count_samples
from console.motion.lower_bound import corner_bound_s, lower_bound_s
from console.offline.reference import path_deviation, planner_figures
from console.profile import load_profile

STELLABEE = (Path(__file__).resolve().parents[2] / "shared" / "corpus" / "linuxcnc" / "tests" / "trajectory-planner"
             / "circular-arcs" / "nc_files" / "performance" / "stellabee1.ngc")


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


def _measure(name: str, n_lines: int, size: float, feed: float, mode: str | None = None) -> None:
    prof = load_profile(name)
    if mode is not None:
        prof = dataclasses.replace(prof, path_mode=mode)
        name = f"{name} {mode}"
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
          f"({t_est / n_lines * 1e6:.1f} us/line), samples {round(est * prof.sample_hz)} vs the planner's {n} "
          f"({100 * (est * prof.sample_hz / n - 1):+.3f}%)")
    print(f"{'':14s} chord bound at {cb.feed_per_min:g} {prof.unit_name}/min: segment {cb.segment_len:.5f} "
          f"{prof.unit_name}, error < 1 BLU above r = {cb.min_radius_seed:.4f} (seed's tangent step), "
          f"{cb.min_radius_chord:.4f} (our chords)")


def _without_path_modes(blocks):
    return blocks[blocks["kind"] != int(Kind.PATH_MODE)]


def stellabee(quick: bool) -> None:
    """stellabee1.ngc on bench-mill-mm: G61.1 and G64 estimates beside the no-acceleration lower bound."""
    from console.gcode import decode_file
    prof = load_profile("bench-mill-mm")
    start = tuple(prof.sim.axes[a].start for a in "xyz")
    if not STELLABEE.is_file():
        print(f"stellabee1.ngc not found at {STELLABEE}: skipped")
        return
    blocks = decode_file(STELLABEE, prof, start=start).blocks
    if quick:
        blocks = blocks[:3000]
    exact = dataclasses.replace(prof, path_mode="G61.1")
    t0 = time.process_time()
    t_exact = estimate_time_s(exact, _without_path_modes(blocks), start)
    c_exact = time.process_time() - t0
    t0 = time.process_time()
    t_blend = estimate_time_s(prof, blocks, start)          # the program's G64 (no P): the profile's tolerance
    c_blend = time.process_time() - t0
    bound = lower_bound_s(prof, blocks, start)
    corner = corner_bound_s(prof, blocks, start)
    print(f"stellabee1.ngc on bench-mill-mm ({len(blocks)} blocks{', first 3000' if quick else ''}): "
          f"lower bound sum(length / min(F, limits)) {bound:.1f} s")
    print(f"  corner-aware bound {corner:7.1f} s = {corner / bound:5.2f}x the bound: no path within "
          f"P{prof.path_tolerance:g} at the axes' accelerations is faster (physics; the rest of a planner's "
          f"time above it is the planner's, or the bound's looseness)")
    print(f"  G61.1 estimate {t_exact:9.1f} s = {t_exact / bound:5.2f}x the bound   ({c_exact:.1f} s CPU)")
    print(f"  G64 P{prof.path_tolerance:g} estimate {t_blend:7.1f} s = {t_blend / bound:5.2f}x the bound, "
          f"{t_blend / corner:5.2f}x the corner-aware bound   ({c_blend:.1f} s CPU, junction speeds; goal 1.3x)")
    t0 = time.process_time()
    t_run = count_samples(prof, blocks, start) * prof.period_s     # the planner itself, sample by sample
    c_run = time.process_time() - t0
    print(f"  G64 P{prof.path_tolerance:g} planner  {t_run:7.1f} s: the estimate is {100 * (t_blend / t_run - 1):+.2f}% "
          f"off ({c_run:.1f} s CPU)")
    time_breakdown(prof, blocks, start, bound)
    for q in (0.02, 0.05, 0.1):             # G64 Q: LinuxCNC's naive-CAM merge (the profile's Q is 0)
        qprof = dataclasses.replace(prof, naive_cam_tolerance=q)
        t_q = estimate_time_s(qprof, blocks, start)
        c_q = corner_bound_s(qprof, blocks, start)
        print(f"  G64 P{prof.path_tolerance:g} Q{q:g} estimate {t_q:7.1f} s = {t_q / bound:5.2f}x the bound "
              f"(corner-aware bound within P + Q {c_q:.1f} s: below the issue's bound, as a path that may "
              f"cut each corner by P + Q is shorter than the programmed one)")


def time_breakdown(prof, blocks, start, bound: float) -> None:
    """Where the G64 time goes (motion/breakdown.py): the planner, its margins, the optimum of its pieces, the caps."""
    t0 = time.process_time()
    b = breakdown(prof, blocks, start)
    cpu = time.process_time() - t0
    if b is None:
        return
    plan, rest = b["planned_s"], b["other_s"]
    print(f"  where the G64 time goes (the estimate's pieces: lines, corner blends, programmed arcs; "
          f"{b['runs']} run(s) from rest to rest, {b['kinks']} sharp junctions, {b['kinks_next_to_arcs']} of them "
          f"next to an arc; {cpu:.1f} s CPU):")
    steps = [("as planned (the estimate)", plan),
             ("without the planner's margins (braking at 100%, not 90%; no staircase term)", b["no_margins_s"]),
             ("time-optimal on the same pieces at the full limits (v^2/r and speed change on one circle, "
              "unlimited look-ahead): the best this blending allows", b["optimal_s"]),
             ("the same optimum if the sharp junctions cost nothing (the corners next to arcs blended)",
              b["optimal_no_kinks_s"]),
             ("every piece at its speed cap, unlimited acceleration", b["at_caps_s"])]
    for name, t in steps:
        print(f"    {t + rest:9.1f} s = {(t + rest) / bound:5.2f}x the bound, {t / plan:6.3f} of the plan: {name}")
    for name, t in b["caps_s"].items():
        print(f"    {'':9s}   caps set by {name}: {t:.1f} s")
    print(f"    {rest:9.1f} s outside the blended runs (G61.1 moves, takeups, dwells)")


def polygon(n_sides: int = 360, radius: float = 50.0, feed: float = 1000.0):
    """A circle of n_sides lines at `feed` on bench-mill-mm in G64 with the profile's tolerance."""
    prof = load_profile("bench-mill-mm")
    c = (150.0, 100.0, -20.0)
    pts = [(c[0] + radius * math.cos(2 * math.pi * k / n_sides), c[1] + radius * math.sin(2 * math.pi * k / n_sides),
            c[2]) for k in range(n_sides + 1)]
    blocks = blocks_to_array([Block(Kind.LINE, k + 1, end=p, feed=feed) for k, p in enumerate(pts[1:])])
    for mode in ("G61.1", "G64"):
        pr = dataclasses.replace(prof, path_mode=mode)
        pl = Planner(pr, blocks, pts[0])
        path, idx, feeds = [], [], []
        while pl.tick():
            path.append(pl.path_ref_tuple), idx.append(pl.block_index), feeds.append(pl.feed_per_min)
        path = np.array(path)
        dev = path_deviation(blocks, pts[0], np.array(idx), path)
        held = np.array(feeds[len(feeds) // 10: -len(feeds) // 10])
        tol = f" P{pr.path_tolerance:g}" if mode == "G64" else ""
        print(f"  {n_sides}-gon r={radius:g} mm F{feed:g} {mode}{tol}: {pl.samples * pr.period_s:7.2f} s "
              f"(path {2 * radius * math.sin(math.pi / n_sides) * n_sides / feed * 60:.2f} s at F), "
              f"path deviation {dev:.4f} mm, speed held {held.min():7.1f}..{held.max():.1f} mm/min")


def corpus(quick: bool) -> None:
    """LinuxCNC's trajectory-planner programs the decoder accepts, one line each: deviation vs P + Q, axis limits."""
    from console.gcode import decode_file
    from console.offline.axis_limits import axis_acceleration_limits, axis_velocity_limits
    prof = load_profile("bench-mill-mm")
    start = tuple(prof.sim.axes[a].start for a in "xyz")
    root = STELLABEE.parents[1]
    files = sorted(root.rglob("*.ngc"))
    files = [f for f in files if f.stat().st_size < (5_000 if quick else 1_000_000)]   # stellabee1: above
    vel, acc = axis_velocity_limits(prof), axis_acceleration_limits(prof)
    ran, refused, bad = 0, [], 0
    t0 = time.process_time()
    print(f"  {'program':52s} {'P + Q':>6s} {'deviation':>9s} {'dev/tol':>7s} {'vel/lim':>7s} {'acc/lim':>7s} "
          f"{'time s':>8s}  verdict")
    for f in files:
        name = str(f.relative_to(root))
        prog = decode_file(f, prof, start=start)
        if prog.errors:
            refused.append(f"{name} (line {prog.errors[0].line}: {prog.errors[0].message})")
            continue
        got = planner_figures(prof, prog.blocks, start, limit_samples=2_000_000)
        ran += 1
        tol, dev = got["tolerance"], got["max_path_deviation"]
        v_ratio = max(got["path_velocity"][a] / vel[a] for a in "xyz")
        a_ratio = max(got["path_acceleration"][a] / acc[a] for a in "xyz")
        ok = dev <= tol + 1e-9 and v_ratio <= 1 + 1e-6 and a_ratio <= 1 + 1e-6
        bad += not ok
        ratio = f"{dev / tol:7.3f}" if tol > 0 else f"{'G61.1':>7s}"
        print(f"  {name:52s} {tol:6.3f} {dev:9.5f} {ratio} {v_ratio:7.3f} {a_ratio:7.3f} "
              f"{got['samples'] * prof.period_s:8.2f}  {'ok' if ok else 'OUTSIDE'}")
    print(f"trajectory-planner corpus ({len(files)} files under {'5 kB' if quick else '1 MB'}, bench-mill-mm, "
          f"P + Q the program's own or the profile's): {ran} ran, {len(refused)} refused by the decoder, "
          f"{bad} outside P + Q or an axis limit (path velocity and acceleration), "
          f"{time.process_time() - t0:.0f} s CPU")
    for line in refused:
        print(f"  refused: {line}")


def run(quick: bool = False) -> None:
    n = 5_000 if quick else 100_000
    print(f"planner throughput on a generated {n}-line program (lines + arcs, 20% arcs)")
    _measure("lc30a", n, 2.0, 18.0)              # moves of ~0.04 in: ~100 samples each at 150 Hz
    _measure("bench-mill-mm", n, 50.0, 3000.0, "G61.1")   # moves of ~1 mm: ~50 samples each at 1 kHz
    _measure("bench-mill-mm", n, 50.0, 3000.0, "G64")     # the same blended: per-sample cost beside it
    print("continuous contouring (issue 13)")
    stellabee(quick)
    polygon()
    corpus(quick)


def stellabee_breakdown(quick: bool) -> None:
    """Only the breakdown of stellabee1's G64 time (no planner run): `python bench/bench_motion.py breakdown`."""
    from console.gcode import decode_file
    prof = load_profile("bench-mill-mm")
    start = tuple(prof.sim.axes[a].start for a in "xyz")
    blocks = decode_file(STELLABEE, prof, start=start).blocks
    if quick:
        blocks = blocks[:3000]
    bound = lower_bound_s(prof, blocks, start)
    print(f"stellabee1.ngc on bench-mill-mm: lower bound {bound:.1f} s, corner-aware bound "
          f"{corner_bound_s(prof, blocks, start):.1f} s")
    time_breakdown(prof, blocks, start, bound)


PARTS = {"stellabee": stellabee, "breakdown": stellabee_breakdown, "polygon": lambda quick: polygon(), "corpus": corpus}

if __name__ == "__main__":
    import sys
    parts = [a for a in sys.argv[1:] if a in PARTS]     # e.g. `python bench/bench_motion.py corpus`
    for part in parts:
        PARTS[part](quick="--quick" in sys.argv)
    if not parts:
        run(quick="--quick" in sys.argv)

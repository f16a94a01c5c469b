"""Run-time estimate: the planner's samples, counted exactly (exact stop) or from junction speeds (blended)."""

from __future__ import annotations

import numpy as np

from console.gcode.canon import Kind
from console.motion import ops as O
from console.motion.backlash import offset_for, ramp_span
from console.motion.estimate_fast import dwell_samples, fast_count
from console.motion.path import end_dirs_of
from console.motion.stream import MotionParams, OpStream, as_block_array


def estimate_time_s(profile, blocks, start=(0, 0, 0), dialect=None) -> float:
    """Seconds an uninterrupted run takes: samples the planner produces times the period.

    Exact for a program in G61.1 only; with any blended move (G61/G64) the look-ahead's
    time from its junction speeds (estimate_blend.py: within a stated tolerance of the
    planner's samples, without running it). `count_samples` is always exact.
    """
    p = MotionParams(profile, dialect)
    blocks = as_block_array(blocks)
    if len(blocks) and blends(p, blocks):
        from console.motion.estimate_blend import blended_samples   # imported when a program blends
        start = tuple(float(v) for v in start)
        return round(blended_samples(p, blocks, start)) * profile.period_s
    return count_samples(profile, blocks, start, dialect) * profile.period_s


def count_samples(profile, blocks, start=(0.0, 0.0, 0.0), dialect=None, *, fast: bool = True) -> int:
    """Samples an uninterrupted run produces (M0/M1 waits excluded), without stepping them."""
    p = MotionParams(profile, dialect)
    blocks = as_block_array(blocks)
    start = tuple(float(v) for v in start)
    if blends(p, blocks):
        return _planner_count(p, blocks, start)
    got = fast_count(p, blocks, start) if fast and len(blocks) else None
    if got is None:
        total, info = _scalar_count(p, blocks, start)
    else:
        total, info = got
    if p.offset_ramps and len(info[0]):
        total += _offset_tail(p, blocks, info, total)
    return total


def blends(params, blocks) -> bool:
    """Does any move of the program run in G61 or G64 (a look-ahead run rather than trapezoids)?"""
    modes = blocks["p"][blocks["kind"] == int(Kind.PATH_MODE)]
    return params.path_mode != 0 or bool(np.any(np.round(modes * 10) != 611))


def _planner_count(p, blocks, start) -> int:
    """Blended runs: the planner's own samples (the look-ahead's queue depends on the samples run)."""
    from console.motion.planner import Planner, PlannerState
    need = (max(ramp_span(n) for n in p.ramp_samples()) if p.offset_ramps else 0) + 2
    blocks, skipped = _short_dwells(blocks, need, p.sample_hz)      # a dwell ends every look-ahead run
    planner = Planner(p.profile, blocks, start, dialect=p.dialect)
    tick = planner.tick
    stopped = (PlannerState.STOPPED, PlannerState.STEP_WAIT)
    while tick():
        if planner.state in stopped:
            planner.resume()
    return planner.samples + skipped


def _scalar_count(p, blocks, start):
    """The planner's own op stream, block by block (any program)."""
    stream = OpStream(p, blocks, start)
    acl, dcl = p.acl_blu, p.dcl_blu
    total = 0
    idx, starts, after, dirs = [], [], [], []
    while True:
        pos, i = stream.pos, stream.i
        ops = stream.next_ops()
        if ops is None:
            break
        moved = None
        for op in ops:
            if op.kind == O.MOVE or op.kind == O.TAKEUP:
                trap = op.trap(acl, dcl)
                if trap is not None:
                    total += trap.samples
                if op.kind == O.MOVE:
                    moved = op
            elif op.kind == O.DWELL:
                total += op.samples
        if moved is not None:
            path = getattr(moved.path, "parent", moved.path)     # an arc cut at reversals: the whole arc
            idx.append(i), starts.append(pos), after.append(total), dirs.append(end_dirs_of(path))
    return total, (np.array(idx, dtype=np.int64), np.array(starts).reshape(-1, 3),
                   np.array(after, dtype=np.int64), np.array(dirs, dtype=np.int64).reshape(-1, 3))


def _offset_tail(p, blocks, info, total) -> int:
    """Samples the offset ramps still need after the last move: replay the program's tail.

    Every ramp lasts a fixed number of samples from the reversal that starts it (ramp_span), so
    only the last reversal of each axis matters: replay enough of the last blocks
    to contain any ramp still running at the end, from the directions before them.
    """
    from console.motion.planner import Planner, PlannerState
    idx, starts, after, dirs = info
    need = max(ramp_span(n) for n in p.ramp_samples()) + 2
    k = len(idx) - 1
    while k > 0 and total - after[k - 1] < need:
        k -= 1
    before = int(after[k - 1]) if k > 0 else 0
    last = [1, 1, 1]
    for a in range(3):
        nz = np.nonzero(dirs[:k, a])[0]
        if len(nz):
            last[a] = int(dirs[nz[-1], a])
    first = int(idx[k - 1]) + 1 if k > 0 else 0      # dwells between the two are in the replay
    tail, skipped = _short_dwells(blocks[first:], need, p.sample_hz)
    planner = Planner(p.profile, tail, tuple(starts[k]), dialect=p.dialect)
    ramp = planner._ramp
    ramp.last_dir = last
    ramp.offset = [offset_for(d, b) for d, b in zip(last, p.backlash)]
    planner._cx, planner._cy, planner._cz = ramp.offset
    while planner.tick():
        if planner.state in (PlannerState.STOPPED, PlannerState.STEP_WAIT):
            planner.resume()
    return before + planner.samples + skipped - total


def _short_dwells(blocks, need: int, sample_hz: float):
    """(blocks, samples cut): dwells longer than `need` samples cut to `need` for the replay.

    A ramp lasts fewer than `need` samples and none starts while the machine stands, so
    the rest of a long dwell only adds its own samples: counted, not walked.
    """
    kinds = blocks["kind"]
    ends = np.nonzero(kinds == int(Kind.END))[0]
    dwells = np.nonzero(kinds[:ends[0] if len(ends) else len(kinds)] == int(Kind.DWELL))[0]   # M2 ends the run
    lengths = [dwell_samples(float(blocks["p"][i]), sample_hz) for i in dwells]
    long = [(i, n) for i, n in zip(dwells, lengths) if n > need]
    if not long:
        return blocks, 0
    blocks = blocks.copy()
    for i, _ in long:
        blocks["p"][i] = need / sample_hz
    return blocks, sum(n - need for _, n in long)

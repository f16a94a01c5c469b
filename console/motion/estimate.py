"""Run-time estimate: counts exactly the samples the planner will produce (moves, takeups, dwells)."""

from __future__ import annotations

from console.motion import ops as O
from console.motion.stream import MotionParams, OpStream


def count_samples(profile, blocks, start=(0.0, 0.0, 0.0), dialect=None) -> int:
    """Samples an uninterrupted run produces (M0/M1 waits excluded), without stepping them."""
    p = MotionParams(profile, dialect)
    stream = OpStream(p, blocks, start)
    acl, dcl = p.acl_blu, p.dcl_blu
    total = 0
    marks = []                     # (samples so far, block index, start position) per motion block
    while True:
        pos = stream.pos
        i = stream.i
        ops = stream.next_ops()
        if ops is None:
            break
        moved = False
        for op in ops:
            if op.kind == O.MOVE or op.kind == O.TAKEUP:
                trap = op.trap(acl, dcl)
                if trap is not None:
                    total += trap.samples
                    moved = moved or op.kind == O.MOVE
            elif op.kind == O.DWELL:
                total += op.samples
        if moved:
            marks.append((total, i, pos))
    if p.mode == "offset" and marks:
        total += _offset_tail(profile, blocks, p, marks, total, dialect)
    return total


def estimate_time_s(profile, blocks, start=(0, 0, 0), dialect=None) -> float:
    """Seconds an uninterrupted run takes: samples the planner produces times the period."""
    return count_samples(profile, blocks, start, dialect) * profile.period_s


def _offset_tail(profile, blocks, p, marks, total, dialect) -> int:
    """Samples the offset ramps still need after the last move: replay the program's tail."""
    from console.motion.backlash import ramp_samples
    from console.motion.planner import Planner
    speed = profile.backlash_takeup_feed / 60.0
    accel = min(profile.accel, profile.decel)
    need = max(ramp_samples(b, speed, accel, p.sample_hz) for b in p.backlash) + 2
    # the first motion block of a suffix holding at least `need` samples
    k = len(marks) - 1
    while k > 0 and total - marks[k - 1][0] < need:
        k -= 1
    first = marks[k][1]
    before = marks[k - 1][0] if k > 0 else 0
    planner = Planner(profile, blocks[first:], marks[k][2], dialect=dialect)
    if planner._ramp is None:
        return 0
    planner._ramp.last_dir = _dirs_before(p, blocks, first, marks[0][2] if k == 0 else None, marks, k)
    planner._ramp.offset = [0.0 if d > 0 else -b for d, b in zip(planner._ramp.last_dir, p.backlash)]
    planner._cx, planner._cy, planner._cz = planner._ramp.offset
    planner.set_optional_stop(True)
    while planner.tick():
        if planner.state in (planner.state.STOPPED, planner.state.STEP_WAIT):
            planner.resume()
    return before + planner.samples - total


def _dirs_before(p, blocks, first, start0, marks, k):
    """Last direction of each axis before block `first` (the seed's start: all +)."""
    dirs = [1, 1, 1]
    if k == 0:
        return dirs
    # walk the motion blocks before `first` from the last one back until every axis is known
    from console.motion.path import path_of
    known = [False, False, False]
    for m in range(k - 1, -1, -1):
        _, j, pos = marks[m]
        b = blocks[j]
        path = path_of(int(b["kind"]), pos, tuple(float(v) for v in b["end"]), b["center"],
                       int(b["plane"]), int(b["direction"]), int(b["turns"]))
        d_end = _end_dirs(path)
        for a in range(3):
            if not known[a] and d_end[a] != 0:
                dirs[a], known[a] = d_end[a], True
        if all(known):
            break
    return dirs


def _end_dirs(path):
    """Direction of each axis's last motion in a path (an arc's last quadrant piece)."""
    if hasattr(path, "quadrant_splits"):
        cuts = path.quadrant_splits()
        u0 = cuts[-1] if cuts else 0.0
        d0, d1 = path.axis_dirs(u0, 1.0)
        # an axis whose tangent vanishes at the very end still moved before it
        return tuple(e if e != 0 else s for s, e in zip(d0, d1))
    return path.axis_dirs()[1]

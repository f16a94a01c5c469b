"""A client keeps its threads off the CPU its real-time engine is pinned to (the part of isolcpus a client can do)."""

from __future__ import annotations

import os
from contextlib import contextmanager


_before: set[int] | None = None     # this process's CPUs before the block pinned it (None: not pinned now)


def unpin(child_pid: int) -> None:
    """A child this process just spawned gets the CPUs we had before we kept off the engine's.

    A child inherits the affinity of the thread that spawned it: the UI's verify, prediction and
    latency-test children would otherwise share the UI's CPUs and leave the engine's CPU, where a
    SCHED_IDLE keeper and a mostly idle engine leave room, to the keeper. Nothing when not pinned.
    """
    if _before is None:
        return
    try:
        os.sched_setaffinity(child_pid, _before)
    except OSError:
        pass                         # it ended already


@contextmanager
def off_the_cpu_of(pid: int):
    """Every thread of this process on the CPUs the process `pid` is not pinned to, for the block.

    A client's thread woken on the engine's CPU costs the engine an interrupt there (the wake-up's
    reschedule IPI) even when SCHED_FIFO keeps the CPU: a few us of lateness if it lands in the spin
    before a deadline. LinuxCNC keeps its real-time CPU to itself (isolcpus); this is the part of that
    a client can do. Nothing changes when the engine may run on every CPU we may (not pinned, or one CPU).
    """
    try:
        others = os.sched_getaffinity(0) - os.sched_getaffinity(pid)
    except (AttributeError, OSError):
        others = set()
    global _before
    saved = {}
    outer = _before
    if others:
        _before = os.sched_getaffinity(0) if outer is None else outer
        for tid in _threads():
            try:
                cpus = os.sched_getaffinity(tid)
                os.sched_setaffinity(tid, others)
                saved[tid] = cpus
            except OSError:
                pass                 # a thread that ended meanwhile
    try:
        yield others
    finally:
        _before = outer
        for tid, cpus in saved.items():
            try:
                os.sched_setaffinity(tid, cpus)
            except OSError:
                pass


def _threads() -> list[int]:
    try:
        return [int(t) for t in os.listdir("/proc/self/task")]
    except OSError:
        return [0]

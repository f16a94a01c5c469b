"""Issue 20: an engine takes the CPU with the fewest real-time threads, not always the last one."""

import os

from console.engine import rt

FIFO, OTHER = os.SCHED_FIFO, os.SCHED_OTHER


def test_the_cpu_other_engines_crowd_is_avoided_and_ties_go_to_the_last():
    assert rt.least_crowded_cpu([0, 1], []) == 1
    assert rt.least_crowded_cpu([0, 1], [(FIFO, 1), (OTHER, 0), (OTHER, 0)]) == 0   # normal threads do not count
    assert rt.least_crowded_cpu([0, 1, 2, 3], [(FIFO, 3), (os.SCHED_RR, 2), (FIFO, 0)]) == 1
    assert rt.least_crowded_cpu([2, 3], [(FIFO, 0), (FIFO, 0), (FIFO, 3)]) == 2     # only the allowed ones


def test_this_machines_threads_are_read_and_the_choice_is_an_allowed_cpu():
    threads = list(rt._realtime_threads())
    assert threads and all(isinstance(p, int) and isinstance(c, int) for p, c in threads)
    cpus = sorted(os.sched_getaffinity(0))
    assert rt.least_crowded_cpu(cpus, threads) in cpus

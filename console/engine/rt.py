"""Real-time setup and the sample clock: SCHED_FIFO + CPU affinity when permitted, sleep then spin."""

from __future__ import annotations

import ctypes
import gc
import glob
import os
import time

import numpy as np

from console.engine.api import LoopStats

SPIN_S = 0.0003          # sleep until this long before the deadline, then spin (timer wake-up jitter)
FIFO_PRIORITY = 50


def setup_realtime(cpu: int | None = None, priority: int = FIFO_PRIORITY) -> tuple[str, str]:
    """Try SCHED_FIFO and pin to one CPU. Returns (policy, warning); warning is "" when all was granted."""
    problems = []
    try:
        cpus = sorted(os.sched_getaffinity(0))
        chosen = least_crowded_cpu(cpus, _realtime_threads()) if cpu is None else cpu
        os.sched_setaffinity(0, {chosen})
        pinned = f", cpu {chosen}"
    except (AttributeError, OSError, ValueError) as exc:
        pinned = ""
        problems.append(f"no CPU affinity ({exc})")
    _set_timer_slack_ns(1)
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
        policy = f"SCHED_FIFO {priority}{pinned}"
    except (AttributeError, OSError) as exc:
        problems.append(f"SCHED_FIFO not permitted ({exc}); running at normal priority")
        policy = f"normal{pinned}"
    warning = "; ".join(problems)
    return (policy if not warning else f"{policy} (warning: {warning})"), warning


def least_crowded_cpu(cpus: list[int], threads) -> int:
    """The allowed CPU with the fewest real-time threads on it now; ties go to the last CPU.

    threads: (policy, cpu) of every thread. SCHED_FIFO does not time-slice equal priorities: an
    engine on a CPU with other engines (or cards) busy there waits for them (issue 20: 35-80 ms
    stalls with every engine on the last CPU; none above 8 ms on the other one under the same load).
    """
    crowd = {c: 0 for c in cpus}
    for policy, on_cpu in threads:
        if policy in (os.SCHED_FIFO, os.SCHED_RR) and on_cpu in crowd:
            crowd[on_cpu] += 1
    return min(reversed(cpus), key=lambda c: crowd[c])


PF_KTHREAD = 0x00200000      # kernel threads (per-CPU migration, irq threads) are on every CPU alike


def _realtime_threads():
    """(policy, cpu) of every user thread, from /proc/*/task/*/stat (fields 41, 39; flags 9)."""
    for stat in glob.glob("/proc/[0-9]*/task/[0-9]*/stat"):
        try:
            with open(stat) as f:
                fields = f.read().rsplit(")", 1)[1].split()
            if not int(fields[6]) & PF_KTHREAD:
                yield int(fields[38]), int(fields[36])
        except (OSError, IndexError, ValueError):
            continue


def leave_realtime() -> None:
    """Back to normal priority: the interpreter's teardown is a long CPU burst that, at SCHED_FIFO,
    would hold off every other real-time task on this CPU (other engines, the pty's hand-off)."""
    try:
        os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
    except (AttributeError, OSError):
        pass


def _set_timer_slack_ns(ns: int) -> None:
    """Linux PR_SET_TIMERSLACK: wake from sleep on time rather than up to 50 us late."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(29, ctypes.c_ulong(ns), 0, 0, 0)
    except (OSError, AttributeError):
        pass


MCL_CURRENT, MCL_FUTURE, MCL_ONFAULT = 1, 2, 4


def lock_memory() -> str:
    """mlockall: no page of the engine is paged out or faulted in during the loop. "" when locked, else why not.

    MCL_FUTURE too only when nothing caps the locked memory (root, or RLIMIT_MEMLOCK unlimited): under
    a cap, a later allocation past it would fail, which is worse than a page fault.
    """
    try:
        import resource
        soft, _hard = resource.getrlimit(resource.RLIMIT_MEMLOCK)
        uncapped = os.geteuid() == 0 or soft == resource.RLIM_INFINITY
        libc = ctypes.CDLL(None, use_errno=True)
        # Future pages locked as they fault in (MCL_ONFAULT), not at allocation: with MCL_FUTURE alone a
        # program's block array was faulted in whole inside one command (200,000 blocks: 23.5 ms, issue 20).
        if libc.mlockall(MCL_CURRENT) != 0 or (uncapped and libc.mlockall(MCL_FUTURE | MCL_ONFAULT) != 0
                                                and libc.mlockall(MCL_CURRENT | MCL_FUTURE) != 0):
            err = ctypes.get_errno()
            limit = "unlimited" if soft == resource.RLIM_INFINITY else f"{soft // 1024} KiB"
            return f"mlockall not permitted ({os.strerror(err)}; RLIMIT_MEMLOCK {limit})"
        return "" if uncapped else "memory locked as it is now (RLIMIT_MEMLOCK caps it: not future pages)"
    except (OSError, AttributeError, ImportError, ValueError) as exc:
        return f"mlockall not available ({exc})"


def freeze_collector() -> None:
    """Collect once, move survivors out of the collector's sight, and switch it off for the loop."""
    gc.collect()
    gc.freeze()
    gc.disable()


class IdleCollector:
    """The garbage collector, run by the loop only where a sample has slack (never inside the cycle).

    The default collector runs whenever enough containers were allocated, in
    whatever sample that happens. Here the loop asks after its work: a
    generation is collected once its count passes the interpreter's own
    threshold, and only with more than `slack_fraction` of the period left.
    A steady-state cycle allocates nothing that survives, so the counts stay
    put and nothing runs; commands and events may leave garbage, collected here.
    """

    def __init__(self, period_s: float, slack_fraction: float = 0.5):
        self.slack_s = slack_fraction * period_s
        self.thresholds = gc.get_threshold()
        self.collections = 0
        self.longest_s = 0.0

    def maybe_collect(self, now_s: float, deadline_s: float, clock=time.perf_counter) -> bool:
        if deadline_s - now_s < self.slack_s:
            return False
        count0, count1, count2 = gc.get_count()
        t0, t1, t2 = self.thresholds
        if count0 < t0:
            return False
        generation = 2 if count2 >= t2 else (1 if count1 >= t1 else 0)
        start = clock()
        gc.collect(generation)
        self.longest_s = max(self.longest_s, clock() - start)
        self.collections += 1
        return True


def wait_until(deadline_s: float, clock=time.perf_counter) -> float:
    """Sleep until shortly before the deadline, then spin; returns the clock at wake-up."""
    remaining = deadline_s - clock()
    if remaining > SPIN_S:
        time.sleep(remaining - SPIN_S)
    now = clock()
    while now < deadline_s:
        now = clock()
    return now


def loop_stats(timing: np.ndarray, rate_hz: float, policy: str, overruns: int) -> LoopStats:
    """Percentiles of the recent timing rows (client side: the engine only records)."""
    if len(timing) == 0:
        return LoopStats(rate_hz=rate_hz, policy=policy, overruns=overruns)
    late = timing["lateness_us"].astype(np.float64)
    cpu = timing["cpu_us"].astype(np.float64)
    p50, p99, p999 = np.percentile(late, [50, 99, 99.9])
    c50, c99 = np.percentile(cpu, [50, 99])
    return LoopStats(rate_hz=rate_hz, policy=policy, lateness_p50_us=float(p50), lateness_p99_us=float(p99),
                     lateness_max_us=float(late.max()), lateness_p999_us=float(p999), overruns=overruns,
                     cpu_p50_us=float(c50), cpu_p99_us=float(c99))

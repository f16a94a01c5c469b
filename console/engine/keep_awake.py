"""Keep the engine's CPU out of its idle state: a SCHED_IDLE spinner beside the engine (LinuxCNC's idle=poll).

Between samples the engine sleeps. With nothing else to run, the CPU then
halts (on a virtual machine: the vCPU leaves the physical core), and the next
sample starts on cold caches: the same cycle cost 2-3x its virtual-clock CPU
in the real process (issue 17: 61.6 against 30.0 us at 1 kHz). LinuxCNC's
answer is to keep the CPU from idling (the `idle=poll` boot option, C-states
off in the firmware). A program cannot set those, but it can give its CPU
something to do that never delays anyone: a process at SCHED_IDLE, pinned to
the engine's CPU, spinning. SCHED_IDLE runs only when nothing else wants the
CPU, and the engine (SCHED_FIFO) preempts it at once. The price is that CPU
shows busy (and draws power) while the engine runs; `keep_awake=False` turns it off.
"""

from __future__ import annotations

import os
import signal
import sys

PROCESS_NAME = "mc-keep-awake"
# The spinner itself: dies with its parent (PR_SET_PDEATHSIG), names itself for top/ps, then spins.
_SPINNER = (
    "import ctypes, os, sys\n"
    "libc = ctypes.CDLL(None)\n"
    "libc.prctl(1, 9, 0, 0, 0)\n"                               # PR_SET_PDEATHSIG, SIGKILL
    "if os.getppid() != int(sys.argv[1]): sys.exit(0)\n"        # the parent died before the prctl
    "os.sched_setscheduler(0, os.SCHED_IDLE, os.sched_param(0))\n"
    f"libc.prctl(15, b'{PROCESS_NAME}', 0, 0, 0)\n"             # PR_SET_NAME
    "while True: pass\n"
)


class KeepAwake:
    """The spinner process (`pid`), or why there is none (`reason`)."""

    def __init__(self, pid: int | None, reason: str):
        self.pid = pid
        self.reason = reason

    def stop(self) -> None:
        if self.pid is None:
            return
        try:
            os.kill(self.pid, signal.SIGKILL)
            os.waitpid(self.pid, 0)        # SIGKILL cannot be caught: this returns at once
        except (ChildProcessError, ProcessLookupError):
            pass
        self.pid = None


def start_keep_awake() -> KeepAwake:
    """A spinner on this process's CPU, at SCHED_IDLE once its interpreter is up.

    Only for a process pinned to one CPU (the engine after setup_realtime): unpinned, there is no
    one CPU to keep awake. The spinner inherits the affinity; it is spawned at SCHED_OTHER
    (posix_spawn's scheduler attribute: glibc refuses SCHED_IDLE there), so it never runs at the
    engine's SCHED_FIFO, not even for the interpreter's start-up, and sets SCHED_IDLE itself.
    """
    try:
        cpus = os.sched_getaffinity(0)
    except (AttributeError, OSError) as exc:
        return KeepAwake(None, f"no CPU affinity ({exc})")
    if len(cpus) != 1:
        return KeepAwake(None, "not pinned to one CPU")
    if not hasattr(os, "SCHED_IDLE"):
        return KeepAwake(None, "SCHED_IDLE not available")
    try:
        pid = os.posix_spawn(sys.executable, [sys.executable, "-S", "-c", _SPINNER, str(os.getpid())],
                             os.environ, scheduler=(os.SCHED_OTHER, os.sched_param(0)))
    except OSError as exc:
        return KeepAwake(None, f"spinner not started ({exc})")
    return KeepAwake(pid, "")


def keep_cpu_awake(wanted: bool) -> tuple[KeepAwake, str]:
    """The spinner on this (pinned) process's CPU when wanted, and the words the policy gains for it."""
    if not wanted:
        return KeepAwake(None, "not wanted"), ", cpu may idle (keep_awake off)"
    keeper = start_keep_awake()
    return keeper, ", cpu kept awake" if keeper.pid is not None else f", cpu may idle ({keeper.reason})"

"""Whether a process still runs: how stale temp files and shared memory of killed instances are told apart."""

from __future__ import annotations

import os


def pid_alive(pid: int | None) -> bool:
    """True while process `pid` exists (None: unknown owner, never judged gone)."""
    if pid is None:
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:          # exists, belongs to someone else
        return True
    return True

"""Who holds a serial device, where the OS says: the flock owner in /proc/locks, else the processes with it open."""

from __future__ import annotations

import os


def holders(path: str) -> list[tuple[int, str]]:
    """(pid, command) of the lock owner(s) of the device, else of every other process with it open."""
    try:
        st = os.stat(path)
    except OSError:
        return []
    owners = _lock_owners(st)
    pids = owners if owners else _openers(os.path.realpath(path))
    return [(pid, _command(pid)) for pid in sorted(set(pids))]


def holder_text(path: str) -> str:
    found = holders(path)
    if not found:
        return "held by another process"
    return "held by " + ", ".join(f"pid {pid} ({cmd})" if cmd else f"pid {pid}" for pid, cmd in found)


def _lock_owners(st) -> list[int]:
    """/proc/locks rows: `1: FLOCK  ADVISORY  WRITE 1234 00:05:87 0 EOF` (pid, major:minor:inode)."""
    want = f"{os.major(st.st_dev):02x}:{os.minor(st.st_dev):02x}:{st.st_ino}"
    try:
        with open("/proc/locks", encoding="ascii", errors="replace") as f:
            rows = [line.split() for line in f]
    except OSError:
        return []
    out = []
    for row in rows:
        fields = [c for c in row if c != "->"]
        if len(fields) >= 6 and fields[5].lower() == want:
            try:
                out.append(int(fields[4]))
            except ValueError:
                pass
    return out


def _openers(real: str) -> list[int]:
    out = []
    for pid_text in os.listdir("/proc") if os.path.isdir("/proc") else []:
        if not pid_text.isdigit():
            continue
        fd_dir = f"/proc/{pid_text}/fd"
        try:
            links = [os.readlink(os.path.join(fd_dir, fd)) for fd in os.listdir(fd_dir)]
        except OSError:
            continue                    # gone, or not ours to look at
        if real in links:
            out.append(int(pid_text))
    return out


def _command(pid: int) -> str:
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return f.read().replace(b"\0", b" ").decode("utf-8", "replace").strip()[:120]
    except OSError:
        return ""

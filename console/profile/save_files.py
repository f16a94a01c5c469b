"""The file steps of an atomic save: fsynced temp files named by owner pid, an atomic backup, stale temps removed."""

from __future__ import annotations

import errno
import os
import re
import secrets
import shutil
import tempfile
from pathlib import Path

from console.pids import pid_alive

TEMP_SUFFIX = ".tmp"


def temp_prefix(name: str) -> str:
    """Temp files of a save of `name` by this process: .NAME.PID.<random>.tmp (the pid says whose it is)."""
    return f".{name}.{os.getpid()}."


def write_temp(directory: Path, name: str, data: bytes, mode: int) -> str:
    """A fully written, fsynced temp file in `directory` with `mode`; removed again on any failure."""
    fd, tmp = tempfile.mkstemp(prefix=temp_prefix(name), suffix=TEMP_SUFFIX, dir=directory)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fchmod(handle.fileno(), mode)
            os.fsync(handle.fileno())
    except BaseException:
        _unlink(tmp)
        raise
    return tmp


def backup_atomic(target: Path, backup: Path) -> None:
    """`backup` becomes the current `target` in one rename: a hard link, else an fsynced copy.

    Until the rename the previous backup stays whole, so a kill or a full disk
    never leaves a short or empty .bak.
    """
    directory = target.parent
    tmp = str(directory / f"{temp_prefix(backup.name)}{secrets.token_hex(6)}{TEMP_SUFFIX}")   # link fails if taken
    try:
        try:
            os.link(target, tmp)
        except OSError as exc:
            if exc.errno not in (errno.EPERM, errno.EXDEV, errno.EMLINK, errno.ENOTSUP, errno.EOPNOTSUPP):
                raise
            _copy_synced(target, tmp)
        os.replace(tmp, backup)
    except BaseException:
        _unlink(tmp)
        raise


def _copy_synced(src: Path, dst: str) -> None:
    with open(src, "rb") as fin, open(dst, "xb") as fout:
        shutil.copyfileobj(fin, fout)
        fout.flush()
        os.fsync(fout.fileno())
    shutil.copymode(src, dst)


def clean_stale_temps(directory: Path, name: str) -> list[str]:
    """Remove temp files of earlier saves of `name` (and its .bak) whose process is gone; returns them."""
    pattern = re.compile(rf"^\.{re.escape(name)}(?:\.bak)?\.(\d+)\..*{re.escape(TEMP_SUFFIX)}$")
    removed = []
    try:
        entries = os.listdir(directory)
    except OSError:
        return removed
    for entry in entries:
        m = pattern.match(entry)
        if m and not _alive(int(m.group(1))):
            _unlink(os.path.join(directory, entry))
            removed.append(entry)
    return removed


def _alive(pid: int) -> bool:
    """Ours counts as gone: a temp of this process is from an earlier save it did not finish."""
    return pid != os.getpid() and pid_alive(pid)


def fsync_dir(directory: Path) -> None:
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _unlink(path: str) -> None:
    try:
        os.unlink(path)
    except FileNotFoundError:
        pass

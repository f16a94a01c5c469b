"""Reading a user's file with bounds: regular files only (no FIFO or device), refused above a size before reading."""

from __future__ import annotations

import errno
import os
import stat

MB = 1 << 20


class InputRefused(OSError):
    """A file refused before reading: a FIFO, a device, a socket, or larger than the limit allows."""

    def __init__(self, path, reason: str):
        super().__init__(errno.EINVAL, reason, str(path))
        self.reason = reason

    def __str__(self) -> str:
        return f"{self.filename}: {self.reason}"


def read_bounded(path, max_bytes: int, limit_name: str) -> bytes:
    """The file's bytes, or InputRefused; OSError (missing, unreadable, a directory) as open() raises it."""
    return b"".join(read_chunks(path, max_bytes, limit_name, min(MB, max_bytes + 1)))


def read_chunks(path, max_bytes: int, limit_name: str, chunk_bytes: int):
    """The file's bytes in blocks of up to chunk_bytes (for a reader that streams), with read_bounded's checks.

    The checks run on the descriptor the blocks are read from, before the first block.
    """
    fd = _open_checked(path, max_bytes, limit_name)
    try:
        os.set_blocking(fd, True)
        total = 0
        while True:
            block = os.read(fd, chunk_bytes)
            total += len(block)
            if total > max_bytes:            # it grew while we read
                raise InputRefused(path, f"grew above the {_size(max_bytes)} limit ({limit_name}) while read")
            yield block
            if not block:
                return
    finally:
        os.close(fd)


def check_regular(path, max_bytes: int, limit_name: str) -> int:
    """The same checks without reading (for a reader that streams): returns the size in bytes."""
    fd = _open_checked(path, max_bytes, limit_name)
    try:
        return os.fstat(fd).st_size
    finally:
        os.close(fd)


def _open_checked(path, max_bytes: int, limit_name: str) -> int:
    """A descriptor on a regular file no larger than max_bytes.

    Opened non-blocking so a FIFO with no writer cannot hang us, then checked by
    fstat on the open descriptor (no race with a rename between check and read).
    """
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise IsADirectoryError(errno.EISDIR, "is a directory", str(path))
        if not stat.S_ISREG(st.st_mode):
            raise InputRefused(path, f"is {_kind(st.st_mode)}, not a regular file: refused")
        if st.st_size > max_bytes:
            raise InputRefused(path, f"is {_size(st.st_size)}, above the {_size(max_bytes)} limit "
                                     f"({limit_name}): refused before reading")
    except BaseException:
        os.close(fd)
        raise
    return fd


def _kind(mode: int) -> str:
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISCHR(mode):
        return "a character device"
    if stat.S_ISBLK(mode):
        return "a block device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "a special file"


def _size(n: int) -> str:
    return f"{n / MB:.1f} MB" if n >= MB else f"{n} bytes"


def read_program(path, profile) -> bytes:
    """A part program's bytes, refused above the profile's gcode.max_program_mb or when not a regular file."""
    limit_mb = getattr(profile, "max_program_mb", 256.0)
    return read_bounded(path, int(limit_mb * MB), f"gcode.max_program_mb = {limit_mb:g} in the profile")

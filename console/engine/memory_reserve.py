"""A prefaulted memory reserve for the engine process: what it allocates later needs no new page from the kernel.

mlockall keeps the engine's pages in memory, but a page the engine has not
touched yet still has to come from the kernel when an allocation first needs
it, and on a machine short of memory that means reclaim: tens of ms at
SCHED_FIFO (issue 17: the first state change of a run, HOMING, stalled
34-42 ms while another process was being OOM-killed, and the card's watchdog
stopped the machine). The RT-Linux recipe is to prefault a reserve at start:
glibc told never to trim its heap nor to mmap (mallopt), a block malloc'ed,
touched and freed back into the heap; and for Python's own small-object
allocator (pymalloc, which gets 1 MiB arenas from mmap and unmaps an empty
one), arenas filled and then kept alive by a few objects each, so their free
pools serve later objects. Both reserves are used before any new page is asked for.
"""

from __future__ import annotations

import ctypes

M_TRIM_THRESHOLD, M_MMAP_MAX = -1, -4       # glibc's mallopt() parameters (malloc.h)
HEAP_RESERVE_BYTES = 16 << 20               # malloc'ed buffers: numpy arrays, bytes over 512 B, a program's blocks
OBJECT_RESERVE_BYTES = 8 << 20              # pymalloc arenas: the interpreter's small objects
_OBJECT_BYTES = 96                          # bytes(48)'s footprint: a small object of pymalloc's
_KEEP_EVERY = 1024                          # objects kept: ~10 per 1 MiB arena, each holds its arena

_kept: list = []                            # the objects that keep the arenas (this process's lifetime)


def reserve_memory(heap_bytes: int = HEAP_RESERVE_BYTES, object_bytes: int = OBJECT_RESERVE_BYTES) -> str:
    """Prefault both reserves; "" when done, else what could not be done (the engine runs on without it)."""
    problem = _reserve_heap(heap_bytes)
    objs = [bytes(48) for _ in range(object_bytes // _OBJECT_BYTES)]
    _kept.extend(objs[::_KEEP_EVERY])
    del objs
    return problem


def _reserve_heap(nbytes: int) -> str:
    try:
        libc = ctypes.CDLL(None)
        libc.malloc.restype = ctypes.c_void_p
        libc.free.argtypes = [ctypes.c_void_p]
        if not (libc.mallopt(M_TRIM_THRESHOLD, -1) and libc.mallopt(M_MMAP_MAX, 0)):
            return "malloc's heap not kept (mallopt refused)"
        block = libc.malloc(nbytes)
        if not block:
            return f"no {nbytes >> 20} MB for the heap reserve"
        ctypes.memset(block, 0, nbytes)     # every page touched: faulted in (and locked, under mlockall)
        libc.free(block)                    # back into the heap, which is no longer trimmed
        return ""
    except (OSError, AttributeError) as exc:
        return f"no heap reserve ({exc})"

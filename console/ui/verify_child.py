"""Child process for program verify: reads (sys.path, args) frames on stdin, writes progress and the result."""

from __future__ import annotations

import pickle
import struct
import sys
import time


def write_frame(stream, obj) -> None:
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(struct.pack("<Q", len(data)) + data)
    stream.flush()


def read_frame(stream):
    """The next object, or None at end of stream."""
    head = stream.read(8)
    if len(head) < 8:
        return None
    (size,) = struct.unpack("<Q", head)
    data = stream.read(size)
    return pickle.loads(data) if len(data) == size else None


def main() -> int:
    sys.path[:] = read_frame(sys.stdin.buffer)   # before unpickling: the verifier may live anywhere
    path, profile, dialect, verifier, context = read_frame(sys.stdin.buffer)
    out = sys.stdout.buffer
    last = [0.0]

    def progress(done: int, total: int) -> None:
        now = time.monotonic()
        if now - last[0] > 0.05 or done >= total:
            last[0] = now
            write_frame(out, ("progress", done, total))

    from console.ui.loader import LoadResult, load_and_verify
    result = load_and_verify(path, profile, dialect, verifier, progress, context)
    try:
        write_frame(out, ("result", result))
    except Exception as exc:
        write_frame(out, ("result", LoadResult(path, result.lines, failure=f"verify result not transferable: {exc}")))
    return 0


if __name__ == "__main__":
    sys.exit(main())

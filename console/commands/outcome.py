"""How a command ends for the user: the exit code, one --json object on every outcome, never a traceback.

Exit codes (README): 0 done, 1 input refused, 2 usage or I/O error. Ctrl-C and
SIGTERM end the command through its normal clean-up (engine stopped, shared
memory removed) and exit 2. A full disk or a closed pipe on stdout is a
one-line message on stderr.
"""

from __future__ import annotations

import errno
import os
import signal
import sys

from console.commands.common import EXIT_USAGE, emit_json, failure


DISK_FULL = (errno.ENOSPC, errno.EDQUOT, errno.EFBIG)


class Terminated(BaseException):
    """SIGTERM, raised in the main thread so every `finally` (client.close()) runs."""


def _raise_terminated(signum, frame):
    raise Terminated()


def install_sigterm() -> None:
    try:
        signal.signal(signal.SIGTERM, _raise_terminated)
    except ValueError:                 # not the main thread (an embedding test): leave it as it is
        pass


def finish(run, args) -> int:
    """Run the command; turn every way it can end into an exit code (and a JSON object with --json)."""
    try:
        code = int(run(args) or 0)
        sys.stdout.flush()
        return code
    except KeyboardInterrupt:
        return _ended(args, "interrupted (Ctrl-C)")
    except Terminated:
        return _ended(args, "terminated (SIGTERM)")
    except OSError as exc:
        if isinstance(exc, BrokenPipeError) or exc.errno == errno.EPIPE:
            _silence_stdout()                 # the reader went away: it wants no message
            return EXIT_USAGE
        if exc.errno in DISK_FULL:
            return _ended(args, f"cannot write: {exc.strerror} ({exc.filename or 'stdout'})")
        return _ended(args, f"I/O error: {exc}")


def _ended(args, message: str) -> int:
    print(f"mill-console {args.command}: {message}", file=sys.stderr)
    if getattr(args, "json", False):
        try:
            emit_json(failure(message, EXIT_USAGE))
            sys.stdout.flush()
        except OSError:
            _silence_stdout()
    return EXIT_USAGE


def _silence_stdout() -> None:
    """Point stdout at /dev/null so the interpreter's final flush cannot fail again (no 'Exception ignored')."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError):
        pass

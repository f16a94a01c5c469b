"""Shared CLI helpers: --profile/--dialect/--work-offset/--json options, clean profile and file errors, JSON out."""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import sys
from typing import Any

from console.profile import DEFAULT_PROFILE, Profile, ProfileError, load_profile
from console.profile.bounds import BIG

EXIT_OK, EXIT_REFUSED, EXIT_USAGE = 0, 1, 2


def add_profile_option(parser) -> None:
    parser.add_argument("--profile", default=DEFAULT_PROFILE, metavar="NAME|PATH",
                        help=f"machine profile (default: {DEFAULT_PROFILE})")


def add_dialect_option(parser) -> None:
    parser.add_argument("--dialect", choices=("auto", "ngc", "rs274d"), default=None,
                        help="G-code dialect: auto detects the seed's fixed format (rs274d), else ngc "
                             "(default: the profile's, auto in the shipped profiles)")


def add_work_offset_option(parser) -> None:
    parser.add_argument("--work-offset", type=_xyz, default=None, metavar="X,Y,Z",
                        help="G54 work offset in machine units (work = machine - offset), as a touch-off sets it")


def work_offsets(args) -> list[tuple[float, float, float]] | None:
    """The decoder's work_offsets argument for --work-offset (G54 only), or None."""
    return None if getattr(args, "work_offset", None) is None else [args.work_offset]


def _xyz(text: str) -> tuple[float, float, float]:
    parts = text.split(",")
    try:
        values = tuple(float(p) for p in parts)
    except ValueError:
        values = ()
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"expected three finite numbers X,Y,Z, got {text!r}")
    if any(abs(v) > BIG for v in values):
        raise argparse.ArgumentTypeError(f"each offset must be within -{BIG:g}..{BIG:g} (machine units), got {text!r}")
    return values


def finite_float(text: str) -> float:
    """argparse type: a finite number (nan and inf give a clear usage error, not a later odd one)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


@contextlib.contextmanager
def program_file_errors(path):
    """Reading a program: a missing, unreadable or directory path is a usage error with a plain message."""
    try:
        yield
    except IsADirectoryError:
        raise CliError(f"{path} is a directory, not a program file", EXIT_USAGE) from None
    except FileNotFoundError:
        raise CliError(f"{path}: no such file", EXIT_USAGE) from None
    except OSError as exc:
        raise CliError(f"cannot read {path}: {exc.strerror or exc}", EXIT_USAGE) from None


def add_json_option(parser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout")


class CliError(Exception):
    """A user-facing failure with its exit code; the message is printed without a traceback."""

    def __init__(self, message: str, code: int = EXIT_USAGE):
        super().__init__(message)
        self.code = code


def profile_or_exit(name: str) -> Profile:
    """Load the profile; a bad profile is refused input (exit 1) with every problem listed; a file that
    cannot be read (missing, a directory, a FIFO or device, too large) is an I/O error (exit 2)."""
    try:
        return load_profile(name)
    except ProfileError as exc:
        io_error = any(p == "file not found" or p.startswith("cannot read") for p in exc.problems)
        raise CliError(str(exc), EXIT_USAGE if io_error else EXIT_REFUSED) from None


def emit_json(obj: Any) -> None:
    sys.stdout.write(json.dumps(obj, indent=2, sort_keys=False, allow_nan=False, default=_jsonable) + "\n")


def failure(message: str, code: int) -> dict:
    """The --json object of a command that did not complete (refused, failed, interrupted)."""
    return {"ok": False, "error": message, "exit_code": code}


def _jsonable(value):
    if hasattr(value, "item"):
        return value.item()
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def guarded(run):
    """Decorator for a command's run(): CliError becomes its message on stderr and its exit code."""

    def wrapper(args) -> int:
        try:
            return run(args)
        except CliError as exc:
            print(f"mill-console {args.command}: {exc}", file=sys.stderr)
            if getattr(args, "json", False):
                emit_json(failure(str(exc), exc.code))
            return exc.code

    wrapper.__name__ = run.__name__
    wrapper.__doc__ = run.__doc__
    return wrapper

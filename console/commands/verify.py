"""`mill-console verify FILE [--profile P] [--dialect D] [--json]`: check a part program without moving anything."""

from __future__ import annotations

import contextlib
import gc
import os
import sys

# before numpy's first import: OpenBLAS would start a worker thread per CPU at import, 0.05 s of CPU
# on a 2-CPU PC for a command that does no linear algebra (it showed as CPU time above wall time)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from console.commands.common import (EXIT_OK, EXIT_REFUSED, add_dialect_option, add_json_option,
                                     add_profile_option, add_work_offset_option, emit_json, guarded,
                                     profile_or_exit, program_file_errors, work_offsets)

from console.commands.machine_files import add_tool_table_option, machine_data

PROGRESS_MIN_LINES = 50000      # below this a verify is over before a bar would be worth drawing
M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3     # glibc's mallopt() parameters (malloc.h)


def add_arguments(parser) -> None:
    parser.add_argument("file", metavar="FILE", help="part program to check")
    add_profile_option(parser)
    add_dialect_option(parser)
    add_work_offset_option(parser)
    add_tool_table_option(parser)
    add_json_option(parser)
    parser.add_argument("--no-estimate", action="store_true",
                        help="skip the planner's run-time estimate (estimated_time_s is null)")


@guarded
def run(args) -> int:
    keep_freed_memory()
    gc.freeze()     # the imports' objects live to the end: the exit's collections skip them (-14 ms CPU)
    profile = profile_or_exit(args.profile)
    machine = machine_data(profile, args.tool_table)
    bar = _ProgressBar()
    try:
        report = _verify(args, profile, machine, bar)
    finally:
        bar.close()
    if args.json:
        emit_json(report.to_json())
    else:
        _print_report(report)
    return EXIT_OK if report.ok else EXIT_REFUSED


def _verify(args, profile, machine, bar):
    """Streamed in bounded memory (stream_verify); a program with O-words or M98/M99 is read whole."""
    from console.gcode import decode_file
    from console.gcode.stream_verify import verify_streamed
    from console.gcode.verify import report_for
    estimate = not args.no_estimate
    with program_file_errors(args.file):
        report = verify_streamed(args.file, profile, args.dialect, progress=bar.update,
                                 work_offsets=work_offsets(args), estimate=estimate, machine=machine)
        if report is not None:
            return report
        program = decode_file(args.file, profile, args.dialect, progress=bar.update,
                              work_offsets=work_offsets(args), machine=machine)
    bar.close()
    with bar.status("estimating the run time with the motion planner"):
        return report_for(str(args.file), program, profile, estimate=estimate)


def keep_freed_memory() -> None:
    """Let glibc keep freed memory for the next array instead of giving it back to the kernel.

    By default each big numpy temporary of the decoder (a few MB) is mmap'ed, freed to the kernel and the
    next one faulted in again page by page: 20k page faults, a third of the lexer's CPU time. A verify is
    a short process whose arrays are bounded by the chunk size, so the memory kept is small. Elsewhere
    (not glibc) this does nothing.
    """
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes
        libc = ctypes.CDLL(None)
        libc.mallopt(M_TRIM_THRESHOLD, 256 << 20)      # free memory above the heap top kept up to 256 MB
        libc.mallopt(M_MMAP_THRESHOLD, 64 << 20)       # arrays below 64 MB come from the heap, reused
    except (OSError, AttributeError):
        pass


class _ProgressBar:
    """A rich progress bar on stderr, only on a terminal and only for big files."""

    def __init__(self):
        self.progress = None
        self.task = None

    def update(self, done: int, total: int) -> None:
        if self.progress is None:
            if total < PROGRESS_MIN_LINES or done >= total or not sys.stderr.isatty():
                return
            from rich.console import Console
            from rich.progress import Progress
            self.progress = Progress(console=Console(file=sys.stderr), transient=True)
            self.progress.start()
            self.task = self.progress.add_task("verifying", total=total)
        self.progress.update(self.task, completed=done)

    def close(self) -> None:
        if self.progress is not None:
            self.progress.stop()
            self.progress = None
            self.shown = True

    def status(self, text: str):
        """A spinner for the slow part after decoding, only where the bar was shown."""
        if not getattr(self, "shown", False):
            return contextlib.nullcontext()
        from rich.console import Console
        return Console(file=sys.stderr).status(text)


def _why_not_inside(report) -> str:
    """What keeps a verified program from starting: an axis the machine lacks, the offsets, or both."""
    why = []
    if report.missing_axis_moves:
        first = report.missing_axis_moves[0]
        why.append(f"it turns an axis this machine does not have (line {first.line}): it cannot run here")
    if report.offset_limit_hits or not why:
        why.append("it leaves the soft limits with these offsets: it will not start until a work offset brings "
                   "it inside")
    return "; and ".join(why)


def _print_report(report) -> None:
    data = report.to_json()
    out = sys.stdout
    unit = "mm" if data["units"] == "mm" else "in"
    for kind, items in (("error", data["errors"]), ("warning", data["warnings"])):
        for item in items:
            out.write(f"{data['file']}:{item['line']}:{item['col']}: {kind} {item['code']}: {item['message']}\n")
    if not data["ok"]:
        out.write(f"REFUSED: {len(data['errors'])} error(s)\n")
    elif data["within_soft_limits"]:
        out.write("OK: no errors, inside the soft limits\n")
    else:
        out.write(f"OK: no errors, but {_why_not_inside(report)}\n")
    out.write(f"  {data['lines']} lines, {data['blocks']} blocks, dialect {data['dialect']}, units {data['units']}\n")
    if report.program.dialect_source == "detected":
        out.write(f"  dialect {data['dialect']} detected: {report.program.dialect_reason}\n")
    lo, hi = data["extents"]["min"], data["extents"]["max"]
    for i, name in enumerate("XYZ"):
        out.write(f"  {name} {lo[i]:10.4f} .. {hi[i]:10.4f} {unit}\n")
    out.write(f"  soft limits: {'inside' if data['within_soft_limits'] else 'LEFT (see warnings)'}\n")
    out.write(f"  feed length {data['feed_length']:.4f} {unit}, rapid length {data['rapid_length']:.4f} {unit}\n")
    t = data["estimated_time_s"]
    out.write(f"  estimated time: {'unknown' if t is None else f'{t:.1f} s'}\n")

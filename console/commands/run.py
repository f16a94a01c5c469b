"""`mill-console run FILE [--profile P] [--card C] [--virtual] [--json]`: verify, home and run through the engine."""

from __future__ import annotations

import sys

import numpy as np

from console.commands.common import (EXIT_OK, EXIT_REFUSED, EXIT_USAGE, CliError, add_dialect_option,
                                     add_json_option, add_profile_option, add_work_offset_option, emit_json, guarded,
                                     profile_or_exit, program_file_errors, work_offsets)
from console.commands.machine_files import add_tool_table_option, machine_data, save_params
from console.profile import AXES

POLL_S = 0.1                 # status poll (engine time on the virtual clock, wall time otherwise)
HOMING_TIMEOUT_S = 600.0
SETTLE_S = 0.5               # after the program ends, before the final position is read


def add_arguments(parser) -> None:
    parser.add_argument("file", metavar="FILE", help="part program")
    add_profile_option(parser)
    add_dialect_option(parser)
    add_work_offset_option(parser)
    add_tool_table_option(parser)
    parser.add_argument("--card", default="sim", metavar="sim|serial:PATH", help="card to run on (default: sim)")
    parser.add_argument("--virtual", action="store_true",
                        help="run the engine in-process on a virtual clock (as fast as possible)")
    parser.add_argument("--opcua", default=None, metavar="HOST:PORT",
                        help="serve the machine over OPC UA while it runs (loopback unless the profile names it)")
    parser.add_argument("--remote-start", action="store_true",
                        help="with --opcua: arm remote operation and wait for a listed user's Start")
    add_json_option(parser)


@guarded
def run(args) -> int:
    profile = profile_or_exit(args.profile)
    start = tuple(profile.axes[a].homing.offset for a in AXES)     # where homing leaves the machine
    report = _verify(args, profile, start)
    client = _connect(profile, args)
    shop = None
    try:
        shop = _shopfloor(client, profile, args, start)
        result = _execute(client, profile, report, args, shop)
    finally:
        if shop is not None:
            shop[0].stop()
        client.close()
    if result["ok"]:                     # G28.1, G30.1, G10 L2, G92 persist, as LinuxCNC's .var file
        save_params(profile, report.program.params)
    if args.json:
        emit_json(result)
    else:
        _print(result, profile)
    return EXIT_OK if result["ok"] else EXIT_REFUSED


def _verify(args, profile, start):
    from console.gcode.verify import verify_program
    with program_file_errors(args.file):
        report = verify_program(args.file, profile, args.dialect, start=start,
                                work_offsets=work_offsets(args), machine=machine_data(profile, args.tool_table))
    for e in report.program.errors + [w for w in report.warnings if w.code == "W005"]:
        print(f"{args.file}:{e.line}:{e.col}: {e.code} {e.message}", file=sys.stderr)
    if not report.ok:
        raise CliError(f"{len(report.program.errors)} error(s) in the program: not run", EXIT_REFUSED)
    if report.missing_axis_moves:
        raise CliError("the program turns an axis this machine does not have: not run", EXIT_REFUSED)
    if not report.within_soft_limits:
        raise CliError("the program leaves the soft limits: not run", EXIT_REFUSED)
    if len(report.program.blocks) == 0:
        raise CliError("the program has no blocks: nothing to run", EXIT_REFUSED)
    return report


def _connect(profile, args):
    from console.cards.factory import CardSpecError
    from console.engine import connect
    if args.virtual and args.card.startswith("serial"):
        raise CliError(f"--virtual runs the engine on a virtual clock, faster than real time: only the simulated "
                       f"card follows it (use --card sim, or drop --virtual for {args.card})", EXIT_USAGE)
    try:
        return connect(profile, args.card, virtual=args.virtual)
    except CardSpecError as exc:
        raise CliError(str(exc), EXIT_USAGE) from None
    except (OSError, RuntimeError, ValueError) as exc:   # ValueError: the engine refused a profile value
        raise CliError(f"cannot start the engine: {exc}", EXIT_USAGE) from None


def _shopfloor(client, profile, args, start):
    """(server process, remote gate) when --opcua is given, else None."""
    if args.opcua is None:
        if args.remote_start:
            raise CliError("--remote-start needs --opcua HOST:PORT", EXIT_USAGE)
        return None
    from console.commands.opcua import listen_address
    from console.shopfloor.attach import attach_server
    host, port = listen_address(args.opcua, profile)
    try:
        return attach_server(client, profile, host, port, start,
                             notify=lambda n: print(f"remote {n.action} by {n.user}: {n.text}", file=sys.stderr))
    except RuntimeError as exc:
        raise CliError(str(exc), EXIT_USAGE) from None


REMOTE_START_TIMEOUT_S = 600.0


def _start(client, shop):
    """Start the program here, or (--remote-start) arm remote operation and wait for a remote Start."""
    if shop is None or not shop[1].armed:
        return client.run()
    print("waiting for a remote Start (remote operation armed)", file=sys.stderr)
    waited = 0.0
    while waited < REMOTE_START_TIMEOUT_S:
        shop[1].poll()
        if client.status().state.value == "AUTO":
            return _ok_ack()
        client.sleep(POLL_S)               # the engine keeps publishing while the machine waits
        if hasattr(client, "export_status"):
            _real_sleep(POLL_S)             # the virtual clock: a person's wait is wall-clock time
        waited += POLL_S
    raise CliError(f"no remote Start within {REMOTE_START_TIMEOUT_S:.0f} s: not run", EXIT_REFUSED)


def _ok_ack():
    from console.engine.api import Ack
    return Ack(0, True)


def _real_sleep(seconds: float) -> None:
    """Waiting for a person: wall-clock time, also when the engine runs on the virtual clock."""
    import time
    time.sleep(seconds)


class _Progress:
    """A rich progress bar on stderr (block and line); nothing when stderr is not a terminal."""

    def __init__(self, total: int):
        self.bar = None
        if sys.stderr.isatty():
            from rich.console import Console
            from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
            self.bar = Progress(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed}/{task.total}"),
                                TimeElapsedColumn(), console=Console(file=sys.stderr), transient=True)
            self.bar.start()
            self.task = self.bar.add_task("starting", total=total)

    def show(self, what: str, done: int) -> None:
        if self.bar is not None:
            self.bar.update(self.task, description=what, completed=done)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def _execute(client, profile, report, args, shop=None) -> dict:
    blocks = report.program.blocks
    faults: list[str] = []
    bar = _Progress(len(blocks))
    try:
        for step in (client.estop_reset, client.machine_on):
            ack = step()
            if not ack.ok:
                return _result(False, blocks, 0.0, np.zeros(3), client.status(), [ack.reason])
        ack = client.home()
        gate = shop[1] if shop is not None else None
        if not ack.ok or not _wait(client, bar, faults, lambda s: s.state.value != "HOMING", HOMING_TIMEOUT_S,
                                   lambda s: f"homing {s.homing_axis} ({s.homing_phase})", gate=gate):
            return _result(False, blocks, 0.0, np.zeros(3), client.status(), faults or [ack.reason or "homing"])
        if not all(client.status().homed):
            return _result(False, blocks, 0.0, np.zeros(3), client.status(), faults or ["homing failed"])
        ack = client.load_program(blocks, args.file, tools=report.program.tool_comments)
        if ack.ok and shop is not None:
            shop[1].announce(args.file, report.estimated_time_s)
            if args.remote_start:
                shop[1].arm(True)
        if ack.ok:
            ack = _start(client, shop)
        if not ack.ok:
            return _result(False, blocks, 0.0, np.zeros(3), client.status(), [ack.reason])
        t0 = client.status().time_s
        client.trace()                                   # start the ferror window after homing
        ferr_max = np.zeros(3)
        ended = _wait(client, bar, faults, lambda s: s.state.value != "AUTO", _program_timeout_s(report),
                      lambda s: f"block {s.block_index}/{s.blocks_total} line {s.line}", ferr_max, gate=gate)
        t1 = client.status().time_s
        client.sleep(SETTLE_S)
        final = client.status()
        _collect(client, faults)
        ok = ended and not faults and final.state.value == "IDLE" and final.engine_alive
        return _result(ok, blocks, t1 - t0, ferr_max, final, faults)
    finally:
        bar.close()


def _wait(client, bar, faults, done, timeout_s, describe, ferr_max=None, gate=None) -> bool:
    """Poll until done(status); track faults and the largest following error. False on fault or timeout."""
    waited = 0.0
    while waited <= timeout_s:
        client.sleep(POLL_S)
        if gate is not None:
            gate.poll()
        waited += POLL_S
        st = client.status()
        if ferr_max is not None:
            rows = client.trace(POLL_S * 2)
            if len(rows):
                np.maximum(ferr_max, np.abs(rows["ferr"]).max(axis=0), out=ferr_max)
        _collect(client, faults)
        bar.show(describe(st), st.block_index)
        if st.state.value in ("FAULT", "ESTOP") or not st.engine_alive:
            if not faults:
                faults.append(st.fault or st.state.value)
            return False
        if done(st):
            return True
        if st.auto_state.value == "STOPPED":
            # A batch run has no operator to press cycle start after M0/M1: say so and go on.
            print(f"line {st.line}: program stop (M0/M1): resuming", file=sys.stderr)
            client.resume()
    faults.append(f"timed out after {timeout_s:.0f} s")
    return False


def _program_timeout_s(report) -> float:
    """Three times the planner's estimate plus a minute: a run that takes longer is stuck, not slow."""
    estimate = report.estimated_time_s
    return float("inf") if estimate is None else 3.0 * estimate + 60.0


def _collect(client, faults: list) -> None:
    """Faults into the result; warnings (real-time refused, ambiguous home switch) onto stderr."""
    for e in client.events():
        if e.kind == "fault" and e.text not in faults:
            faults.append(e.text)
        elif e.kind == "warning":
            print(f"mill-console run: warning: {e.text}", file=sys.stderr)


def _result(ok, blocks, sim_time_s, ferr_max, st, faults) -> dict:
    return {"ok": bool(ok), "blocks": int(len(blocks)), "sim_time_s": float(sim_time_s),
            "max_following_error": {a: float(v) for a, v in zip(AXES, ferr_max)},
            "final_position": {a: float(v) for a, v in zip(AXES, st.machine_pos)},
            "faults": list(faults), **_frame_gaps(st)}


def _frame_gaps(st) -> dict:
    """The longest wall-clock gap between two frames the engine sent its card (issue 20): over the
    whole command (homing included), over the program, and per task state the gap began in."""
    return {"max_frame_gap_ms": round(float(st.max_frame_gap_ms), 2),
            "program_frame_gap_ms": round(float(st.run_frame_gap_ms), 2),
            "frame_gap_by_state_ms": dict(st.frame_gaps_ms)}


def _print(result: dict, profile) -> None:
    u = profile.unit_name
    fe, fp = result["max_following_error"], result["final_position"]
    out = sys.stdout
    out.write(f"{'ok' if result['ok'] else 'NOT OK'}: {result['blocks']} blocks in {result['sim_time_s']:.2f} s\n")
    out.write(f"max following error  x {fe['x']:.5f}  y {fe['y']:.5f}  z {fe['z']:.5f} {u}\n")
    out.write(f"final position       x {fp['x']:.5f}  y {fp['y']:.5f}  z {fp['z']:.5f} {u}\n")
    out.write(f"longest frame gap    {result['max_frame_gap_ms']:.1f} ms "
              f"(program {result['program_frame_gap_ms']:.1f} ms)\n")
    for f in result["faults"]:
        out.write(f"fault: {f}\n")

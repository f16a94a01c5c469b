"""`mill-console card-emulator`: serve the simulated mill over the serial card protocol on a pty or TCP port."""

from __future__ import annotations

import gc
import json
import os
import signal
import sys

from console.commands.common import EXIT_OK, EXIT_USAGE, CliError, add_profile_option, guarded, profile_or_exit

EMULATOR_FIFO_PRIORITY = 60     # the engine runs at 50: a card is hardware, it answers first


def add_arguments(parser) -> None:
    add_profile_option(parser)
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--pty", action="store_true", help="serve on a new pseudo-terminal (prints its path)")
    where.add_argument("--tcp", type=int, metavar="PORT",
                       help="serve on 127.0.0.1:PORT, 0 = any free port (prints socket://127.0.0.1:PORT); "
                            "for local testing only: loopback, no authentication")
    parser.add_argument("--drop-rate", type=float, default=0.0, metavar="F",
                        help="fraction of frames lost, each direction (seeded), 0..1")
    parser.add_argument("--corrupt-rate", type=float, default=0.0, metavar="F",
                        help="fraction of frames with one bit flipped, each direction (seeded), 0..1")
    parser.add_argument("--stall-after", type=float, default=None, metavar="S",
                        help="hang (stop answering) S seconds after the host starts cyclic data")
    parser.add_argument("--seed", type=int, default=1, help="seed of the drop/corrupt choices (default 1)")
    parser.add_argument("--no-realtime", action="store_true",
                        help="do not ask for SCHED_FIFO (by default the emulator, like a card, answers at once)")


def _realtime() -> str:
    """SCHED_FIFO above the engine's priority, so the card answers within the period even on a busy host.

    Only while serving: the emulator never spins there, it blocks in select() between frames.
    Start-up and interpreter shutdown are long CPU bursts that must not pre-empt an engine."""
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(EMULATOR_FIFO_PRIORITY))
        return f"SCHED_FIFO {EMULATOR_FIFO_PRIORITY}"
    except (AttributeError, OSError) as exc:
        return f"normal priority (SCHED_FIFO not permitted: {exc})"


def _normal() -> None:
    try:
        os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
    except (AttributeError, OSError):
        pass


@guarded
def run(args) -> int:
    for name in ("drop_rate", "corrupt_rate"):
        value = getattr(args, name)
        if not 0.0 <= value <= 1.0:
            raise CliError(f"--{name.replace('_', '-')} must be within 0..1 (got {value})", EXIT_USAGE)
    if args.stall_after is not None and args.stall_after < 0:
        raise CliError(f"--stall-after must be >= 0 seconds (got {args.stall_after})", EXIT_USAGE)
    if args.tcp is not None and not 0 <= args.tcp <= 65535:
        raise CliError(f"--tcp port must be within 0..65535 (got {args.tcp})", EXIT_USAGE)
    profile = profile_or_exit(args.profile)

    from console.cards.serial.emulator import CardEmulator
    from console.cards.serial.links import PtyLink, TcpLink
    from console.cards.sim import SimCard

    try:
        link = PtyLink() if args.pty else TcpLink(args.tcp)
    except OSError as exc:
        raise CliError(f"cannot open the {'pty' if args.pty else f'TCP port {args.tcp}'}: {exc}", EXIT_USAGE)
    emulator = CardEmulator(SimCard(profile), profile, link, drop_rate=args.drop_rate,
                            corrupt_rate=args.corrupt_rate, seed=args.seed, stall_after_s=args.stall_after,
                            name=f"emulator:{profile.name}")
    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        signal.signal(sig, lambda *_: emulator.stop())
    gc.collect()
    gc.freeze()          # keep the startup objects out of collections: fewer pauses while serving
    policy = "normal priority" if args.no_realtime else _realtime()
    print(link.path, flush=True)
    print(f"card-emulator: {profile.name} at {profile.sample_hz:g} Hz on {link.path}; "
          f"{policy}; Ctrl-C or SIGTERM to stop", file=sys.stderr, flush=True)
    if not args.pty:
        print("card-emulator: TCP is for local testing: it listens on loopback only and has no "
              "authentication", file=sys.stderr, flush=True)
    try:
        emulator.serve()
    finally:
        _normal()
    print(f"card-emulator: stopped; {json.dumps(emulator.counts())}", file=sys.stderr, flush=True)
    return EXIT_OK

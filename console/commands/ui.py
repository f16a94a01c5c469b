"""`mill-console ui`: start the operator console on the engine (process client; virtual fallback)."""

from __future__ import annotations

import os
import sys

from console.commands.common import EXIT_USAGE, CliError, add_dialect_option, add_profile_option, guarded, \
    profile_or_exit


def add_arguments(parser) -> None:
    add_profile_option(parser)
    add_dialect_option(parser)
    parser.add_argument("--card", default="sim", metavar="sim|serial:URL",
                        help="the card the engine drives (default: sim)")
    parser.add_argument("--program", metavar="FILE", help="preload and verify this part program")
    parser.add_argument("--virtual", action="store_true",
                        help="run the engine in the UI process on a virtual clock paced by the wall clock "
                             "(default: the engine in its own real-time process)")
    parser.add_argument("--opcua", default=None, metavar="HOST:PORT",
                        help="serve the machine over OPC UA (anonymous read-only; F12 arms remote operation)")


def open_client(profile, card: str, virtual: bool):
    """(client, is_virtual, note). The process client first; the in-process virtual one if that fails."""
    try:
        from console.engine import connect
    except Exception as exc:
        raise CliError(f"the engine is not available: {type(exc).__name__}: {exc}", EXIT_USAGE) from None
    if not virtual:
        try:
            client = connect(profile, card, virtual=False)  # connect() returns it started
            return client, False, "engine process"
        except Exception as exc:  # e.g. no shared memory here: say so and use the in-process engine
            note = f"engine process unavailable ({type(exc).__name__}: {exc}); using the in-process engine"
            print(f"mill-console ui: {note}", file=sys.stderr)
    try:
        client = connect(profile, card, virtual=True)
    except Exception as exc:
        raise CliError(f"cannot start the engine on card {card!r}: {type(exc).__name__}: {exc}",
                       EXIT_USAGE) from None
    return client, True, "in-process engine (virtual clock paced by the wall clock)"


def _shopfloor(link, profile, listen: str | None, client):
    """(server process, remote gate) for --opcua; the gate uses the link's locked client."""
    if listen is None:
        return None
    from console.commands.opcua import listen_address
    from console.profile import AXES
    from console.shopfloor.attach import attach_server
    host, port = listen_address(listen, profile)
    start = tuple(profile.axes[a].homing.offset for a in AXES)
    try:
        return attach_server(link.shared_client(), profile, host, port, start)
    except RuntimeError as exc:
        client.close()
        raise CliError(str(exc), EXIT_USAGE) from None


@guarded
def run(args) -> int:
    profile = profile_or_exit(args.profile)
    if args.program and not os.path.isfile(args.program):
        raise CliError(f"no such program file: {args.program}", EXIT_USAGE)
    # The engine client's heartbeat is a thread in this process: let it take the GIL within 1 ms.
    sys.setswitchinterval(0.001)
    client, virtual, _note = open_client(profile, args.card, args.virtual)
    from console.ui.app import MillApp
    from console.ui.link import ThreadLink
    link = ThreadLink(client, virtual=virtual)
    shop = _shopfloor(link, profile, args.opcua, client)
    try:
        MillApp(link, profile, dialect=args.dialect, program=args.program,
                remote=shop[1] if shop else None).run()
    finally:
        if shop:
            shop[0].stop()
        try:
            client.close()
        except Exception as exc:  # closing a dead engine must not print a traceback
            print(f"mill-console ui: closing the engine: {exc}", file=sys.stderr)
    return 0

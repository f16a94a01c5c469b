"""`mill-console calibrate WIZARD`: run a calibration wizard (or the commissioning sequence) on the simulated card."""

from __future__ import annotations

import sys

from console.commands.common import (EXIT_OK, EXIT_REFUSED, EXIT_USAGE, CliError, add_json_option,
                                     add_profile_option, emit_json, finite_float, guarded, profile_or_exit)


def add_arguments(parser) -> None:
    from console.calibration.catalog import WIZARDS
    listing = "; ".join(f"{k}: {v}" for k, v in WIZARDS.items()).replace("%", "%%")   # argparse formats help
    parser.add_argument("wizard", choices=tuple(WIZARDS), help=listing)
    parser.add_argument("--axis", choices=("x", "y", "z"), type=str.lower, default=None,
                        help="the axis (backlash, pitch: default x; others: default all)")
    add_profile_option(parser)
    parser.add_argument("--auto", action="store_true",
                        help="backlash: the table-side sensor sees the table move (else press Enter on a terminal)")
    parser.add_argument("--save", action="store_true",
                        help="write the results into the profile (atomic; the previous file kept as .bak)")
    parser.add_argument("--repeats", type=int, default=5, help="backlash: measurements to average (default 5)")
    parser.add_argument("--ff1", action="store_true", help="pid: also propose velocity feedforward FF1")
    parser.add_argument("--measured", action="store_true",
                        help="pid: design from the drive measured by open-loop steps (the default)")
    parser.add_argument("--max-travel", type=float, default=None,
                        help="backlash: the furthest the search for the gap reverses (default 0.25 in / 6.35 mm)")
    from console.commands.calibrate_ballbar import add_ballbar_arguments
    add_ballbar_arguments(parser)
    parser.add_argument("--start", type=finite_float, default=None, help="pitch: first map position")
    parser.add_argument("--end", type=finite_float, default=None, help="pitch: last map position")
    parser.add_argument("--spacing", type=finite_float, default=None, help="pitch: distance between map points")
    add_json_option(parser)


@guarded
def run(args) -> int:
    if not 1 <= args.repeats <= 100:
        raise CliError("--repeats must be 1..100")
    if args.spacing is not None and args.spacing <= 0:
        raise CliError("--spacing must be positive")
    if args.max_travel is not None and not args.max_travel > 0:
        raise CliError("--max-travel must be positive")
    profile = profile_or_exit(args.profile)
    manual = args.wizard == "backlash" and not args.auto
    if manual and not sys.stdin.isatty():
        raise CliError("without --auto the operator marks the dial gauge: run it in a terminal, or pass --auto")
    from console.calibration.catalog import make_wizard
    from console.engine import connect
    try:
        client = connect(profile, "sim", virtual=True)
    except (OSError, RuntimeError, ValueError) as exc:   # ValueError: the engine refused a profile value
        raise CliError(f"cannot start the engine: {exc}", EXIT_USAGE) from None
    try:
        from console.commands.calibrate_ballbar import ballbar_options
        from console.commands.calibrate_commission import commission_options, drive_commission
        wizard = make_wizard(args.wizard, client, profile, axis=args.axis, save=args.save, auto=not manual,
                             repeats=args.repeats, ff1=args.ff1, start=args.start, end=args.end,
                             spacing=args.spacing, max_travel=args.max_travel,
                             ballbar=ballbar_options(args) if args.wizard == "ballbar" else None,
                             commission=commission_options(args) if args.wizard == "commission" else None)
        if args.wizard == "commission":
            state = drive_commission(wizard, args)
        else:
            state = _drive_manual(wizard) if manual else wizard.run_to_end(confirm=_announce)
    except ValueError as exc:
        raise CliError(str(exc), EXIT_USAGE) from None
    finally:
        client.close()
    if state != "done":
        raise CliError(wizard.error or f"wizard {state}", EXIT_REFUSED)
    out = wizard.result()
    if args.save and args.wizard not in ("commission", "ballbar"):
        out["saved"] = str(wizard.saved_path)
    if args.json:
        emit_json(out)
    else:
        from console.commands.calibrate_text import print_result
        print_result(wizard, out)
    return EXIT_OK


def _announce(step) -> bool:
    """Non-interactive runs say what each step moves on stderr, then go on."""
    print(f"-- {step.title}" + (f": {step.moves}" if step.moves else ""), file=sys.stderr)
    return True


def _drive_manual(wizard) -> str:
    """Interactive backlash: Enter confirms a step; during a reversal Enter marks the needle moving."""
    import select
    import termios
    import time
    while wizard.state == "waiting":
        step = wizard.step
        print(f"-- {step.title}" + (f": {step.moves}" if step.moves else ""), file=sys.stderr)
        answer = input("Enter to go on, q to cancel: ").strip().lower()
        if answer.startswith("q"):
            wizard.cancel()
            break
        wizard.confirm()
        watched = False
        while wizard.state in ("running", "cancelling"):
            wait = wizard.pump()
            if not wait:
                continue
            wizard.client.sleep(wait)
            if not wizard.watching:
                if watched:
                    print(file=sys.stderr)
                watched = False
                continue
            if not watched:                       # a new reversal: keystrokes typed before it do not count
                termios.tcflush(sys.stdin, termios.TCIFLUSH)
                print("watch the dial gauge; press Enter when the needle moves", file=sys.stderr)
                watched = True
            time.sleep(wait)                      # real time: a person is watching the needle
            print(f"\rdial gauge {wizard.gauge:+.4f}   ", end="", file=sys.stderr)
            ready, _, _ = select.select([sys.stdin], [], [], 0)
            if ready:
                sys.stdin.readline()
                wizard.mark()
    return wizard.state

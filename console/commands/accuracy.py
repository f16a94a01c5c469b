"""`mill-console accuracy [--profile P] [--ff] [--plain-dac] [--json]`: the seed's chapter 4 tests on the simulated mill."""

from __future__ import annotations

import sys

from console.commands.common import EXIT_OK, add_json_option, add_profile_option, emit_json, guarded, profile_or_exit


def add_arguments(parser) -> None:
    add_profile_option(parser)
    add_json_option(parser)
    parser.add_argument("--ff", action="store_true",
                        help="model-based feedforward: FF1 = 1/Kt, FF2 = tau_m/Kt from the profile")
    parser.add_argument("--plain-dac", action="store_true",
                        help="round each DAC sample on its own (default: carry the rounding error forward)")


@guarded
def run(args) -> int:
    profile = profile_or_exit(args.profile)
    from console.offline.accuracy import run_accuracy
    from console.offline.accuracy_table import format_report
    report = run_accuracy(profile, ff=args.ff, dac_error_feedback=not args.plain_dac,
                          progress=lambda what: print(f"  {what}", file=sys.stderr))
    if args.json:
        emit_json(report.to_json())
    else:
        sys.stdout.write(format_report(report, profile))
    return EXIT_OK

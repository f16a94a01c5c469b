"""`mill-console calibrate ballbar` options: plane, radius, feed, centre and the recording source."""

from __future__ import annotations

from console.commands.common import CliError


def add_ballbar_arguments(parser) -> None:
    parser.add_argument("--plane", type=str.upper, choices=("XY", "XZ", "YZ"), default="XY",
                        help="ballbar: the plane of the circle (default XY)")
    parser.add_argument("--radius", type=float, default=None, help="ballbar: circle radius (default 1 in / 25.4 mm)")
    parser.add_argument("--feed", type=float, default=None, help="ballbar: feed per minute (default half the maximum)")
    parser.add_argument("--center", default=None, metavar="A,B",
                        help="ballbar: circle centre in the plane's two axes (default the middle of their travel)")
    parser.add_argument("--source", choices=("linear_encoder", "encoder"), default="linear_encoder",
                        help="ballbar: record the table (linear encoder, what a ballbar sees) or the motor encoders")


def ballbar_options(args) -> dict:
    centre = None
    if args.center is not None:
        try:
            centre = tuple(float(v) for v in args.center.split(","))
        except ValueError:
            raise CliError(f"--center {args.center!r}: expected two numbers, e.g. 1.5,2") from None
        if len(centre) != 2:
            raise CliError(f"--center {args.center!r}: expected two numbers (the plane's axes)")
    return {"plane": args.plane, "radius": args.radius, "feed_per_min": args.feed, "centre": centre,
            "source": args.source}


def print_ballbar(wizard, result: dict) -> None:
    print(f"ballbar {result['plane']}, radius {result['radius']:g} {wizard.profile.unit_name}, "
          f"{result['feed_per_min']:g}/min, from the {result['source'].replace('_', ' ')}")
    for finding, value, fix in wizard.findings():
        print(f"  {finding:<17} {value:<34} fix: {fix}")
    for line in wizard.polar_text():
        print(line)

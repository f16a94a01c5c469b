"""`mill-console latency-test [--rate HZ] [--seconds S] [--json]`: can this PC keep the profile's sample rate?"""

from __future__ import annotations

import dataclasses
import os
import sys

from console.commands.common import EXIT_OK, EXIT_USAGE, CliError, add_json_option, emit_json, guarded, \
    profile_or_exit

DEFAULT_PROFILE = "bench-mill-mm"      # the modern 1 kHz mill: the demanding case
BAR_WIDTH = 30


def add_arguments(parser) -> None:
    parser.add_argument("--profile", default=DEFAULT_PROFILE, metavar="NAME|PATH",
                        help=f"machine profile whose axes the cycle runs (default: {DEFAULT_PROFILE})")
    parser.add_argument("--rate", type=float, default=None, metavar="HZ", help="sample rate (default: the profile's)")
    parser.add_argument("--seconds", type=float, default=10.0, metavar="S", help="per measurement (default 10)")
    add_json_option(parser)


@guarded
def run(args) -> int:
    from console.engine.latency import Figures, histogram, run_bare_clock, run_cycle, verdict
    profile = profile_or_exit(args.profile)
    rate = profile.sample_hz if args.rate is None else args.rate
    if not (10.0 <= rate <= 20000.0):
        raise CliError(f"--rate {args.rate:g} is outside 10..20000 Hz", EXIT_USAGE)
    if not (0.5 <= args.seconds <= 3600.0):
        raise CliError(f"--seconds {args.seconds:g} is outside 0.5..3600", EXIT_USAGE)
    profile = dataclasses.replace(profile, sample_hz=rate)
    print(f"latency test: {rate:g} Hz, {args.seconds:g} s of the bare clock, then {args.seconds:g} s of the "
          f"full cycle ({profile.name} on the simulated card, x jogging)", file=sys.stderr)
    bare_policy, bare = run_bare_clock(rate, args.seconds)
    cycle = run_cycle(profile, args.seconds)
    b, c, cpu = Figures.of(bare), Figures.of(cycle["lateness"]), Figures.of(cycle["cpu"])
    word, reason = verdict(rate, c, cpu, cycle["overruns"])
    result = {"rate_hz": rate, "seconds": args.seconds, "bare": b.to_json(), "cycle": c.to_json(),
              "cycle_cpu_us": {"p50": cpu.p50_us, "p99": cpu.p99_us, "max": cpu.max_us},
              "overruns": cycle["overruns"], "verdict": word, "reason": reason,
              "policy": {"bare": bare_policy, "cycle": cycle["policy"]},
              "samples": {"bare": int(len(bare)), "cycle": int(len(cycle["lateness"]))},
              "load_average": os.getloadavg()[0]}
    if args.json:
        emit_json(result)
    else:
        _print(result, histogram(bare), histogram(cycle["lateness"]))
    return EXIT_OK


def _print(r: dict, bare_hist: list[int], cycle_hist: list[int]) -> None:
    from console.engine.latency import HISTOGRAM_EDGES_US
    out = sys.stdout
    out.write(f"{'':14} {'p50':>9} {'p99':>9} {'p99.9':>9} {'max':>9}\n")
    for label, f in (("bare clock", r["bare"]), ("full cycle", r["cycle"])):
        out.write(f"{label + ' late':14} {f['p50_us']:>6.1f} us {f['p99_us']:>6.1f} us {f['p999_us']:>6.1f} us "
                  f"{f['max_us']:>6.1f} us\n")
    cpu = r["cycle_cpu_us"]
    out.write(f"{'cycle CPU':14} {cpu['p50']:>6.1f} us {cpu['p99']:>6.1f} us {'':>9} {cpu['max']:>6.1f} us\n")
    out.write(f"overruns {r['overruns']}, period {1e6 / r['rate_hz']:.0f} us, load average {r['load_average']:.1f}; "
              f"policy: {r['policy']['cycle']}\n\nlateness histogram (samples)\n")
    peak = max(max(bare_hist), max(cycle_hist), 1)
    for i, (nb, nc) in enumerate(zip(bare_hist, cycle_hist)):
        lo, hi = HISTOGRAM_EDGES_US[i], HISTOGRAM_EDGES_US[i + 1]
        label = f"{lo:g}-{hi:g} us" if hi != float("inf") else f">{lo:g} us"
        out.write(f"{label:>13}  bare {_bar(nb, peak)} {nb:>7}   cycle {_bar(nc, peak)} {nc:>7}\n")
    out.write(f"\nverdict: {r['verdict']}\n  {r['reason']}\n")


def _bar(n: int, peak: int) -> str:
    import math
    width = 0 if n == 0 else max(1, round(BAR_WIDTH * math.log1p(n) / math.log1p(peak)))
    return ("#" * width).ljust(BAR_WIDTH)

"""`mill-console bench [NAME ...]`: run bench/bench_<name>.py files, each printing what it measured."""

from __future__ import annotations

import importlib.util
import sys
import time
from pathlib import Path

BENCH_DIR = Path(__file__).resolve().parents[2] / "bench"


def add_arguments(parser) -> None:
    parser.add_argument("names", nargs="*", metavar="NAME",
                        help="benchmarks to run (default: all); e.g. gcode motion sim engine serial ui")
    parser.add_argument("--quick", action="store_true", help="shorter runs (smoke-test the benchmarks)")


def available() -> dict[str, Path]:
    return {p.stem.removeprefix("bench_"): p for p in sorted(BENCH_DIR.glob("bench_*.py"))}


def run(args) -> int:
    benches = available()
    unknown = [n for n in args.names if n not in benches]
    if unknown:
        print(f"mill-console bench: unknown benchmark(s) {', '.join(unknown)}; "
              f"available: {', '.join(benches)}", file=sys.stderr)
        return 2
    for name in args.names or list(benches):
        print(f"\n=== bench {name} ===", flush=True)
        start = time.perf_counter()
        spec = importlib.util.spec_from_file_location(f"bench_{name}", benches[name])
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        module.run(quick=args.quick)
        print(f"(bench {name} took {time.perf_counter() - start:.1f} s)", flush=True)
    return 0

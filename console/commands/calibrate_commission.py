"""`mill-console calibrate commission`: the stages in order; each proposal as a before/after table, saved on yes."""

from __future__ import annotations

import sys

from console.commands.common import EXIT_USAGE, CliError


def commission_options(args) -> dict:
    if not args.auto and not sys.stdin.isatty():
        raise CliError("commissioning asks before each save: run it in a terminal, or pass --auto (yes to every "
                       "proposal)", EXIT_USAGE)
    axes = ("x", "y") if args.axis is None else (args.axis,)
    span = {k: v for k, v in (("start", args.start), ("end", args.end), ("spacing", args.spacing)) if v is not None}
    return {"pitch_axes": axes, "pitch_range": {a: span for a in axes}}


def drive_commission(wizard, args) -> str:
    """Run each measuring step; at each save step show the table and ask (or, with --auto, answer yes)."""
    while wizard.state == "waiting":
        step = wizard.step
        if step.skip is not None:
            _print_table(wizard, step)
            if not (args.auto or _ask("save these values? [y/N] ")):
                wizard.decline()
                continue
        else:
            print(f"-- {step.title}" + (f": {step.moves}" if step.moves else ""), file=sys.stderr)
        wizard.confirm()
        while wizard.state in ("running", "cancelling"):
            wait = wizard.pump()
            if wait:
                wizard.client.sleep(wait)
    return wizard.state


def _print_table(wizard, step) -> None:
    rows = wizard.proposal()
    print(f"-- {step.title}", file=sys.stderr)
    if not rows:
        print("   (no change proposed)", file=sys.stderr)
    for key, before, after in rows:
        print(f"   {key:<32} {_fmt(before):>14} -> {_fmt(after):<14}", file=sys.stderr)


def _fmt(value) -> str:
    if isinstance(value, list):
        return f"{len(value)} rows"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def _ask(prompt: str) -> bool:
    try:
        return input(prompt).strip().lower().startswith("y")
    except EOFError:
        return False


def print_commission(wizard, result: dict) -> None:
    for label, stage in result["stages"].items():
        changes = ", ".join(f"{c['key']} {c['before']} -> {c['after']}" for c in stage["changes"]) or "no change"
        print(f"{label:<12} {'saved' if stage['saved'] else 'not saved':<10} {changes}")
    for name, row in result.get("sim_check", {}).items():
        print(f"  {name:<28} " + "  ".join(f"{k} {v}" for k, v in row.items()))
    print(f"profile: {result['profile']}")

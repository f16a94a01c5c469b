"""Command dispatch: name + arguments -> (ok, reason), or a Later; bad arguments are refused, never raised."""

from __future__ import annotations

from console.engine import commands as c
from console.engine.commands import Later
from console.engine import program_commands as p

HANDLERS = {
    "estop": c.estop, "estop_reset": c.estop_reset, "machine_on": c.machine_on, "machine_off": c.machine_off,
    "reset": c.reset, "abort": c.abort, "home": c.home, "jog": c.jog, "jog_increment": c.jog_increment,
    "jog_stop": c.jog_stop, "set_jog_feed": c.set_jog_feed, "open_loop": c.open_loop, "set_axis": c.set_axis,
    "set_backlash_comp": c.set_backlash_comp, "touch_off": c.touch_off, "spindle": c.spindle,
    "set_feed_override": c.set_feed_override, "set_rapid_override": c.set_rapid_override,
    "set_single_block": c.set_single_block,
    "program_begin": p.program_begin, "program_chunk": p.program_chunk, "program_end": p.program_end,
    "run": p.run, "step": p.step, "hold": p.hold, "resume": p.resume, "mdi": p.mdi,
}
# Sent by the client wrapper, never by users: load_program arrives as begin/chunk/end.
INTERNAL = {"program_begin", "program_chunk", "program_end"}


def handle(eng, name: str, args: dict) -> tuple[bool, str] | Later:
    """(ok, reason), or a Later for a command that finishes in a later sample (a serial card's reset):
    the clock polls it once per sample, after the cycle, and acks it when poll() has the outcome."""
    fn = HANDLERS.get(name)
    if fn is None:
        return False, f"unknown command {name!r}"
    try:
        later = fn(eng, **args)
        if isinstance(later, Later):
            return later
    except c.Refused as exc:
        return False, str(exc)
    except TypeError as exc:                 # wrong or missing arguments
        return False, f"bad arguments for {name}: {exc}"
    except Exception as exc:                 # never let a command take the loop down
        return False, f"{name} failed: {type(exc).__name__}: {exc}"
    return True, ""


def poll(later: Later) -> tuple[bool, str] | None:
    """A Later's outcome, None while it runs; a poll that raises is refused like a command that does."""
    try:
        return later.poll()
    except Exception as exc:
        return False, f"{later.name} failed: {type(exc).__name__}: {exc}"

"""Engine helpers the wizards share: checked commands, power on, homing, moves, waiting for rest."""

from __future__ import annotations

from typing import Callable, Iterator

from console.calibration.wizard import WizardError
from console.profile.schema import axis_index  # noqa: F401  (the wizards import it from here)

POLL_S = 0.02          # how often a waiting step looks at the status
STILL_VEL = 1e-9


def units_per_inch(profile) -> float:
    """Profile units in one inch: the wizards' sizes are written in inches (the seed's machine)."""
    return 25.4 if profile.units == "mm" else 1.0


def command(client, name: str, **args) -> None:
    """Send a command; a refusal becomes a WizardError naming the command and the reason."""
    ack = client.command(name, **args)
    if not ack.ok:
        raise WizardError(f"the engine refused {name}: {ack.reason or 'no reason given'}")


def wait_until(client, done: Callable[[object], bool], timeout_s: float, what: str,
               poll_s: float = POLL_S) -> Iterator[float]:
    """Yield engine time until done(status); a latched fault or the timeout fails the step."""
    waited = 0.0
    while True:
        status = client.status()
        if status.fault:
            raise WizardError(f"fault while {what}: {status.fault}")
        if done(status):
            return
        if waited >= timeout_s:
            raise WizardError(f"timed out after {timeout_s:.0f} s while {what}")
        yield poll_s
        waited += poll_s


def power_on(client) -> Iterator[float]:
    """ESTOP -> OFF -> IDLE, as an operator would; a latched fault is not reset for them."""
    status = client.status()
    if status.fault or status.state == "FAULT":
        raise WizardError(f"the machine has a fault: {status.fault or 'reset it first'}")
    if status.state == "ESTOP":
        command(client, "estop_reset")
        yield from wait_until(client, lambda s: s.state != "ESTOP", 2.0, "resetting E-stop")
    if client.status().state == "OFF":
        command(client, "machine_on")
        yield from wait_until(client, lambda s: s.enabled, 2.0, "switching the machine on")


def home(client, axes: tuple[str, ...]) -> Iterator[float]:
    """Home the axes not yet homed, one at a time, waiting for each."""
    for axis in axes:
        i = axis_index(axis)
        if client.status().homed[i]:
            continue
        command(client, "home", axis=axis)
        yield from wait_until(client, lambda s: s.homed[i] and s.state != "HOMING", 600.0, f"homing {axis}")


def at_rest(status) -> bool:
    return status.state not in ("JOG", "HOMING", "AUTO", "MDI")


def settle(client, seconds: float) -> Iterator[float]:
    """Let the loop settle with the reference at rest."""
    left = seconds
    while left > 1e-12:
        step = min(POLL_S, left)
        yield step
        left -= step


def move_by(client, axis: str, distance: float, feed_per_min: float, *, settle_s: float = 0.2,
            timeout_s: float | None = None) -> Iterator[float]:
    """Incremental jog of one axis at a feed, then wait until the reference rests and settle."""
    command(client, "set_jog_feed", feed=feed_per_min)
    command(client, "jog_increment", axis=axis, step=distance)
    expect_s = abs(distance) / (feed_per_min / 60.0)
    yield from wait_until(client, at_rest, timeout_s or 3.0 * expect_s + 5.0, f"moving {axis}")
    yield from settle(client, settle_s)


def table_reading(status, axis: str) -> float:
    value = status.table_pos[axis_index(axis)]
    if value is None:
        raise WizardError(f"the card has no table-side sensor (dial gauge or linear encoder) on {axis}")
    return float(value)


def run_program(client, profile, lines: list[str], watch: set[int], what: str,
                timeout_s: float) -> Iterator[float]:
    """Run G-code lines (ngc) through the planner; returns {line: [status, ...]} sampled every period.

    Programs, unlike jogs, get the planner's backlash compensation, and they
    need every axis homed.
    """
    from console.gcode import decode_text
    status = client.status()
    program = decode_text("\n".join(lines) + "\n", profile, "ngc", start=status.commanded_pos)
    if program.errors:
        raise WizardError(f"{what}: program refused: {program.errors[0].message}")
    ack = client.load_program(program.blocks, what)
    if not ack.ok:
        raise WizardError(f"the engine refused the {what} program: {ack.reason}")
    command(client, "run")
    seen: dict[int, list] = {line: [] for line in watch}
    period = profile.period_s
    waited = 0.0
    yield period
    while True:
        status = client.status()
        if status.fault:
            raise WizardError(f"fault during {what}: {status.fault}")
        if status.state != "AUTO":
            return seen
        if status.line in seen:
            seen[status.line].append(status)
        if waited > timeout_s:
            command(client, "abort")
            raise WizardError(f"the {what} program did not finish in {timeout_s:.0f} s")
        yield period
        waited += period

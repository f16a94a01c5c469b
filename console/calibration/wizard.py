"""Wizard step machinery: each step says what will move and waits for confirmation; cancel changes nothing saved.

A step's body is a generator that drives the engine and yields the seconds of
engine time it wants to pass before it resumes. The driver decides how time
passes: the CLI calls `client.sleep(s)`, the Calibrate screen pumps the step
from a timer so the UI stays live and Esc can cancel between yields.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterator

from console.profile import ProfileError, save_profile_values

StepBody = Callable[[], Iterator[float]]


class WizardError(Exception):
    """The engine refused a command or a measurement failed; the message says why."""


@dataclass
class Step:
    title: str
    moves: str            # what will move when the operator confirms ("" when nothing moves)
    body: StepBody
    skip: Callable[[], None] | None = None   # a step the operator may decline and go on (the answer "no")


class Wizard:
    """Base of every wizard: a list of steps, run one at a time on confirmation."""

    name = "wizard"

    def __init__(self, client, profile, *, profile_path: str | Path | None = None, save: bool = True):
        self.client = client
        self.profile = profile
        self.profile_path = Path(profile_path or profile.path)
        self.log: list[str] = []
        self.error = ""
        self.progress = ""          # what the running step is doing now, for a live line (the screen shows it)
        self.saved_path: Path | None = None
        self._undo: list[Callable[[], None]] = []
        self.steps: list[Step] = self.build_steps()
        if save:
            self.steps.append(Step("Save to the profile", "", self._save_body))
        self.index = 0
        self.state = "waiting"      # waiting | running | cancelling (stopping) | done | cancelled | failed
        self._after_stop = "cancelled"
        self._gen: Iterator[float] | None = None

    # --- to be provided by each wizard ---
    def build_steps(self) -> list[Step]:
        raise NotImplementedError

    def updates(self) -> dict[str, Any]:
        """Dotted profile keys -> proposed values (what Save writes)."""
        return {}

    def result(self) -> dict[str, Any]:
        return {}

    def after_save(self) -> None:
        """Bring the engine's run-time values in line with what was just saved (when they differ)."""

    # --- driving ---
    @property
    def step(self) -> Step | None:
        return self.steps[self.index] if self.index < len(self.steps) else None

    def confirm(self) -> None:
        """The operator agreed to the current step: start it."""
        if self.state != "waiting" or self.step is None:
            return
        self._gen = self.step.body()
        self.state = "running"
        self.progress = ""

    def decline(self) -> None:
        """The operator said no to a step that may be skipped: undo what it offered and go on."""
        if self.state != "waiting" or self.step is None or self.step.skip is None:
            return
        self.step.skip()
        self.index += 1
        self.state = "waiting" if self.index < len(self.steps) else "done"

    def pump(self) -> float | None:
        """Advance the running step to its next wait; None when it is not running any more."""
        if self.state not in ("running", "cancelling") or self._gen is None:
            return None
        try:
            return float(next(self._gen))
        except StopIteration:
            self._gen = None
            if self.state == "cancelling":
                self.state = self._after_stop
                return None
            self.index += 1
            self.state = "waiting" if self.index < len(self.steps) else "done"
            return None
        except Exception as exc:  # noqa: BLE001 - a wizard must end "failed" with a reason, never crash the UI
            reason = str(exc) if isinstance(exc, (WizardError, ProfileError)) else f"{type(exc).__name__}: {exc}"
            if self.state == "cancelling":
                self.note(f"while cancelling: {reason}")
                self._run_undo()
                self._gen, self.state = None, self._after_stop
                return None
            self._fail(reason)
            return None

    def cancel(self) -> None:
        """Stop at once; once the axes are at rest undo the runtime changes. The profile file is not touched.

        The engine takes parameter changes only at rest, so a cancel during a
        move goes through "cancelling" (pump it) before it is "cancelled".
        """
        if self.state in ("done", "cancelled", "cancelling", "failed"):
            return
        if self._gen is not None:
            self._gen.close()
        self._stop_motion()
        if self.state == "running":
            self._gen = self._cancel_body()
            self._after_stop = "cancelled"
            self.state = "cancelling"
        else:
            self._gen = None
            self._run_undo()
            self.state = "cancelled"

    def _cancel_body(self) -> Iterator[float]:
        from console.calibration.machine import at_rest, wait_until
        yield from wait_until(self.client, at_rest, 30.0, "stopping")
        self._run_undo()

    def run_to_end(self, confirm: Callable[[Step], bool] = lambda step: True,
                   sleep: Callable[[float], None] | None = None) -> str:
        """CLI driver: confirm each step with `confirm`, let engine time pass with `sleep`."""
        sleep = sleep or self.client.sleep
        while self.state == "waiting":
            if not confirm(self.step):
                self.cancel()
                break
            self.confirm()
            while self.state in ("running", "cancelling"):
                wait = self.pump()
                if wait:
                    sleep(wait)
        return self.state

    # --- helpers for the wizards ---
    def note(self, text: str) -> None:
        self.log.append(text)

    def on_cancel(self, undo: Callable[[], None]) -> None:
        """Register a runtime change to undo if the wizard is cancelled or fails."""
        self._undo.append(undo)

    def _fail(self, reason: str) -> None:
        """Stop, then (once at rest) undo the runtime changes, as a cancel does, and end "failed"."""
        self.error = reason
        self._stop_motion()
        self._gen = self._cancel_body()
        self._after_stop = "failed"
        self.state = "cancelling"

    def _run_undo(self) -> None:
        for undo in reversed(self._undo):
            try:
                acks = undo()
            except Exception as exc:  # noqa: BLE001 - undo must try every change
                self.note(f"undo failed: {exc}")
                continue
            for ack in acks if isinstance(acks, tuple) else (acks,):
                if getattr(ack, "ok", True) is False:
                    self.note(f"undo refused: {ack.reason}")
        self._undo.clear()

    def _stop_motion(self) -> None:
        """Whatever moves decelerates to a stop: jogs, open-loop steps, the check programs."""
        for name in ("jog_stop", "abort"):
            try:
                self.client.command(name)
            except Exception as exc:  # noqa: BLE001 - best effort while stopping
                self.note(f"{name} failed: {exc}")

    def _save_body(self) -> Iterator[float]:
        values = self.updates()
        if not values:
            raise WizardError("nothing to save")
        self.saved_path = save_profile_values(self.profile_path, values)
        self._undo.clear()      # saved: the runtime values now match the file
        self.after_save()
        self.note(f"saved {', '.join(values)} to {self.saved_path} (previous kept as .bak)")
        return
        yield 0.0  # a generator, like every step body

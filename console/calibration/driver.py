"""Pump a wizard from a UI timer: on a virtual clock run engine time in a budget, on a real one wait it out."""

from __future__ import annotations

import time
from typing import Callable


def is_virtual(client) -> bool:
    """A virtual client runs cycles when told to (`cycles`); a process client's clock runs by itself."""
    return callable(getattr(client, "cycles", None))


class Driver:
    """tick() does a bounded amount of the running step and returns; the UI stays live between ticks.

    paced(): a predicate; while it holds, engine time is kept to wall time even
    on a virtual clock, so a person can watch a dial gauge and react.
    """

    def __init__(self, wizard, *, clock: Callable[[], float] = time.monotonic,
                 paced: Callable[[], bool] = lambda: False):
        self.wizard = wizard
        self.virtual = is_virtual(wizard.client)
        self.clock = clock
        self.paced = paced
        self._resume_at = 0.0

    def tick(self, budget_s: float = 0.03, engine_budget_s: float | None = None) -> None:
        """Run the step for at most budget_s of wall time (and, if given, engine_budget_s of engine time)."""
        w = self.wizard
        start = self.clock()
        engine_s = 0.0
        while w.state in ("running", "cancelling"):
            now = self.clock()
            if now - start > budget_s or (engine_budget_s is not None and engine_s >= engine_budget_s):
                return
            slow = self.paced() or not self.virtual
            if slow and now < self._resume_at:
                return
            wait = w.pump()
            if not wait:
                continue
            if self.virtual:
                w.client.sleep(wait)
                engine_s += wait
            if slow:
                self._resume_at = now + wait
                return

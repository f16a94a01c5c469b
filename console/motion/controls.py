"""Operator controls of the planner: overrides, single block, feed hold, resume, abort, events."""

from __future__ import annotations

from enum import Enum

from console.motion import ops as O

_SETTLE = -1                   # pseudo op: offset ramps finishing after the last move


class PlannerState(str, Enum):
    RUNNING = "RUNNING"
    HOLDING = "HOLDING"        # decelerating for hold or abort
    HELD = "HELD"              # stopped on the path; resume() continues
    STEP_WAIT = "STEP_WAIT"    # single block: waiting for step()
    STOPPED = "STOPPED"        # M0/M1: waiting for resume()
    DONE = "DONE"


_WAITING = (PlannerState.HELD, PlannerState.STEP_WAIT, PlannerState.STOPPED)


class PlannerControls:
    """Mixed into Planner: the commands an operator (through the engine) gives it."""

    def set_feed_override(self, f: float) -> None:
        f = min(max(float(f), 0.0), 1.5)
        if f != self._fo:
            self._fo = f
            self._override_changed(rapid=False)

    def set_rapid_override(self, f: float) -> None:
        f = min(max(float(f), 0.0), 1.0)
        if f != self._ro:
            self._ro = f
            self._override_changed(rapid=True)

    def _override_changed(self, rapid: bool) -> None:
        """A running move this override applies to continues sample by sample (speed.py)."""
        if self._run is not None:
            self._run.set_overrides(self._fo, self._ro)
            return
        op = self._op
        if op is not None and op.kind == O.MOVE and op.is_rapid == rapid:
            self._nominal = False

    def set_single_block(self, on: bool) -> None:
        self._single = bool(on)
        if self._single and self._run is not None:
            self._end_run_at_block_end()        # run_hookup.py: not only after what is queued

    def set_optional_stop(self, on: bool) -> None:
        """M1 stops only while this switch is on (default on)."""
        self._optional_stop = bool(on)

    def step(self) -> None:
        if self.state is PlannerState.STEP_WAIT:
            self.state = PlannerState.RUNNING

    def hold(self) -> None:
        if self.state is not PlannerState.RUNNING:
            return
        self._hold = True
        self._stop_motion()

    def resume(self) -> None:
        st = self.state
        if st in (PlannerState.HELD, PlannerState.HOLDING) and not self._abort:
            self._hold = False
            if self._op is not None and self._op.kind != O.DWELL:
                self._nominal = False           # the rest of the move follows speed.py
            self.state = PlannerState.RUNNING
        elif st is PlannerState.STOPPED:
            self.state = PlannerState.RUNNING
        elif st is PlannerState.STEP_WAIT:
            self.step()

    def abort(self) -> None:
        if self.state is PlannerState.DONE:
            return
        self._abort = True
        if self.state in _WAITING:
            self._finish()
        else:
            self._stop_motion()

    def pop_events(self) -> list[tuple[str, int, float]]:
        ev, self._events = self._events, []
        return ev

    def _stop_motion(self) -> None:
        op = self._op
        if op is not None and op.kind in (O.MOVE, O.TAKEUP) and self._v > 0.0:
            self._nominal = False
            self.state = PlannerState.HOLDING
        elif op is not None and op.kind == _SETTLE:
            self.state = PlannerState.HOLDING
        else:
            self._rest_now()

    def _rest_now(self) -> None:
        """Hold/abort with the path already at rest."""
        if self._abort:
            self._finish()
        else:
            self.state = PlannerState.HELD

    def _finish(self) -> None:
        self.state = PlannerState.DONE
        self._op = None
        self._run = None
        self.feed_per_min = 0.0
        self._events.append(("end", self.line, -1.0 if self._abort else 0.0))


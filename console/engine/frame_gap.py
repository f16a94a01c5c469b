"""The longest gap between two frames the engine sent its card: since start, per run, per task state."""

from __future__ import annotations

import time

from console.engine.api import AutoState, TaskState

WARN_EVERY_S = 1.0        # at most one gap warning per second (a loaded machine would flood the events)


def state_label(state, auto_state) -> str:
    """"AUTO:STOPPED", "IDLE", ...: the task state a gap happened in."""
    auto = getattr(auto_state, "value", "NONE")
    return state.value if auto == "NONE" else f"{state.value}:{auto}"


def _labels() -> tuple[tuple, ...]:
    """Every (state, auto_state) the engine can be in; the AUTO/MDI sub-states each get their own."""
    out = [(s, AutoState.NONE) for s in TaskState]
    out += [(s, a) for s in (TaskState.AUTO, TaskState.MDI) for a in AutoState if a != AutoState.NONE]
    return tuple(out)


GAP_STATES = _labels()
GAP_LABELS = tuple(state_label(s, a) for s, a in GAP_STATES)   # the status vector's frame_gaps_ms order
_SLOT = {key: i for i, key in enumerate(GAP_STATES)}


class FrameGaps:
    """sent() after every card write; a gap is charged to the task state the engine was in when it began.

    warn_above_s: half the card's watchdog (None: the card has no watchdog; gaps are only measured).
    The clock is the wall clock on both engine clocks: a card's watchdog runs on real time.
    """

    def __init__(self, warn_above_s: float | None, clock=time.perf_counter):
        self.clock = clock
        self.warn_above_s = warn_above_s
        self.max_s = 0.0                  # since the engine started
        self.run_max_s = 0.0              # since the last program start (new_run)
        self.by_state_s = [0.0] * len(GAP_STATES)   # longest gap begun in each state, GAP_LABELS order
        self.warnings = 0                 # gaps above warn_above_s, reported or not
        self.held_back = 0                # of those, not reported (WARN_EVERY_S) since the last report
        self.began_in = ""                # label of the state the reported gap began in
        self._last_s: float | None = None
        self._slot = 0
        self._warned_at_s: float | None = None
        self._key = (None, None, 0)           # (state, auto_state, slot) of the last sent(): no hashing per frame
        self._status_ms: tuple | None = None  # status_ms(), until a figure changes

    def pause(self) -> None:
        """The clock stops on purpose (the virtual client between two sleep() calls): no gap across it."""
        self._last_s = None

    def new_run(self) -> None:
        self.run_max_s = 0.0
        self._status_ms = None

    def sent(self, state, auto_state) -> float:
        """A frame went out now. Returns the gap (s) when it is to be warned about, else 0.0."""
        now = self.clock()
        last, began = self._last_s, self._slot
        key = self._key
        if state is key[0] and auto_state is key[1]:
            slot = key[2]
        else:
            slot = _SLOT.get((state, auto_state))
            slot = slot if slot is not None else _SLOT[(state, AutoState.NONE)]
            self._key = (state, auto_state, slot)
        self._last_s, self._slot = now, slot
        if last is None:
            return 0.0
        gap = now - last
        if gap > self.run_max_s:
            self.run_max_s = gap
            self.max_s = max(self.max_s, gap)
            self._status_ms = None
        if gap > self.by_state_s[began]:
            self.by_state_s[began] = gap
            self._status_ms = None
        if self.warn_above_s is None or gap <= self.warn_above_s:
            return 0.0
        self.warnings += 1
        if self._warned_at_s is not None and now - self._warned_at_s < WARN_EVERY_S:
            self.held_back += 1
            return 0.0
        self._warned_at_s = now
        self.began_in = GAP_LABELS[began]
        return gap

    def warning_text(self, gap_s: float) -> str:
        """The warning for the gap sent() just returned (and how many were held back before it)."""
        more = f"; {self.held_back} more since the last warning" if self.held_back else ""
        self.held_back = 0
        return (f"frame gap {gap_s * 1e3:.1f} ms in {self.began_in}: above half the card's watchdog "
                f"({self.warn_above_s * 2e3:.0f} ms){more}")

    def status_ms(self) -> tuple:
        """(longest ms, longest this run ms, *by_state_ms()): the status vector's part, rebuilt on a change."""
        out = self._status_ms
        if out is None:
            out = self._status_ms = (self.max_s * 1e3, self.run_max_s * 1e3, *self.by_state_ms())
        return out

    def by_state_ms(self) -> list[float]:
        """Longest gap begun in each state, ms, in GAP_LABELS order (0: no gap measured there)."""
        return [g * 1e3 for g in self.by_state_s]


def gaps_by_label(values_ms) -> dict[str, float]:
    """The states a gap was measured in, label -> ms (status and reports)."""
    return {label: round(float(v), 2) for label, v in zip(GAP_LABELS, values_ms) if v > 0.0}

"""The longest gap between two frames the engine sent its card: since start, per run, per task state."""

from __future__ import annotations

import time

from console.engine.api import AutoState, TaskState
from console.engine.phases import READ

WARN_EVERY_S = 1.0        # at most one gap warning per second (a loaded machine would flood the events)
# What the real-clock loop does between two frames, in order (process_main marks the end of each):
LOOP_STEPS = ("commands", "publish", "acks", "collector", "sleep")
COMMANDS, PUBLISH, ACKS, COLLECTOR, SLEEP = range(len(LOOP_STEPS))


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

    def __init__(self, warn_above_s: float | None, clock=time.perf_counter, cpu_clock=None):
        self.clock = clock
        # The CPU clock: None, the loop sets cpu_s at each sample's start (it reads thread_time there anyway;
        # one more thread_time per frame is a ~1 us syscall, a fifth of the write phase). None and unset: no CPU.
        self.cpu_clock = cpu_clock
        self.cpu_s: float | None = None
        # Where a warned gap went (the real-clock loop marks its steps; the virtual client does not):
        self.marks = [0.0] * len(LOOP_STEPS)   # clock() at the end of each loop step, its last time
        self.late_s = 0.0                 # how late the loop woke for the sample that sent this frame
        self.command = ""                 # the last command handled
        self.read_ns = None               # the engine's phase list (read phase: waiting for the card)
        self.where = ""                   # the breakdown of the last warned gap
        self._cpu_s: float | None = None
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

    def mark(self, step: int) -> None:
        """The loop finished `step` (LOOP_STEPS) now."""
        self.marks[step] = self.clock()

    def pause(self) -> None:
        """The clock stops on purpose (the virtual client between two sleep() calls): no gap across it."""
        self._last_s = None

    def new_run(self) -> None:
        self.run_max_s = 0.0
        self._status_ms = None

    def sent(self, state, auto_state) -> float:
        """A frame went out now. Returns the gap (s) when it is to be warned about, else 0.0."""
        now = self.clock()
        cpu_s, cpu_before = self.cpu_clock() if self.cpu_clock is not None else self.cpu_s, self._cpu_s
        self._cpu_s = cpu_s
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
        self.where = self._where(last, now, None if cpu_s is None or cpu_before is None else cpu_s - cpu_before)
        return gap

    def _where(self, last: float, now: float, cpu_s: float | None) -> str:
        """ms per loop step between the two frames, how late the loop woke, and the CPU time of it all:
        a gap of sleep/late with little CPU is the OS not running the engine; one in a step is its work."""
        cpu = "" if cpu_s is None else f"CPU {cpu_s * 1e3:.1f} ms"
        if not any(last <= m <= now for m in self.marks):
            return cpu
        parts, t = [], last
        for name, m in zip(LOOP_STEPS, self.marks):
            if last <= m <= now:
                named = f" ({self.command})" if name == "commands" and self.command else ""
                parts.append(f"{name}{named} {(m - t) * 1e3:.1f}")
                t = m
        read = f", of it read {self.read_ns[READ] / 1e6:.1f}" if self.read_ns is not None else ""
        parts.append(f"cycle {(now - t) * 1e3:.1f}{read}")
        return f"{', '.join(parts)} ms; woke {self.late_s * 1e3:.1f} ms late" + (f"; {cpu}" if cpu else "")

    def warning_text(self, gap_s: float) -> str:
        """The warning for the gap sent() just returned (and how many were held back before it)."""
        more = f"; {self.held_back} more since the last warning" if self.held_back else ""
        self.held_back = 0
        where = f" [{self.where}]" if self.where else ""
        return (f"frame gap {gap_s * 1e3:.1f} ms in {self.began_in}: above half the card's watchdog "
                f"({self.warn_above_s * 2e3:.0f} ms){more}{where}")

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

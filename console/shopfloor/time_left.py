"""Estimated time left of the running program: the verify estimate less the engine time spent running it."""

from __future__ import annotations

UNKNOWN = -1.0


class TimeLeft:
    """Engine time in AUTO/RUNNING counts against the estimate; holds, stops and waits do not."""

    def __init__(self):
        self.program = ""
        self.estimate_s: float | None = None
        self.running_s = 0.0
        self._last_t: float | None = None

    def announce(self, program: str, estimate_s: float | None) -> None:
        self.program, self.estimate_s, self.running_s, self._last_t = program, estimate_s, 0.0, None

    def update(self, st) -> float:
        if self.estimate_s is None or not st.program_name or not self.program.endswith(st.program_name):
            self._last_t = None
            return UNKNOWN
        running = st.state.value == "AUTO" and st.auto_state.value == "RUNNING"
        if running and self._last_t is not None:
            self.running_s += max(0.0, st.time_s - self._last_t)
        self._last_t = st.time_s if running else None
        return max(0.0, self.estimate_s - self.running_s)

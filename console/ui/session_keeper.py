"""The console's session across restarts: work offsets put back once the engine is up, saved when they change,
and the programs opened remembered (session_state.py stores them; no Textual)."""

from __future__ import annotations

from console.engine.api import TaskState
from console.ui.session_state import SessionState, load_state, save_state


def same_offset(a, b) -> bool:
    return a is not None and b is not None and all(abs(x - y) < 1e-9 for x, y in zip(a, b))


class SessionKeeper:
    def __init__(self, profile, link, say, persist: bool = True):
        self.profile = profile
        self.link = link
        self.say = say
        self.persist = persist
        self.state = load_state(profile.name) if persist else SessionState()
        self._offset_pending = self.state.work_offset is not None

    def restore_offsets(self, status) -> None:
        """The first time the engine is OFF or IDLE: the stored work offsets go back as touch-offs."""
        if not self._offset_pending or status.state not in (TaskState.OFF, TaskState.IDLE):
            return
        self._offset_pending = False
        stored = self.state.work_offset
        for i, axis in enumerate("xyz"):
            self.link.send("touch_off", axis=axis, value=status.machine_pos[i] - stored[i])
        self.say("work offsets restored: " + " ".join(f"{a.upper()}{v:+.4f}" for a, v in zip("xyz", stored)))

    def note_offsets(self, status) -> None:
        """Save the engine's work offsets when they changed (not before the stored ones went back)."""
        offset = tuple(status.work_offset)
        if self.persist and not self._offset_pending and not same_offset(offset, self.state.work_offset):
            self.state.work_offset = offset
            self._save()

    def remember(self, path: str) -> None:
        if self.persist and path:
            self.state.remember(path)
            self._save()

    def _save(self) -> None:
        problem = save_state(self.profile.name, self.state)
        if problem:
            self.say(problem, "warning")

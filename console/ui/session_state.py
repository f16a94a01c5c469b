"""What survives a console restart, per profile: work offsets, the last program, recent files (never homed).

Kept in the user's config dir (profile/user_dir.py: NAME.state.json). The
homed state is never stored: the machine may have moved while it was off.
A missing or unreadable file is an empty state, never an error at start-up.
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass, field

from console.profile.user_dir import ensure_profiles_dir, user_file

RECENT_MAX = 10


@dataclass
class SessionState:
    work_offset: tuple[float, float, float] | None = None
    last_program: str = ""
    recent: list[str] = field(default_factory=list)
    problem: str = ""          # why the stored file could not be read ("" when fine); not saved

    def remember(self, path: str) -> None:
        self.last_program = path
        self.recent = [path] + [p for p in self.recent if p != path][:RECENT_MAX - 1]


def state_path(profile_name: str):
    return user_file(profile_name, "state.json")


def load_state(profile_name: str) -> SessionState:
    path = state_path(profile_name)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return SessionState()
    except (OSError, ValueError) as exc:
        return SessionState(problem=f"{path}: not read ({exc}); starting without stored offsets")
    return _from_dict(data, path)


def _from_dict(data, path) -> SessionState:
    state = SessionState()
    if not isinstance(data, dict):
        state.problem = f"{path}: not a JSON object; ignored"
        return state
    offset = data.get("work_offset")
    if isinstance(offset, list) and len(offset) == 3 and all(isinstance(v, (int, float)) for v in offset):
        state.work_offset = tuple(float(v) for v in offset)
    elif offset is not None:
        state.problem = f"{path}: work_offset is not three numbers; ignored"
    if isinstance(data.get("last_program"), str):
        state.last_program = data["last_program"]
    state.recent = [p for p in data.get("recent", []) if isinstance(p, str)][:RECENT_MAX]
    return state


def save_state(profile_name: str, state: SessionState) -> str:
    """Writes atomically; returns "" or why it could not be written."""
    data = {k: v for k, v in asdict(state).items() if k != "problem"}
    try:
        directory = ensure_profiles_dir()
        path = state_path(profile_name)
        tmp = directory / f".{path.name}.tmp"
        tmp.write_text(json.dumps(data, indent=1), encoding="utf-8")
        os.replace(tmp, path)
    except OSError as exc:
        return f"session state not saved: {exc}"
    return ""

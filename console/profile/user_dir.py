"""Where a user's own data lives: the XDG config directory, never the source tree."""

from __future__ import annotations

import os
from pathlib import Path

APP_DIR_NAME = "mill-console"


def config_dir() -> Path:
    """$XDG_CONFIG_HOME/mill-console, or ~/.config/mill-console (not created here)."""
    base = os.environ.get("XDG_CONFIG_HOME") or ""
    root = Path(base) if base and os.path.isabs(base) else Path.home() / ".config"
    return root / APP_DIR_NAME


def profiles_dir() -> Path:
    """The user's own profiles: a wizard's save goes here, `--profile NAME` looks here first."""
    return config_dir() / "profiles"


def user_profile_path(name: str) -> Path:
    return profiles_dir() / f"{name}.toml"


def user_file(profile_name: str, suffix: str) -> Path:
    """A file that belongs to one profile beside the user's copy: NAME.var, NAME.tbl, NAME.state.json."""
    return profiles_dir() / f"{profile_name}.{suffix.lstrip('.')}"


def ensure_profiles_dir() -> Path:
    path = profiles_dir()
    path.mkdir(parents=True, exist_ok=True)
    return path

"""Atomic profile saving: change dotted keys in place (comments kept), validate, fsync, rename, keep a backup.

A save never rewrites a shipped template (machine_profiles/): it writes the
user's own copy (profile/user_dir.py), created from the template. Symlinks are
followed to the real file; its mode is kept; a read-only file is refused.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path
from typing import Any

from console.profile.bounds import PROFILE_MAX_BYTES
from console.profile.errors import ProfileError
from console.profile.input_files import read_bounded
from console.profile.loader import is_shipped_template, parse_profile, resolve_profile_path
from console.profile.save_files import backup_atomic, clean_stale_temps, fsync_dir, write_temp
from console.profile.user_dir import ensure_profiles_dir, user_profile_path


def save_profile_values(path: str | Path, updates: dict[str, Any]) -> Path:
    """Write `updates` ({"axes.x.backlash": 0.041, ...}) into the profile file atomically.

    The new text is validated with the strict loader before anything is written,
    so a bad value changes nothing. The previous file is kept as `<file>.bak`.
    Returns the path written (the user's copy when `path` is a shipped template).
    """
    source = Path(os.path.realpath(resolve_profile_path(path)))
    original = _read(source)
    target = _user_copy(source) if is_shipped_template(source) else source
    import tomlkit  # only saving needs it: keep it out of every CLI start-up

    document = tomlkit.parse(original)
    for dotted, value in updates.items():
        _set_dotted(document, dotted, value, str(target))
    new_text = tomlkit.dumps(document)
    parse_profile(new_text, str(target))          # raises ProfileError, nothing written
    if target != source and not target.exists():
        write_atomic(target, original, mode=0o644)   # the user's copy starts as the template: its .bak
    write_atomic(target, new_text)
    return target


def _read(source: Path) -> str:
    try:
        return read_bounded(source, PROFILE_MAX_BYTES, "profiles are at most 1 MB").decode("utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ProfileError(str(source), [f"cannot read: {exc}"]) from None


def _user_copy(template: Path) -> Path:
    """Where a save of a shipped template goes: the user's copy of the same name (created on first save)."""
    try:
        ensure_profiles_dir()
    except OSError as exc:
        raise ProfileError(str(template), [f"cannot create the user's profile directory: {exc}"]) from None
    return Path(os.path.realpath(user_profile_path(template.stem)))


def _set_dotted(document, dotted: str, value: Any, path: str) -> None:
    *tables, key = dotted.split(".")
    node = document
    for name in tables:
        if name not in node:
            raise ProfileError(path, [f"{dotted}: no table {name!r} in the profile"])
        node = node[name]
    node[key] = value


def write_atomic(target: Path, text: str, mode: int | None = None) -> None:
    """Temp file beside the real file, fsync, the old file kept as .bak (atomically), rename over.

    Any failure (a full disk included) leaves the file and its previous .bak as
    they were, and no temp file behind. A read-only file is refused.
    """
    target = Path(os.path.realpath(target))
    directory = target.parent
    try:
        st = os.stat(target)
    except FileNotFoundError:
        st = None
    if st is not None:
        if not st.st_mode & 0o222 or not os.access(target, os.W_OK):
            raise ProfileError(str(target), ["the file is read-only: not saved (make it writable to save)"])
        mode = stat.S_IMODE(st.st_mode)
    clean_stale_temps(directory, target.name)
    tmp = write_temp(directory, target.name, text.encode("utf-8"), 0o644 if mode is None else mode)
    try:
        if st is not None:
            backup_atomic(target, target.with_name(target.name + ".bak"))
        os.replace(tmp, target)
        fsync_dir(directory)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise

"""Atomic profile saving: change dotted keys in place (comments kept), validate, fsync, rename, keep a backup."""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Any

from console.profile.errors import ProfileError
from console.profile.loader import parse_profile, resolve_profile_path


def save_profile_values(path: str | Path, updates: dict[str, Any]) -> Path:
    """Write `updates` ({"axes.x.backlash": 0.041, ...}) into the profile file atomically.

    The new text is validated with the strict loader before anything is written,
    so a bad value changes nothing. The previous file is kept as `<file>.bak`.
    Returns the path written.
    """
    target = resolve_profile_path(path)
    try:
        original = target.read_text(encoding="utf-8")
    except OSError as exc:
        raise ProfileError(str(target), [f"cannot read: {exc}"]) from None
    import tomlkit  # only saving needs it: keep it out of every CLI start-up

    document = tomlkit.parse(original)
    for dotted, value in updates.items():
        _set_dotted(document, dotted, value, str(target))
    new_text = tomlkit.dumps(document)
    parse_profile(new_text, str(target))          # raises ProfileError, nothing written
    write_atomic(target, new_text)
    return target


def _set_dotted(document, dotted: str, value: Any, path: str) -> None:
    *tables, key = dotted.split(".")
    node = document
    for name in tables:
        if name not in node:
            raise ProfileError(path, [f"{dotted}: no table {name!r} in the profile"])
        node = node[name]
    node[key] = value


def write_atomic(target: Path, text: str) -> None:
    """Temp file in the same directory, fsync, keep the old file as .bak, rename over."""
    directory = target.parent
    fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
        if target.exists():
            shutil.copy2(target, target.with_name(target.name + ".bak"))
        os.replace(tmp_name, target)
        _fsync_dir(directory)
    except BaseException:
        if os.path.exists(tmp_name):
            os.unlink(tmp_name)
        raise


def _fsync_dir(directory: Path) -> None:
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    finally:
        os.close(fd)

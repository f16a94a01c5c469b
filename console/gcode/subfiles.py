"""Subroutine files: O<name> call finds name.ngc on the profile's [gcode] subroutine_path, then beside the program."""

from __future__ import annotations

from pathlib import Path

from console.gcode.errors import BlockError


class SubFiles:
    """Search directories in order; each file is read once per program."""

    def __init__(self, profile, program_dir: Path | None):
        base = Path(profile.path).parent if getattr(profile, "path", None) else Path.cwd()
        dirs = [Path(entry).expanduser() for entry in profile.subroutine_path]
        self.dirs = [d if d.is_absolute() else base / d for d in dirs]
        if program_dir is not None:
            self.dirs.append(Path(program_dir))
        self.cache: dict[str, tuple[Path, list[str]]] = {}

    def find(self, name: str, col: int) -> tuple[Path, list[str]]:
        if name in self.cache:
            return self.cache[name]
        if "/" in name or "\\" in name or name.startswith("."):
            raise BlockError("E081", col, f"O<{name}> cannot name a subroutine file: no '/', '\\' or leading '.'")
        for d in self.dirs:
            path = d / f"{name}.ngc"
            if path.is_file():
                try:
                    data = path.read_bytes()
                except OSError as exc:
                    raise BlockError("E081", col, f"cannot read {path}: {exc.strerror or exc}") from None
                text = data.decode("utf-8", errors="replace").lstrip("\ufeff")
                lines = text.split("\n")
                if lines and lines[-1] == "":
                    lines.pop()
                self.cache[name] = (path, lines)
                return path, lines
        where = ", ".join(str(d) for d in self.dirs) or "no directories: [gcode] subroutine_path is empty"
        raise BlockError("E081", col, f"O<{name}> sub is not in this file, and no {name}.ngc was found in "
                                      f"the subroutine path ({where})")

"""The tool table and the parameter (.var) file of a profile: where they are, reading them, writing the .var back."""

from __future__ import annotations

import os
from pathlib import Path

from console.commands.common import EXIT_REFUSED, EXIT_USAGE, CliError
from console.gcode.machine_data import MachineData
from console.gcode.tools import ToolTable, ToolTableError, parse_tool_table
from console.gcode.varfile import VarFileError, format_var, parse_var
from console.profile.user_dir import config_dir, ensure_profiles_dir, user_file


def add_tool_table_option(parser) -> None:
    parser.add_argument("--tool-table", default=None, metavar="FILE",
                        help="tool table in LinuxCNC's tool.tbl format (default: the profile's [gcode] tool_table, "
                             "else PROFILE.tbl beside the user's profile)")


def profile_name(profile) -> str:
    return Path(profile.path).stem


def tool_table_path(profile, given: str | None = None) -> tuple[Path, bool]:
    """(path, explicit): --tool-table, else the profile's key (relative: to the user's config dir), else NAME.tbl."""
    if given:
        return Path(given), True
    if profile.tool_table:
        path = Path(os.path.expanduser(profile.tool_table))
        return (path if path.is_absolute() else config_dir() / path), True
    return user_file(profile_name(profile), "tbl"), False


def var_path(profile) -> Path:
    return user_file(profile_name(profile), "var")


def machine_data(profile, tool_table: str | None = None) -> MachineData:
    """The tool table and the stored parameters; a named file that is missing or bad is a clear error."""
    return MachineData(_tools(profile, tool_table), _params(profile))


def _tools(profile, given: str | None) -> ToolTable:
    path, explicit = tool_table_path(profile, given)
    if not path.exists():
        if explicit:
            raise CliError(f"tool table {path}: no such file", EXIT_USAGE)
        return ToolTable({}, f"no tool table: {path} does not exist")
    return _read(path, parse_tool_table, "tool table")


def _params(profile) -> dict[int, float]:
    path = var_path(profile)
    return _read(path, parse_var, "parameter file") if path.exists() else {}


def _read(path: Path, parse, what: str):
    """parse(text, source); a bad file is refused input naming its lines, an unreadable one a usage error."""
    try:
        return parse(path.read_text(encoding="utf-8"), str(path))
    except (ToolTableError, VarFileError) as exc:
        raise CliError(f"{what} {exc}", EXIT_REFUSED) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise CliError(f"cannot read {what} {path}: {exc}", EXIT_USAGE) from None


def save_params(profile, params: dict[int, float] | None) -> Path | None:
    """After a run: the stored positions and offsets the program left, written as LinuxCNC writes its .var."""
    if params is None:
        return None
    ensure_profiles_dir()
    path = var_path(profile)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(format_var(params), encoding="utf-8")
    os.replace(tmp, path)                # a crash leaves the old file, never half a file
    return path

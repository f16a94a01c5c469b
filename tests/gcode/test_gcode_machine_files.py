"""Where the tool table and the .var file are found, and a run's parameters written back (CLI helpers)."""

import pytest

from console.commands.common import CliError
from console.commands.machine_files import machine_data, save_params, tool_table_path, var_path
from console.gcode.varfile import parse_var
from console.profile import load_profile
from console.profile.user_dir import user_file


@pytest.fixture()
def lc30a():
    return load_profile("lc30a")


def test_default_table_is_beside_the_users_profile(lc30a):
    path, explicit = tool_table_path(lc30a)
    assert path == user_file("lc30a", "tbl") and not explicit
    assert machine_data(lc30a).tools.tools == {}                 # absent: an empty table, no error


def test_given_table_is_read_and_a_missing_one_refused(lc30a, tmp_path):
    table = tmp_path / "t.tbl"
    table.write_text("T4 P4 Z1.5 D0.5 ;drill\n")
    assert machine_data(lc30a, str(table)).tools.get(4).comment == "drill"
    with pytest.raises(CliError) as exc:
        machine_data(lc30a, str(tmp_path / "none.tbl"))
    assert "no such file" in str(exc.value)
    table.write_text("T4 P4 Z1.5\nX1\n")
    with pytest.raises(CliError) as exc:
        machine_data(lc30a, str(table))
    assert "line 2" in str(exc.value)


def test_params_written_then_read_back(lc30a):
    assert machine_data(lc30a).params == {}
    path = save_params(lc30a, {5161: 1.25, 5221: -0.5})
    assert path == var_path(lc30a) and parse_var(path.read_text()) == {5161: 1.25, 5221: -0.5}
    assert machine_data(lc30a).params == {5161: 1.25, 5221: -0.5}
    path.write_text("5161 one\n")
    with pytest.raises(CliError) as exc:
        machine_data(lc30a)
    assert "line 1" in str(exc.value)


def test_verify_takes_the_tool_table_option(tmp_path, capsys):
    from console.cli import main
    program = tmp_path / "p.ngc"
    program.write_text("G20\nT4 M6\nG43\nG0 Z0\nM2\n")
    assert main(["verify", str(program), "--json"]) == 1              # no table: T4 is not in it
    assert "E060" in capsys.readouterr().out
    table = tmp_path / "t.tbl"
    table.write_text("T4 P4 Z1.5\n")
    assert main(["verify", str(program), "--tool-table", str(table), "--json"]) == 0
    assert '"max": [\n      0.0,\n      0.0,\n      1.5' in capsys.readouterr().out     # Z0 + 1.5 length offset

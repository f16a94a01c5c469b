"""tools/pick_python.py: the interpreter `make` builds .venv with is the fastest usable one, and says why."""

import importlib.util
import os
import stat
import sys
from pathlib import Path

SPEC = importlib.util.spec_from_file_location("pick_python", Path(__file__).parents[2] / "tools" / "pick_python.py")
pick = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(pick)


def _fake(tmp_path: Path, name: str, body: str) -> str:
    """An executable that answers the probe as `body` says (a shell script)."""
    path = tmp_path / name
    path.write_text("#!/bin/sh\n" + body + "\n")
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return str(path)


def _row(path: str, version: str, us, why: str = ""):
    return pick.Row(path, path, version, us, why)


def test_the_fastest_usable_interpreter_is_chosen():
    rows = [_row("/a", "3.11.7", 1.5), _row("/b", "3.10.1", None, "older than 3.11"), _row("/c", "3.11.2", 1.1),
            _row("/d", "3.12.1", 1.3)]
    assert pick.fastest(rows) == "/c"
    assert pick.fastest([_row("/b", "3.10.1", None, "older")]) is None


def test_the_table_says_why_each_was_or_was_not_chosen():
    rows = [_row("/a", "3.11.7", 1.5), _row("/c", "3.11.2", 1.0), _row("/x", "?", None, "does not run: boom")]
    lines = pick.describe(rows, "/c")
    assert "1.50x the fastest" in lines[1] and "chosen" not in lines[1]
    assert "<- chosen" in lines[2]
    assert "does not run: boom" in lines[3]


def test_this_interpreter_is_measured_for_real():
    row = pick.measure(sys.executable)
    assert row.why == "" and row.version == sys.version.split()[0]
    assert row.real == os.path.realpath(sys.executable)
    assert 0.0 < row.us < 1000.0


def test_an_old_or_broken_or_venvless_interpreter_is_not_usable(tmp_path):
    old = _fake(tmp_path, "old", 'echo "3 10 1 1.0 3.10.1 /usr/bin/python3.10"')
    broken = _fake(tmp_path, "broken", 'echo "Segmentation fault" >&2; exit 139')
    no_venv = _fake(tmp_path, "novenv", 'echo "3 11 0 1.0 3.11.2 /usr/bin/python3.11"')
    assert pick.measure(old)[3:] == (None, "older than 3.11")
    assert pick.measure(broken)[3:] == (None, "does not run: Segmentation fault")
    assert pick.measure(no_venv)[3:] == (None, "cannot make a venv with pip (no ensurepip)")
    assert pick.measure(str(tmp_path / "missing")).us is None


def test_each_interpreter_is_listed_once_by_its_real_path(tmp_path, monkeypatch):
    real = _fake(tmp_path, "python3.11", "exit 0")
    os.symlink(real, tmp_path / "python3")
    monkeypatch.setattr(pick, "CANDIDATES", ("python3", "python3.11", "python3.12"))
    monkeypatch.setenv("PATH", str(tmp_path))
    assert pick.candidates() == [str(tmp_path / "python3")]


def test_two_names_for_one_interpreter_are_one_row(tmp_path, monkeypatch):
    one = _fake(tmp_path, "shim", 'echo "3 11 1 1.0 3.11.2 /usr/bin/python3.11"')
    other = _fake(tmp_path, "direct", 'echo "3 11 1 1.0 3.11.2 /usr/bin/python3.11"')
    monkeypatch.setattr(pick, "candidates", lambda: [one, other])
    assert [row.path for row in pick.table()] == [one]


def test_main_prints_only_the_choice_on_stdout(monkeypatch, capsys):
    monkeypatch.setattr(pick, "table", lambda: [_row("/slow", "3.11.7", 2.0), _row("/fast", "3.11.2", 1.0)])
    assert pick.main() == 0
    out, err = capsys.readouterr()
    assert out == "/fast\n" and "<- chosen" in err
    monkeypatch.setattr(pick, "table", lambda: [_row("/old", "3.9.2", None, "older than 3.11")])
    assert pick.main() == 1
    assert capsys.readouterr().out == ""


def test_a_burst_of_load_during_one_turn_does_not_decide(tmp_path, monkeypatch):
    """The faster interpreter, slowed once by the host, is still chosen: the rounds keep each one's best."""
    count = tmp_path / "calls"
    bursty = _fake(tmp_path, "bursty", f'n=$(cat {count} 2>/dev/null || echo 0); echo $((n + 1)) > {count}\n'
                                       'if [ "$n" = 0 ]; then us=9.0; else us=1.0; fi\n'
                                       'echo "3 11 1 $us 3.11.2 /usr/bin/python3.11"')
    steady = _fake(tmp_path, "steady", 'echo "3 11 1 2.0 3.11.7 /opt/python3.11"')
    monkeypatch.setattr(pick, "candidates", lambda: [bursty, steady])
    rows = pick.table(rounds=3)
    assert [row.us for row in rows] == [1.0, 2.0]
    assert pick.fastest(rows) == bursty
    count.unlink()
    assert pick.fastest(pick.table(rounds=1)) == steady    # one turn each: the burst would have decided

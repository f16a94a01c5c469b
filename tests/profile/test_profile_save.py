"""Saving a profile: atomic (temp, fsync, rename), validated first, previous file kept as a backup."""

import os
import signal
import stat
import subprocess
import sys

import pytest

from console.profile import PROFILE_DIR, ProfileError, load_profile, save_profile_values
from console.profile.user_dir import user_profile_path


@pytest.fixture
def profile_copy(tmp_path):
    path = tmp_path / "mill.toml"
    path.write_text((PROFILE_DIR / "lc30a.toml").read_text())
    return path


def test_save_changes_value_keeps_comments_and_backup(profile_copy):
    before = profile_copy.read_text()
    save_profile_values(profile_copy, {"axes.x.backlash": 0.0412})
    assert load_profile(profile_copy).axes["x"].backlash == pytest.approx(0.0412)
    assert "§3.4.3" in profile_copy.read_text()           # comments survive
    assert (profile_copy.parent / "mill.toml.bak").read_text() == before


def test_invalid_value_changes_nothing(profile_copy):
    before = profile_copy.read_text()
    with pytest.raises(ProfileError):
        save_profile_values(profile_copy, {"axes.x.backlash": -1.0})
    assert profile_copy.read_text() == before
    assert not (profile_copy.parent / "mill.toml.bak").exists()


def test_unknown_table_changes_nothing(profile_copy):
    before = profile_copy.read_text()
    with pytest.raises(ProfileError):
        save_profile_values(profile_copy, {"axes.w.backlash": 0.01})
    assert profile_copy.read_text() == before


STEPS = ("open", "fchmod", "fsync", "link", "sendfile", "replace", "unlink", "listdir")


def _save_killed_at(path, value, kill_at: int) -> bool:
    """Fork; the child saves and SIGKILLs itself just before its kill_at-th file system call.

    True when the child was killed (False: the save had fewer steps and finished)."""
    pid = os.fork()
    if pid == 0:                                   # the child: count the steps, die at one
        calls = [0]

        def wrap(fn):
            def step(*args, **kwargs):
                calls[0] += 1
                if calls[0] == kill_at:
                    os.kill(os.getpid(), signal.SIGKILL)
                return fn(*args, **kwargs)
            return step
        for name in STEPS:
            setattr(os, name, wrap(getattr(os, name)))
        try:
            save_profile_values(path, {"axes.x.backlash": value})
        finally:
            os._exit(0)
    _, status = os.waitpid(pid, 0)
    return os.WIFSIGNALED(status)


def test_a_save_killed_at_every_step_loses_nothing(profile_copy):
    """A kill before any step: the profile holds the old or the new value, the .bak a whole profile,
    and the next save leaves no temp file behind."""
    save_profile_values(profile_copy, {"axes.x.backlash": 0.02})       # so there is a .bak to lose
    bak = profile_copy.with_name("mill.toml.bak")
    kills = 0
    for k in range(1, 40):
        old = load_profile(profile_copy).axes["x"].backlash
        new = round(0.03 + k / 1000, 6)
        if not _save_killed_at(profile_copy, new, k):
            break
        kills += 1
        assert load_profile(profile_copy).axes["x"].backlash in (pytest.approx(old), pytest.approx(new)), k
        assert load_profile(bak).axes["x"].backlash is not None, k           # whole: not short, not empty
    assert kills >= 5                       # every step of a save was interrupted once
    save_profile_values(profile_copy, {"axes.x.backlash": 0.05})
    assert [p.name for p in profile_copy.parent.iterdir() if p.name.endswith(".tmp")] == []


def test_stale_temp_of_a_dead_save_is_removed_and_a_live_ones_kept(profile_copy):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    stale = profile_copy.parent / f".mill.toml.{int(dead.stdout)}.abc123.tmp"
    stale.write_text("half a profi")
    live = profile_copy.parent / f".mill.toml.{os.getppid()}.def456.tmp"     # a running process's save
    live.write_text("in progress")
    save_profile_values(profile_copy, {"axes.x.backlash": 0.05})
    assert not stale.exists() and live.exists()


@pytest.mark.parametrize("mode", [0o644, 0o640, 0o664])
def test_the_file_mode_is_kept(profile_copy, mode):
    os.chmod(profile_copy, mode)
    save_profile_values(profile_copy, {"axes.x.backlash": 0.05})
    assert stat.S_IMODE(os.stat(profile_copy).st_mode) == mode


def test_a_read_only_profile_is_refused_and_unchanged(profile_copy):
    os.chmod(profile_copy, 0o444)
    before = profile_copy.read_text()
    with pytest.raises(ProfileError, match="read-only"):
        save_profile_values(profile_copy, {"axes.x.backlash": 0.05})
    assert profile_copy.read_text() == before
    assert not profile_copy.with_name("mill.toml.bak").exists()


def test_a_symlinked_profile_saves_into_the_real_file(profile_copy, tmp_path):
    link_dir = tmp_path / "links"
    link_dir.mkdir()
    link = link_dir / "mine.toml"
    link.symlink_to(profile_copy)
    written = save_profile_values(link, {"axes.x.backlash": 0.05})
    assert link.is_symlink() and written == profile_copy
    assert load_profile(profile_copy).axes["x"].backlash == pytest.approx(0.05)
    assert profile_copy.with_name("mill.toml.bak").exists() and not (link_dir / "mine.toml.bak").exists()


def test_saving_a_shipped_template_writes_the_users_copy():
    template = PROFILE_DIR / "lc30a.toml"
    before = template.read_bytes()
    written = save_profile_values("lc30a", {"axes.x.backlash": 0.0432})
    assert written == user_profile_path("lc30a")
    assert template.read_bytes() == before
    assert not (PROFILE_DIR / "lc30a.toml.bak").exists()
    assert load_profile("lc30a").axes["x"].backlash == pytest.approx(0.0432)     # found first from now on
    assert written.with_name("lc30a.toml.bak").read_bytes() == before            # previous values beside it
    again = save_profile_values("lc30a", {"axes.x.backlash": 0.05})
    assert again == written and load_profile(written.with_name("lc30a.toml.bak")).axes["x"].backlash \
        == pytest.approx(0.0432)

"""A bare profile name finds the user's copy in the XDG config dir before the shipped template."""

from console.profile.loader import PROFILE_DIR, is_shipped_template, resolve_profile_path
from console.profile.user_dir import config_dir, user_profile_path


def test_config_dir_follows_xdg(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path))
    assert config_dir() == tmp_path / "mill-console"


def test_shipped_template_when_no_user_copy():
    path = resolve_profile_path("lc30a")
    assert path == PROFILE_DIR / "lc30a.toml"
    assert is_shipped_template(path)


def test_user_copy_found_first(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path))
    copy = user_profile_path("lc30a")
    copy.parent.mkdir(parents=True)
    copy.write_text((PROFILE_DIR / "lc30a.toml").read_text())
    assert resolve_profile_path("lc30a") == copy
    assert not is_shipped_template(copy)

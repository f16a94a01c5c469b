"""Suite-wide fixtures: every test gets its own XDG config dir, so no test reads or writes the user's real one."""

import pytest


@pytest.fixture(autouse=True)
def _private_user_config(tmp_path_factory, monkeypatch):
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path_factory.mktemp("xdg-config")))


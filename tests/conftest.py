"""Suite-wide fixtures: every test gets its own XDG config dir, so no test reads or writes the user's real one."""

import pytest


@pytest.fixture(autouse=True)
def _private_user_config(tmp_path_factory, monkeypatch):
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path_factory.mktemp("xdg-config")))


def pytest_collection_modifyitems(items):
    """Real-clock tests run one after another on one worker (`make test` uses --dist loadgroup): two
    SCHED_FIFO engines on a 2-CPU machine hold each other off and fault for overruns no user would see."""
    for item in items:
        if item.get_closest_marker("realtime"):
            item.add_marker(pytest.mark.xdist_group("realtime"))

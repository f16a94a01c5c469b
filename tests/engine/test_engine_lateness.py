"""Overrun policy: K late samples in a row, or one sample later than safety.max_lateness_periods, latch a fault."""

import dataclasses

import pytest

from console.engine import connect
from console.engine.api import TaskState
from console.profile import load_profile
from console.profile.errors import ProfileError
from console.profile.loader import PROFILE_DIR, parse_profile


@pytest.fixture
def jogging():
    profile = dataclasses.replace(load_profile("lc30a"), max_lateness_periods=2.0)
    client = connect(profile, virtual=True)
    assert client.estop_reset().ok and client.machine_on().ok
    assert client.jog("x", 1).ok
    client.sleep(0.1)                                     # inside the jog's keep-alive: still driving
    yield client, profile
    client.close()


def _late_cycle(client, late_s):
    eng = client.engine
    eng.cycle((eng.sample + 1) * eng.period_s, overrun=False, late_s=late_s)


def test_a_sample_within_the_lateness_limit_runs_on(jogging):
    client, profile = jogging
    _late_cycle(client, 1.9 * profile.period_s)
    assert client.engine.state != TaskState.FAULT and client.engine.enabled


def test_a_sample_beyond_the_lateness_limit_stops_the_machine_in_that_sample(jogging):
    client, profile = jogging
    assert any(client.engine.dac)                          # moving: the DAC is driving x
    _late_cycle(client, 2.1 * profile.period_s)
    eng = client.engine
    assert eng.state == TaskState.FAULT and not eng.enabled
    assert list(eng.dac) == [0, 0, 0]
    assert "loop lateness" in eng.fault and "max_lateness_periods" in eng.fault


def test_the_limit_is_read_from_the_profile_with_bounds():
    text = (PROFILE_DIR / "lc30a.toml").read_text()
    patched = text.replace("[safety]\n", "[safety]\nmax_lateness_periods = 0.1\n", 1)
    with pytest.raises(ProfileError, match="safety.max_lateness_periods"):
        parse_profile(patched, "x.toml")

"""Engine test fixtures: the lc30a profile, a virtual client on the SimCard, a homed client."""

import pytest

from engine_helpers import RecordingCard, fast_home, quick_profile
from console.cards.sim import SimCard
from console.engine import connect
from console.profile import load_profile


@pytest.fixture(scope="session")
def profile():
    return load_profile("lc30a")


@pytest.fixture
def client(profile):
    card = RecordingCard(SimCard(profile))
    c = connect(profile, virtual=True, card=card)
    yield c
    c.close()


@pytest.fixture
def on(client):
    """A client with the machine on (IDLE), not homed."""
    assert client.estop_reset().ok
    assert client.machine_on().ok
    client.events()
    return client


@pytest.fixture
def homed(profile):
    """A virtual client, machine on and every axis homed (quick profile)."""
    quick = quick_profile(profile)
    c = connect(quick, virtual=True, card=RecordingCard(SimCard(quick)))
    assert c.estop_reset().ok and c.machine_on().ok
    fast_home(c, quick)
    yield c
    c.close()

"""Open-loop DAC steps: the axis coasts with DAC 0 to rest before the loop closes (no following-error trip)."""

import numpy as np
import pytest

from engine_helpers import RecordingCard
from console.cards.sim import SimCard
from console.engine import connect, openloop
from console.engine.api import TaskState as S
from console.profile import load_profile


def _on(name):
    profile = load_profile(name)
    card = RecordingCard(SimCard(profile))
    c = connect(profile, virtual=True, card=card)
    assert c.estop_reset().ok and c.machine_on().ok
    c.events()
    return profile, c


@pytest.mark.parametrize("name", ["lc30a", "bench-mill-mm"])
def test_full_scale_step_coasts_to_rest_then_closes_the_loop(name):
    profile, c = _on(name)
    dmax = profile.dac_max_counts
    assert c.open_loop("x", dmax, 0.3).ok
    c.sleep(0.3)
    st = c.status()
    assert st.motion == "open_loop" and st.enabled and st.dac[0] == 0   # coasting, amps on, after the step
    assert c.wait_until(lambda s: s.state != S.JOG, 5.0)
    st = c.status()
    assert st.state == S.IDLE and st.fault == "", st.fault
    done = [e for e in c.events() if e.text == "open loop done"]
    assert len(done) == 1
    rows = c.trace(1.0)
    rows = rows[rows["t"] <= done[0].time_s]
    step_end = rows["t"][rows["dac"][:, 0] == dmax][-1]
    coast = rows[rows["t"] > step_end]
    # from the step's end until the loop closes: DAC 0 with the amps on, for more than a few samples
    assert len(coast) > 10 and not coast["dac"][:, 0].any()
    upc = profile.axes["x"].units_per_count
    assert abs(coast["act"][1, 0] - coast["act"][0, 0]) > 20 * upc       # it was moving fast...
    window = int(round(openloop.REST_WINDOW_S / profile.period_s))
    assert np.ptp(coast["act"][-window:, 0]) <= upc * 1.001             # ...and closed the loop at rest
    # the loop closed on an axis at rest: it holds with a small following error
    c.sleep(0.3)
    st = c.status()
    assert abs(st.ferror[0]) < 0.1 * profile.min_ferror
    rows = c.trace(0.1)
    assert np.ptp(rows["act"][:, 0]) <= 2 * profile.axes["x"].units_per_count
    c.close()


def test_coast_that_does_not_end_faults_with_a_reason(monkeypatch):
    monkeypatch.setattr(openloop, "COAST_TIMEOUT_S", 0.005)     # far shorter than the drive needs to stop
    profile, c = _on("bench-mill-mm")
    assert c.open_loop("x", profile.dac_max_counts, 0.2).ok
    c.sleep(0.3)
    st = c.status()
    assert st.state == S.FAULT and "still moving" in st.fault and "drive not at rest" in st.fault
    assert not st.enabled
    c.close()


def test_abort_ends_the_step_and_still_coasts(monkeypatch):
    profile, c = _on("lc30a")
    assert c.open_loop("x", profile.dac_max_counts, 5.0).ok
    c.sleep(0.2)
    assert c.abort().ok
    c.sleep(0.01)
    assert c.status().dac[0] == 0 and c.status().motion == "open_loop"
    assert c.wait_until(lambda s: s.state == S.IDLE, 5.0)
    assert c.status().fault == ""
    c.close()

"""Jog on the virtual clock: TTL keep-alive, exact increments, acceleration limit, soft limits."""

import numpy as np
import pytest

from engine_helpers import fast_home
from console.engine import TaskState as S


def _stopped_at(client, tol_s):
    """Run until the reference stops moving; returns the engine time it stopped."""
    period = client.engine.period_s
    last = None
    for _ in range(int(tol_s / period) + 2):
        client.cycles(1)
        ref = client.engine.ref.copy()
        if last is not None and np.array_equal(ref, last) and not any(client.engine.vel):
            return client.engine.time_s
        last = ref
    return None


def test_continuous_jog_stops_within_ttl_plus_deceleration(on, profile):
    assert on.jog("x", 1).ok
    for _ in range(20):                  # key repeat every 0.1 s for 2 s
        on.sleep(0.1)
        assert on.jog("x", 1).ok
    last_renewal_s = on.status().time_s
    speed_per_s = on.engine.vel[0]
    assert speed_per_s == pytest.approx(profile.jog_unhomed_feed / 60.0)   # slow before homing
    stop_s = _stopped_at(on, 5.0)
    budget_s = profile.jog_ttl_s + speed_per_s / profile.decel + 2 * profile.period_s
    assert stop_s is not None and stop_s - last_renewal_s <= budget_s
    # still moving until the TTL ran out (renewals were what kept it going)
    assert stop_s - last_renewal_s > profile.jog_ttl_s
    on.sleep(0.5)
    assert on.status().state == S.IDLE


def test_jog_keeps_going_while_renewed(on, profile):
    assert on.jog("y", -1).ok
    for _ in range(30):
        on.sleep(profile.jog_ttl_s * 0.8)
        assert on.jog("y", -1).ok
    assert on.engine.vel[1] < 0
    assert on.jog_stop("y").ok
    on.sleep(1.0)
    assert on.status().state == S.IDLE


@pytest.mark.parametrize("step", [0.0001, 0.001, 0.01, 0.1, -0.0001, -0.01])
def test_incremental_jog_moves_exactly_its_step(on, profile, step):
    start = on.engine.ref[2]
    start_counts = on.engine.unwrap[2].counts
    assert on.jog_increment("z", step).ok
    on.sleep(abs(step) / (profile.jog_unhomed_feed / 60.0) + 2.0)
    assert on.engine.ref[2] == start + step                      # the reference, exactly
    moved_counts = on.engine.unwrap[2].counts - start_counts      # the axis, to the count
    assert moved_counts == round(step / profile.axes["z"].units_per_count)
    assert on.status().state == S.IDLE


def test_jog_acceleration_is_limited(on, profile):
    assert on.jog_increment("x", 0.05).ok
    vel = []
    for _ in range(int(4.0 / profile.period_s)):
        on.cycles(1)
        vel.append(on.engine.vel[0])
    acc = np.abs(np.diff(np.array(vel)) / profile.period_s)
    landing = int(np.nonzero(acc)[0][-1])            # the last change: the sample that lands on the target
    assert np.max(acc[:landing]) <= profile.accel * 1.0001
    assert acc[landing] <= 2.0 * profile.accel       # landing exactly costs at most one sample of 2x
    assert on.engine.ref[0] == pytest.approx(0.05, abs=1e-12)


def test_jog_toward_soft_limit_stops_at_it(on, profile):
    fast_home(on, profile)
    soft_max = profile.axes["z"].soft_max          # z homes at its soft max (0.0)
    assert on.jog_increment("z", -0.2).ok
    on.sleep(5.0)
    assert on.jog("z", 1, rapid=True).ok
    peak = -1e9
    for _ in range(30):
        on.sleep(0.1)
        on.jog("z", 1, rapid=True)
        peak = max(peak, on.engine.ref[2])
    on.sleep(2.0)
    assert peak <= soft_max
    assert on.engine.ref[2] == soft_max
    # increments past the limit are cut at it, with a warning
    on.events()
    assert on.jog_increment("z", 0.1).ok
    on.sleep(1.0)
    assert on.engine.ref[2] == soft_max
    assert any("soft limit" in e.text for e in on.events())


def test_soft_limits_do_not_apply_before_homing(on, profile):
    assert not on.status().homed[2]
    assert on.jog_increment("z", 0.1).ok      # power-up reads 0.0 = z soft max, unhomed: allowed
    on.sleep(4.0)
    assert on.engine.ref[2] == pytest.approx(0.1)

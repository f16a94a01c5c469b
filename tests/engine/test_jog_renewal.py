"""A held jog key's renewals through shared memory: renewed only when the pipe's jog would change nothing else."""

import pytest

from console.engine import TaskState as S
from console.engine.ipc import EngineShm, jog_key, jog_of_key
from console.engine.process_main import _take_jog_renewal


@pytest.fixture
def shm(profile):
    seg = EngineShm.create(profile.sample_hz)
    yield seg
    seg.close()


def _renew(on, shm, axis, direction, rapid=False):
    """What the engine loop does with one posted renewal; True when it was renewed."""
    count = shm.renew_jog(jog_key(axis, direction, rapid))
    _take_jog_renewal(on.engine, shm, count)
    return shm.jog_refused() < count


def test_every_jog_has_a_key_and_back():
    keys = {jog_key(a, d, r) for a in range(3) for d in (1, -1) for r in (False, True)}
    assert len(keys) == 12 and 0 not in keys
    for a in range(3):
        for d in (1, -1):
            for r in (False, True):
                assert jog_of_key(jog_key(a, d, r)) == (a, d, r)
    assert jog_of_key(0) is None and jog_of_key(13) is None and jog_of_key(-1) is None


def test_renewals_keep_a_jog_going_past_its_time_to_live(on, profile, shm):
    assert on.jog("x", 1).ok
    for _ in range(20):                            # 1 s of renewals every 50 ms, none through the pipe
        on.sleep(0.05)
        assert _renew(on, shm, 0, 1)
    assert on.status().state == S.JOG and on.engine.vel[0] > 0.0
    on.sleep(profile.jog_ttl_s + 0.5)              # renewals stop: the engine stops the axis itself
    assert on.status().state == S.IDLE and on.engine.vel[0] == 0.0


@pytest.mark.parametrize("axis, direction, rapid", [(1, 1, False), (0, -1, False)])
def test_a_renewal_of_another_jog_is_refused_and_changes_nothing(on, profile, shm, axis, direction, rapid):
    assert on.jog("x", 1).ok
    on.sleep(0.05)
    src = on.engine.source
    before = (list(src.deadline_s), [m.target for m in src.movers], [m.vmax for m in src.movers])
    assert not _renew(on, shm, axis, direction, rapid)
    assert (list(src.deadline_s), [m.target for m in src.movers], [m.vmax for m in src.movers]) == before


def test_a_rapid_renewal_of_a_feed_jog_is_refused_once_homed(homed, shm):
    """Homed, rapid jogs at the rapid feed: renewing a feed jog as rapid would change its speed."""
    assert homed.jog("x", 1).ok
    assert not _renew(homed, shm, 0, 1, rapid=True)
    assert _renew(homed, shm, 0, 1, rapid=False)


def test_a_renewal_after_the_jog_ended_is_refused(on, profile, shm):
    assert on.jog("x", 1).ok
    assert on.jog_stop("x").ok
    assert not _renew(on, shm, 0, 1)
    on.sleep(0.5)
    assert not _renew(on, shm, 0, 1) and on.status().state == S.IDLE and on.engine.source is None


def test_a_renewal_at_a_changed_jog_feed_is_refused(on, profile, shm):
    """The pipe's jog would take the new feed: a renewal, which only extends the deadline, must not."""
    assert on.jog("x", 1).ok
    assert on.set_jog_feed(profile.jog_unhomed_feed / 2).ok
    assert not _renew(on, shm, 0, 1)


def test_a_renewal_in_estop_is_refused(on, profile, shm):
    assert on.jog("x", 1).ok
    assert on.estop().ok
    assert not _renew(on, shm, 0, 1)
    assert on.status().state == S.ESTOP


def test_a_bad_key_is_refused(on, shm):
    assert on.jog("x", 1).ok
    count = shm.renew_jog(99)
    _take_jog_renewal(on.engine, shm, count)
    assert shm.jog_refused() == count

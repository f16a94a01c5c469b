"""IPC pieces without a process: the seqlock never yields a torn snapshot, events ring, trace ring, watchdogs."""

import time

import numpy as np

from console.engine.client_base import HeartbeatWatch
from console.engine.ipc import EVENT_SLOTS, TAIL, EngineShm
from console.engine.status_layout import VECTOR_LEN
from console.engine.trace import TraceRing


def test_seqlock_snapshots_are_never_torn():
    import multiprocessing as mp

    from engine_helpers import seqlock_writer
    shm = EngineShm.create(150.0)
    ctx = mp.get_context("spawn")
    stop = ctx.Event()
    writer = ctx.Process(target=seqlock_writer, args=(shm.name, 150.0, stop), daemon=True)
    writer.start()
    try:
        while shm.ctrl[TAIL] < 100:                           # the writer is up and writing
            time.sleep(0.01)
        seen = set()
        for _ in range(20000):
            snap = shm.snapshot()
            if snap is None:
                continue
            seq, vec, text = snap
            assert np.all(vec == vec[0])                      # one generation, all through
            assert text == str(int(vec[0])).encode()
            seen.add(seq)
        assert len(seen) >= 2                                 # it really was writing meanwhile
    finally:
        stop.set()
        writer.join(5.0)
        shm.close()


def test_events_ring_in_order_and_counts_losses():
    shm = EngineShm.create(150.0)
    try:
        for i in range(5):
            shm.put_event("message", i * 0.1, f"m{i}", {"i": np.int64(i)})
        read, events, lost = shm.take_events(0)
        assert read == 5 and lost == 0
        assert [e[2] for e in events] == ["m0", "m1", "m2", "m3", "m4"] and events[3][3] == {"i": 3}
        for i in range(EVENT_SLOTS + 10):
            shm.put_event("block", 0.0, f"b{i}", {})
        read, events, lost = shm.take_events(read)
        assert lost == 10 and len(events) == EVENT_SLOTS and events[-1][2] == f"b{EVENT_SLOTS + 9}"
        shm.put_event("fault", 0.0, "x" * 5000, {"big": "y" * 5000})   # oversized: truncated, still valid
        _, events, _ = shm.take_events(read)
        assert events[0][0] == "fault" and len(events[0][2]) == 400
    finally:
        shm.close()


def test_trace_ring_keeps_the_last_rows_oldest_first():
    ring = TraceRing(100)
    for n in range(250):
        ring.append(n * 0.01, (n, 0, 0), (n, 1, 1), (0, 0, 0), (n % 100, 0, 0), n)
    rows = ring.last(None, 100.0)
    assert len(rows) == 99 and rows["line"][0] == 151 and rows["line"][-1] == 249
    assert list(ring.last(0.05, 100.0)["line"]) == [245, 246, 247, 248, 249]
    assert np.all(np.diff(rows["t"]) > 0)


def test_heartbeat_watch_reports_after_timeout_only():
    w = HeartbeatWatch(0.25, now_s=0.0)
    assert not w.see(1, 0.0)
    assert not w.see(1, 0.2)
    assert not w.see(2, 0.3)              # it moved: the clock restarts
    assert not w.see(2, 0.5)
    assert w.see(2, 0.56)


def test_trace_rows_are_self_consistent_and_ten_seconds_long(on, profile):
    from console.engine import TRACE_DTYPE
    assert on.jog_increment("x", 0.05).ok
    on.sleep(12.0)
    rows = on.trace()
    assert rows.dtype == TRACE_DTYPE
    assert len(rows) == int(10.0 * profile.sample_hz)
    assert np.allclose(rows["ferr"], rows["ref"] - rows["act"])
    assert np.allclose(np.diff(rows["t"]), profile.period_s)
    assert len(on.trace(0.5)) == round(0.5 * profile.sample_hz)


def test_status_through_shared_memory_equals_the_local_status(on):
    import json

    from console.engine.status_layout import pack, texts, unpack
    assert on.jog_increment("y", 0.02).ok
    on.sleep(0.3)
    eng = on.engine
    vec = np.zeros(VECTOR_LEN)
    pack(eng, vec)
    shm = EngineShm.create(150.0)
    try:
        shm.publish(vec, json.dumps(texts(eng)).encode())
        seq, got, text = shm.snapshot()
        via_shm = unpack(got, json.loads(text), seq=seq)
    finally:
        shm.close()
    local = unpack(vec, texts(eng), seq=seq)
    assert via_shm == local
    assert local.machine_pos[1] > 0 and local.state.value == "JOG" and local.motion == "jog"


def test_realtime_refused_gives_normal_policy_and_a_warning(monkeypatch):
    import os

    from console.engine import rt

    def refuse(*args):
        raise PermissionError(1, "Operation not permitted")

    monkeypatch.setattr(os, "sched_setscheduler", refuse)
    monkeypatch.setattr(os, "sched_setaffinity", refuse)
    monkeypatch.setattr(rt, "_set_timer_slack_ns", lambda ns: None)
    policy, warning = rt.setup_realtime()
    assert policy.startswith("normal (warning:") and "SCHED_FIFO not permitted" in warning
    assert "no CPU affinity" in warning

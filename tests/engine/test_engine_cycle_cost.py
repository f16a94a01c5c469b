"""The cycle's cost is predictable: plain floats, nothing kept per sample, phases timed, memcpy-cheap publishing."""

import gc
import json
import sys

import numpy as np
import pytest

from console.engine import connect
from console.engine.ipc import GC_COLLECTIONS, TIMING_DTYPE, TIMING_WRITTEN, EngineShm
from console.engine.phases import PHASES, PUBLISH
from console.engine.status_layout import VECTOR_LEN, pack, texts, unpack


@pytest.fixture
def client(profile):
    """A virtual engine on the plain SimCard (the recording card of the other tests keeps every write)."""
    c = connect(profile, virtual=True)
    yield c
    c.close()


def _jogging(client, samples=300):
    """x jogging on (its keep-alive stretched, so no command is needed to keep it going), y stepping."""
    assert client.estop_reset().ok and client.machine_on().ok
    assert client.jog("x", 1).ok and client.jog_increment("y", 0.5).ok
    eng = client.engine
    eng.source.deadline_s[0] = eng.time_s + 100.0
    client.cycles(samples)
    return eng


def test_the_engine_vectors_hold_plain_floats_while_moving(client):
    eng = _jogging(client)
    assert eng.vel[0] > 0.0
    for name in ("ref", "servo_ref", "path_ref", "comp", "vel", "acc", "actual", "actual_prev", "ferr"):
        values = getattr(eng, name)
        assert type(values) is list and len(values) == 3, name
        assert all(type(v) is float for v in values), f"{name}: {[type(v).__name__ for v in values]}"
    assert all(type(v) is int for v in eng.dac + eng.counts)


def test_steady_state_samples_leave_nothing_behind(client):
    """A thousand samples of jogging: no object outlives its sample (the card's newest reading replaces the last).

    After a warm-up: the interpreter's free lists and caches fill during the first thousand or so samples.
    """
    eng = _jogging(client)
    gc.collect()
    gc.disable()
    try:
        for _ in range(1000):
            eng.cycle((eng.sample + 1) * eng.period_s)
        objects0, blocks0 = len(gc.get_objects()), sys.getallocatedblocks()
        for _ in range(1000):
            eng.cycle((eng.sample + 1) * eng.period_s)
        kept, blocks = len(gc.get_objects()) - objects0, sys.getallocatedblocks() - blocks0
    finally:
        gc.enable()
    assert eng.vel[0] > 0.0                           # it was moving all along
    assert kept <= 2, f"{kept} objects kept over 1000 samples"
    assert blocks < 20, f"{blocks} memory blocks kept over 1000 samples"


def test_every_phase_is_timed(client):
    eng = _jogging(client)
    eng.cycle((eng.sample + 1) * eng.period_s)
    assert len(eng.phase_ns) == len(PHASES)
    assert all(type(t) is int and t > 0 for t in eng.phase_ns[:PUBLISH]), eng.phase_ns


def test_status_and_trace_through_shared_memory_equal_the_local_ones(client):
    eng = _jogging(client)
    shm = EngineShm.create(eng.profile.sample_hz)
    try:
        shm.publish_engine(eng, json.dumps(texts(eng)).encode())
        seq, got, text = shm.snapshot()
        vec = np.zeros(VECTOR_LEN)
        pack(eng, vec)
        assert np.array_equal(got, vec, equal_nan=True)          # byte for byte the numpy layout
        assert unpack(got, json.loads(text), seq=seq) == unpack(vec, texts(eng), seq=seq)
        for k in range(3):
            shm.trace.append(eng.time_s + k, eng.servo_ref, eng.actual, eng.ferr, eng.dac, 7 + k)
        rows = shm.trace.last(None, eng.profile.sample_hz)
        assert len(rows) == 3 and rows["line"].tolist() == [7, 8, 9]
        assert rows["ref"][0].tolist() == eng.servo_ref and rows["dac"][2].tolist() == eng.dac
        assert rows["act"][1].tolist() == eng.actual and rows["ferr"][1].tolist() == eng.ferr
    finally:
        shm.close()


def test_the_frame_gaps_in_shared_memory_follow_each_change_and_a_whole_vector_publish(client):
    """The packer writes the frame gaps' tail only when their tuple changes: it must still follow every
    change, and a publish() of a whole vector in between must not leave its tail there."""
    eng = _jogging(client)
    shm = EngineShm.create(eng.profile.sample_hz)
    vec = np.zeros(VECTOR_LEN)
    try:
        def published_equals_local():
            shm.publish_engine(eng, None)
            pack(eng, vec)
            return np.array_equal(shm.snapshot()[1], vec, equal_nan=True)

        assert published_equals_local()
        assert eng.frame_gaps.status_ms()[1] > 0.0            # the jog's longest gap this run
        eng.frame_gaps.new_run()                              # -> 0: a new tuple
        assert eng.frame_gaps.status_ms()[1] == 0.0 and published_equals_local()
        shm.publish(np.full(VECTOR_LEN, 7.0), None)
        assert published_equals_local()
    finally:
        shm.close()


def test_the_timing_ring_keeps_each_phase():
    shm = EngineShm.create(150.0)
    try:
        shm.put_timing(12.5, 40.0, [1000 * (k + 1) for k in range(len(PHASES))])
        shm.put_timing(3.0, 20.0, [7] * len(PHASES))
        assert int(shm.ctrl[TIMING_WRITTEN]) == 2
        rows = shm.recent_timing()
        assert rows.dtype == TIMING_DTYPE and rows["lateness_us"].tolist() == [12.5, 3.0]
        assert [int(rows[0][f"{p}_ns"]) for p in PHASES] == [1000 * (k + 1) for k in range(len(PHASES))]
        assert int(rows[1]["publish_ns"]) == 7
        assert int(shm.ctrl[GC_COLLECTIONS]) == 0
    finally:
        shm.close()


def test_a_closed_segment_lets_go_of_its_memory():
    """The struct writers' views must not keep the mapping (close() would fail with BufferError)."""
    import os
    shm = EngineShm.create(150.0)
    name = shm.name
    shm.put_timing(1.0, 1.0)
    shm.close()
    assert not os.path.exists(f"/dev/shm/{name}")


def test_the_idle_collector_runs_only_with_slack_and_only_when_there_is_garbage():
    from console.engine.rt import IdleCollector
    period_s = 0.001
    collector = IdleCollector(period_s)
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        gc.collect()
        assert not collector.maybe_collect(0.0, period_s)               # slack, but nothing to collect
        kept = [[k] for k in range(gc.get_threshold()[0] + 10)]         # containers enough for a collection
        assert not collector.maybe_collect(0.0, 0.4 * period_s)         # garbage, but too little slack
        assert gc.get_count()[0] >= gc.get_threshold()[0]
        assert collector.maybe_collect(0.0, 0.9 * period_s)
        assert gc.get_count()[0] < 10 and collector.collections == 1 and collector.longest_s > 0.0
    finally:
        del kept
        if was_enabled:
            gc.enable()


class _FakeLibc:
    def __init__(self, result, errno=0):
        self.result, self.errno, self.flags, self.calls = result, errno, None, []

    def mlockall(self, flags):
        self.flags = flags
        self.calls.append(flags)
        return self.result


def test_memory_locked_when_permitted_and_the_reason_when_not(monkeypatch):
    import ctypes
    import errno
    import os

    from console.engine import rt
    libc = _FakeLibc(0)
    monkeypatch.setattr(ctypes, "CDLL", lambda *a, **k: libc)
    monkeypatch.setattr(os, "geteuid", lambda: 0)
    # the present pages now, the future ones as they fault in (not a whole allocation at once)
    assert rt.lock_memory() == "" and libc.calls == [rt.MCL_CURRENT, rt.MCL_FUTURE | rt.MCL_ONFAULT]
    libc.result = -1
    monkeypatch.setattr(ctypes, "get_errno", lambda: errno.EPERM)
    reason = rt.lock_memory()
    assert reason.startswith("mlockall not permitted (Operation not permitted") and "RLIMIT_MEMLOCK" in reason


def test_under_a_memlock_cap_only_the_present_pages_are_locked(monkeypatch):
    """Not MCL_FUTURE: past the cap, a later allocation would fail instead of a page being faulted in."""
    import ctypes
    import os
    import resource

    from console.engine import rt
    libc = _FakeLibc(0)
    monkeypatch.setattr(ctypes, "CDLL", lambda *a, **k: libc)
    monkeypatch.setattr(os, "geteuid", lambda: 1000)
    monkeypatch.setattr(resource, "getrlimit", lambda which: (8 << 20, 8 << 20))
    assert "not future pages" in rt.lock_memory() and libc.flags == rt.MCL_CURRENT


def test_the_engine_process_publishes_status_trace_and_events_of_one_sample(homed):
    """process_main._publish: the trace row carries the line the status shows; events drain into the ring."""
    from console.engine.process_main import _publish
    from console.gcode.canon import Block, Kind, blocks_to_array
    program = blocks_to_array([Block(Kind.LINE, 7, end=(0.3, 0.2, -0.05), feed=18.0), Block(Kind.END, 8)])
    assert homed.load_program(program, "p").ok and homed.run().ok
    eng = homed.engine
    assert homed.wait_until(lambda st: st.line == 7, 5.0)     # past any backlash takeup, on the move
    shm = EngineShm.create(eng.profile.sample_hz)
    try:
        gen = _publish(eng, shm, -1)
        assert gen == eng.text_gen and not eng.events
        seq, vec, text = shm.snapshot()
        status = unpack(vec, json.loads(text), seq=seq)
        row = shm.trace.last(None, eng.profile.sample_hz)[-1]
        assert status.line == 7 and int(row["line"]) == 7 and status.program_name == "p"
        assert row["act"].tolist() == eng.actual and float(row["t"]) == eng.time_s
        _, events, _ = shm.take_events(0)
        assert any(e[0] == "block" for e in events)
    finally:
        shm.close()


def test_a_running_program_hands_the_engine_plain_floats_without_an_array_per_sample(homed, monkeypatch):
    """ProgramSource takes the planner's tuples (ref, path_ref, vel, acc), never its fresh numpy arrays."""
    from console.gcode.canon import Block, Kind, blocks_to_array
    from console.motion.planner import Planner
    program = blocks_to_array([Block(Kind.LINE, 7, end=(0.3, 0.2, -0.05), feed=18.0), Block(Kind.END, 8)])
    assert homed.load_program(program, "p").ok and homed.run().ok
    eng = homed.engine
    assert homed.wait_until(lambda st: st.line == 7, 5.0)

    def no_array(self):
        raise AssertionError("a numpy array built in the per-sample path")

    for name in ("ref", "path_ref", "vel", "acc"):
        monkeypatch.setattr(Planner, name, property(no_array))
    homed.cycles(50)
    assert eng.fault == "", eng.fault                 # the old path: "program failed: ... numpy array ..."
    planner = eng.source.planner
    assert eng.vel == list(planner.vel_tuple) and eng.acc == list(planner.acc_tuple) and eng.vel[0] > 0.0
    assert all(type(v) is float for v in eng.vel + eng.acc + eng.ref + eng.path_ref)

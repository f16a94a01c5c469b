"""The engine's CPU in real processes: kept awake (a SCHED_IDLE spinner), the client off it, a held jog over shared memory."""

import multiprocessing as mp
import os
import signal
import time

import pytest

from console.engine import TaskState as S, connect
from console.engine.ipc import CMDS_SENT, JOG_RENEWALS
from console.engine.keep_awake import PROCESS_NAME, start_keep_awake

pytestmark = pytest.mark.realtime       # real processes (outcomes only, nothing timed)


def _spinners() -> list[int]:
    out = []
    for pid in os.listdir("/proc"):
        try:
            with open(f"/proc/{pid}/comm") as f:
                if f.read().strip() == PROCESS_NAME:
                    out.append(int(pid))
        except (OSError, ValueError):
            continue
    return out


def _spinners_of(pid: int) -> list[int]:
    out = []
    for child in _spinners():
        try:
            with open(f"/proc/{child}/status") as f:
                if any(line.split() == ["PPid:", str(pid)] for line in f):
                    out.append(child)
        except OSError:
            continue
    return out


def _wait_for(predicate, timeout_s=5.0):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.02)
    return predicate()


def _pinned_parent(cpu, out, hold):
    os.sched_setaffinity(0, {cpu})
    keeper = start_keep_awake()
    out.put((keeper.pid, keeper.reason))
    if hold:
        time.sleep(60)
    keeper.stop()


def _spawn_parent(hold):
    ctx = mp.get_context("spawn")
    out = ctx.Queue()
    cpu = max(os.sched_getaffinity(0))
    proc = ctx.Process(target=_pinned_parent, args=(cpu, out, hold))
    proc.start()
    pid, reason = out.get(timeout=30)
    return proc, pid, reason, cpu


def test_the_spinner_runs_on_its_parents_cpu_at_sched_idle_and_stops():
    proc, pid, reason, cpu = _spawn_parent(hold=True)
    try:
        assert reason == "" and pid is not None
        assert _wait_for(lambda: pid in _spinners())      # named once its interpreter is up
        assert os.sched_getaffinity(pid) == {cpu}
        assert os.sched_getscheduler(pid) == os.SCHED_IDLE
    finally:
        proc.kill()
        proc.join(5)


def test_the_spinner_dies_with_its_parent():
    """kill -9 of the engine must not leave a process spinning (PR_SET_PDEATHSIG)."""
    proc, pid, _reason, _cpu = _spawn_parent(hold=True)
    assert _wait_for(lambda: pid in _spinners())
    os.kill(proc.pid, signal.SIGKILL)
    proc.join(5)
    assert _wait_for(lambda: pid not in _spinners())


def test_an_unpinned_process_gets_no_spinner():
    if len(os.sched_getaffinity(0)) < 2:
        pytest.skip("one CPU only: every process is pinned")
    keeper = start_keep_awake()
    assert keeper.pid is None and keeper.reason == "not pinned to one CPU"


def _fifo_permitted() -> bool:
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(1))
    except (OSError, AttributeError):
        return False
    os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
    return True


@pytest.mark.parametrize("keep_awake", [True, False])
def test_the_engine_keeps_its_cpu_awake_unless_told_not_to(profile, keep_awake):
    if not _fifo_permitted():
        pytest.skip("SCHED_FIFO not permitted here: the engine is not pinned")
    client = connect(profile, "sim", virtual=False, keep_awake=keep_awake)
    try:
        assert _wait_for(lambda: client.status().loop.policy)
        policy = client.status().loop.policy
        engine = client.proc.pid
        if keep_awake:
            assert _wait_for(lambda: len(_spinners_of(engine)) == 1)     # named once its interpreter is up
            spinners = _spinners_of(engine)
            assert "cpu kept awake" in policy
            assert os.sched_getaffinity(spinners[0]) == os.sched_getaffinity(engine)
        else:
            time.sleep(0.5)
            spinners = _spinners_of(engine)
            assert "keep_awake off" in policy and spinners == []
    finally:
        client.close()
    assert not any(p in _spinners() for p in spinners)


def test_the_client_keeps_its_threads_off_the_engines_cpu_while_it_runs(profile):
    if not _fifo_permitted() or len(os.sched_getaffinity(0)) < 2:
        pytest.skip("the engine is not pinned here, or there is one CPU only")
    mine = os.sched_getaffinity(0)
    client = connect(profile, "sim", virtual=False)
    try:
        engine_cpus = os.sched_getaffinity(client.proc.pid)
        assert len(engine_cpus) == 1
        for tid in map(int, os.listdir("/proc/self/task")):    # the watch thread too, started after
            assert not os.sched_getaffinity(tid) & engine_cpus
    finally:
        client.close()
    assert os.sched_getaffinity(0) == mine


def test_a_held_jog_goes_through_the_pipe_once_then_renews_through_shared_memory(profile):
    client = connect(profile, "sim", virtual=False)
    try:
        assert client.estop_reset().ok and client.machine_on().ok
        ctrl = client.shm.ctrl
        sent0, renewed0 = int(ctrl[CMDS_SENT]), int(ctrl[JOG_RENEWALS])
        t0 = time.monotonic()
        while time.monotonic() - t0 < 1.0:                  # 1 s held, past the 0.15 s time-to-live
            assert client.jog("x", 1).ok
            time.sleep(0.03)
            assert client.status().state == S.JOG
        # the first jog through the pipe, then (but for a renewal late by half the time-to-live on a
        # busy machine) shared memory
        renewals, piped = int(ctrl[JOG_RENEWALS]) - renewed0, int(ctrl[CMDS_SENT]) - sent0
        assert renewals >= 10 and piped < renewals / 3
        x_moving = client.status().machine_pos[0]
        assert _wait_for(lambda: client.status().state == S.IDLE, 3.0)   # released: it stops by itself
        assert client.status().machine_pos[0] > x_moving - 1e-9
        # an engine-side refusal sends the next jog through the pipe, with the engine's answer
        assert client.jog("x", 1).ok
        client.shm.renew_jog(0)                             # a key the engine refuses
        assert _wait_for(lambda: client.shm.jog_refused() > 0, 2.0)
        sent = int(ctrl[CMDS_SENT])
        assert client.jog("x", 1).ok and int(ctrl[CMDS_SENT]) == sent + 1
        assert client.estop().ok
        refused = client.jog("x", 1)
        assert not refused.ok and refused.reason
    finally:
        client.close()

"""Shared memory: one segment per instance, named for its owner; a killed instance's segment goes at the next start."""

import os
import signal
import subprocess
import sys
import time

import pytest

from console.engine.ipc import OWNER_PID, SEGMENT_PREFIX, SHM_DIR, EngineShm, owner_of, remove_stale_segments

pytestmark = pytest.mark.realtime     # a real engine process (outcomes only)

CLIENT = """
import sys, time
from multiprocessing import resource_tracker
from console.engine.process_client import ProcessClient
from console.engine.ipc import ENGINE_PID
from console.profile import load_profile
c = ProcessClient(load_profile("lc30a"), realtime=False)
c.start()
print(c.shm.name, int(c.shm.ctrl[ENGINE_PID]), resource_tracker._resource_tracker._pid, flush=True)
time.sleep(120)
"""


def _segments():
    return {n for n in os.listdir(SHM_DIR) if n.startswith(SEGMENT_PREFIX)}


def _kill(pid):
    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def _wait_gone(pid, timeout_s=10.0):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return
        time.sleep(0.02)


def test_kill_9_of_client_engine_and_tracker_leaves_a_segment_the_next_start_removes():
    proc = subprocess.Popen([sys.executable, "-c", CLIENT], stdout=subprocess.PIPE, text=True)
    name, engine_pid, tracker_pid = proc.stdout.readline().split()
    assert owner_of(name) == proc.pid
    for pid in (proc.pid, int(engine_pid), int(tracker_pid)):   # nobody left to clean up
        _kill(pid)
    proc.wait()
    for pid in (int(engine_pid), int(tracker_pid)):
        _wait_gone(pid)
    assert name in _segments()                                   # what the issue saw (psm_*, 1.2 MB)
    shm = EngineShm.create(150.0)                                # the next instance starts
    try:
        assert name not in _segments()
        assert shm.name.startswith(f"{SEGMENT_PREFIX}{os.getpid()}-") and int(shm.ctrl[OWNER_PID]) == os.getpid()
    finally:
        shm.close()
    assert shm.name not in _segments()


def test_a_live_instances_segment_is_left_alone():
    other = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    fake = f"{SEGMENT_PREFIX}{other.pid}-abcd1234"
    path = os.path.join(SHM_DIR, fake)
    try:
        with open(path, "wb") as f:
            f.write(b"\0" * 64)
        assert fake not in remove_stale_segments()
        assert os.path.exists(path)
        other.kill()
        other.wait()
        assert fake in remove_stale_segments()
        assert not os.path.exists(path)
    finally:
        other.kill()
        if os.path.exists(path):
            os.unlink(path)


def test_the_engine_removes_the_segment_when_its_client_was_killed():
    proc = subprocess.Popen([sys.executable, "-c", CLIENT], stdout=subprocess.PIPE, text=True)
    name, engine_pid, tracker_pid = proc.stdout.readline().split()
    _kill(int(tracker_pid))                # only the engine is left to do it
    _kill(proc.pid)
    proc.wait()
    _wait_gone(int(engine_pid), 15.0)      # it stops the motion, lingers 1 s, exits
    assert name not in _segments()


def test_ctrl_c_while_the_engine_starts_leaves_no_process_and_no_segment(monkeypatch):
    """Ctrl-C during start-up (the engine not ready yet): start() must clean up, as nobody calls close()."""
    from console.engine import process_client
    from console.profile import load_profile

    client = process_client.ProcessClient(load_profile("lc30a"), realtime=False)
    real_sleep = time.sleep

    def interrupted(seconds):          # the first wait for READY is where the user's Ctrl-C lands
        real_sleep(seconds)
        raise KeyboardInterrupt

    monkeypatch.setattr(process_client.time, "sleep", interrupted)
    with pytest.raises(KeyboardInterrupt):
        client.start()
    monkeypatch.undo()
    import multiprocessing
    assert client.proc is None, "start() kept a half-started engine"
    assert not [p for p in multiprocessing.active_children() if p.name == "mill-engine"], "engine left running"
    assert not [n for n in _segments() if owner_of(n) == os.getpid()], "shared memory left behind"


def test_ctrl_c_in_the_middle_of_the_spawn_waits_for_start_to_clean_up(monkeypatch):
    """SIGINT while the child is being spawned: acted on once the spawn is done, then cleaned up."""
    import multiprocessing
    from multiprocessing import process as mp_process

    from console.engine import process_client
    from console.profile import load_profile

    client = process_client.ProcessClient(load_profile("lc30a"), realtime=False)
    real_start = mp_process.BaseProcess.start
    engine_pids = []
    # Ctrl-C as a terminal delivers it (a suite started in a script's background inherits SIGINT ignored,
    # which start() rightly keeps)
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)

    def start_then_interrupt(proc):
        os.kill(os.getpid(), signal.SIGINT)     # lands mid-spawn, as a user's Ctrl-C may
        real_start(proc)
        engine_pids.append(proc.pid)

    monkeypatch.setattr(mp_process.BaseProcess, "start", start_then_interrupt)
    try:
        with pytest.raises(KeyboardInterrupt):
            client.start()
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler, "Ctrl-C handler not restored"
    finally:
        signal.signal(signal.SIGINT, previous)
    monkeypatch.undo()
    assert engine_pids, "the spawn itself was interrupted"
    assert client.proc is None
    assert not [p for p in multiprocessing.active_children() if p.name == "mill-engine"], "engine left running"
    assert not [n for n in _segments() if owner_of(n) == os.getpid()], "shared memory left behind"

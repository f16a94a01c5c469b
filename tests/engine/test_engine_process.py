"""The real engine process on the wall clock: outcomes only (no timing is asserted)."""

import subprocess
import sys

import pytest

from engine_helpers import quick_profile as _quick_profile
from console.engine import TaskState as S, connect
from console.gcode.canon import Block, Kind, blocks_to_array

pytestmark = pytest.mark.realtime


def _wait(client, predicate, timeout_s):
    return client.wait_until(predicate, timeout_s, 0.05)


def test_real_process_homes_and_runs_a_short_program(profile):
    quick = _quick_profile(profile)
    client = connect(quick, "sim", virtual=False)
    try:
        st = client.status()
        assert st.engine_alive and st.state == S.ESTOP and st.loop.policy
        assert client.estop_reset().ok and client.machine_on().ok
        assert client.home().ok
        assert _wait(client, lambda s: s.state != S.HOMING, 60.0)
        assert client.status().homed == (True, True, True)
        program = blocks_to_array([
            Block(Kind.RAPID, 1, end=(0.1, 0.1, -0.05), feed=24.0),
            Block(Kind.LINE, 2, end=(0.2, 0.15, -0.05), feed=18.0),
            Block(Kind.END, 3),
        ])
        assert client.load_program(program, "smoke").ok
        assert client.run().ok
        assert _wait(client, lambda s: s.state == S.IDLE, 60.0)
        client.sleep(0.3)
        st = client.status()
        assert st.fault == "" and st.state == S.IDLE
        # after the program the DRO is the motor side: z may still hold its backlash takeup
        takeup = quick.axes["z"].backlash
        assert st.machine_pos[:2] == pytest.approx((0.2, 0.15), abs=3e-4)
        assert st.machine_pos[2] == pytest.approx(-0.05, abs=takeup + 3e-4)
        kinds = [e.kind for e in client.events()]
        assert "program_end" in kinds and "homed" in kinds and "fault" not in kinds
        assert len(client.trace(1.0)) > 0
        refused = client.jog("q", 1)
        assert not refused.ok and refused.reason.startswith("unknown axis")
    finally:
        client.close()


def test_killed_engine_is_reported(profile):
    client = connect(profile, "sim", virtual=False)
    try:
        assert client.status().engine_alive
        client.kill_engine()
        assert _wait(client, lambda s: not s.engine_alive, 5.0)
        st = client.status()
        assert st.fault.startswith("engine lost") and not st.enabled
        assert client.machine_on().reason.startswith("engine lost")
        assert any(e.kind == "fault" and e.text.startswith("engine lost") for e in client.events())
    finally:
        client.close()


def test_engine_stops_motion_when_client_heartbeat_stops(profile):
    """The engine itself notices, stops the jog and drops the amps (state OFF, its warning), then exits cleanly."""
    client = connect(profile, "sim", virtual=False)
    try:
        assert client.estop_reset().ok and client.machine_on().ok
        assert client.jog_increment("x", 1.0).ok
        assert _wait(client, lambda s: s.state == S.JOG, 5.0)
        client.stop_heartbeat()
        assert _wait(client, lambda s: s.state == S.OFF, 10.0)     # published by the engine: it did this
        st = client.status()
        assert st.machine_pos[0] < 0.5 and not st.enabled and st.dac == (0, 0, 0)
        assert any(e.kind == "warning" and "client lost" in e.text for e in client.events())
        client.proc.join(10.0)
        assert client.proc.exitcode == 0                          # it exited by itself, not a crash
    finally:
        client.close()


def test_engine_process_never_loads_control_or_textual():
    code = ("import sys, console.engine.process_main, console.engine.cycle, console.cards.sim; "
            "print(','.join(m for m in ('control', 'textual', 'scipy', 'matplotlib') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


def test_a_status_caught_mid_update_is_not_read_as_engine_not_started(profile):
    """The engine stopped inside its publish (CI caught a SIGSTOP there): the seqlock stays busy. The client
    has read a status since the engine started, so it keeps that one until its watch says the engine is lost."""
    import os
    import signal
    from console.engine.ipc import HEAD, TAIL
    client = connect(profile, "sim", virtual=False)
    try:
        os.kill(client.proc.pid, signal.SIGSTOP)
        ctrl = client.shm.ctrl
        tail = int(ctrl[TAIL])
        try:
            ctrl[HEAD] = tail + 1                    # as the engine leaves it between its two seqlock words
            first = client.status()
            assert first.engine_alive and first.fault != "engine not started"
            assert _wait(client, lambda s: not s.engine_alive, 5.0)
            assert client.status().fault.startswith("engine lost: no heartbeat")
        finally:
            ctrl[HEAD] = tail
            os.kill(client.proc.pid, signal.SIGCONT)
        assert _wait(client, lambda s: s.engine_alive, 5.0)
    finally:
        client.close()


def test_stalled_engine_is_reported_and_recovery_noticed(profile):
    import os
    import signal
    client = connect(profile, "sim", virtual=False)
    try:
        os.kill(client.proc.pid, signal.SIGSTOP)
        try:
            assert _wait(client, lambda s: not s.engine_alive, 5.0)
            assert client.status().fault.startswith("engine lost: no heartbeat")
        finally:
            os.kill(client.proc.pid, signal.SIGCONT)
        assert _wait(client, lambda s: s.engine_alive, 5.0)
        assert any(e.kind == "warning" and "heartbeat is back" in e.text for e in client.events())
    finally:
        client.close()
    client.close()                                  # twice is harmless
    ack = client.machine_on()
    assert not ack.ok and ack.reason == "engine closed"
    assert not client.status().engine_alive


def test_a_bad_card_spec_fails_the_start_with_the_reason(profile):
    from console.engine.process_client import EngineStartError
    with pytest.raises(EngineStartError, match="unknown card 'usb3'"):
        connect(profile, "usb3", virtual=False)


def test_engine_stops_and_exits_when_its_client_is_killed(tmp_path):
    """kill -9 of the client mid-jog: the engine stops the axis, drops the amps, says why, exits (read from
    its shared memory, which this test keeps mapped after the engine removed it)."""
    import json
    import os
    import time

    from console.engine.ipc import EngineShm
    from console.engine.status_layout import unpack
    code = ("import os, time\n"
            "from console.profile import load_profile\n"
            "from console.engine import connect\n"
            "c = connect(load_profile('lc30a'), 'sim', virtual=False)\n"
            "c.estop_reset(); c.machine_on(); c.jog_increment('x', 1.0)\n"
            "print(c.proc.pid, c.shm.name, flush=True)\n"
            "input()\n"                                   # the test has mapped the memory
            "time.sleep(0.3)\n"
            "os.kill(os.getpid(), 9)\n")
    child = subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    engine_pid, name = child.stdout.readline().split()
    engine_pid = int(engine_pid)
    shm = EngineShm.attach(name, 150.0)
    child.stdin.write("\n")
    child.stdin.flush()
    child.wait(60)

    def gone() -> bool:
        try:
            with open(f"/proc/{engine_pid}/status") as f:
                return any(line.startswith("State:") and "Z" in line for line in f)
        except FileNotFoundError:
            return True

    try:
        deadline = time.monotonic() + 20.0
        while not gone() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert gone(), "the engine outlived its killed client"
        _, vec, text = shm.snapshot()
        st = unpack(vec, json.loads(text) if text else {})
        assert st.state == S.OFF and not st.enabled and st.dac == (0, 0, 0)
        assert st.machine_pos[0] < 0.5                               # stopped short of the 1.0 target
        _, events, _ = shm.take_events(0)
        assert any(kind == "warning" and "client lost" in text for kind, _, text, _ in events)
    finally:
        shm.close()


def test_real_process_times_every_phase_and_says_whether_its_memory_is_locked(profile):
    from console.engine.phases import PHASES
    client = connect(profile, "sim", virtual=False)
    try:
        assert client.estop_reset().ok and client.machine_on().ok and client.jog("x", 1).ok
        client.sleep(0.3)
        policy = client.status().loop.policy
        rows = client.shm.recent_timing()[-20:]
    finally:
        client.close()
    assert "memory locked" in policy or "mlockall" in policy, policy
    assert "memory reserved" in policy, policy        # the prefaulted reserve (memory_reserve.py)
    assert len(rows) == 20
    for name in PHASES:
        assert (rows[f"{name}_ns"] > 0).all(), name

"""The real engine process on the wall clock driving `mill-console card-emulator` over a pty (outcomes only)."""

from __future__ import annotations

import subprocess
import sys

import pytest

from near_home import NEAR_HOME, write_near_home_profile
from serial_helpers import fast_homing, stop_process

from console.engine import TaskState as S
from console.engine import connect
from console.gcode.canon import Block, Kind, blocks_to_array
from console.profile import load_profile

pytestmark = pytest.mark.realtime

# TCP loopback, not a pty: a pty hands bytes over in a normal-priority kernel worker, which a
# loaded test machine can delay for several periods (a true link loss for the engine). Over
# loopback both ends run SCHED_FIFO and nothing else sits between them. The pty is covered on
# the virtual clock (test_serial_engine.py) and by the CLI tests.
LINK = ("--tcp", "0")


@pytest.fixture
def near_home_profile(tmp_path):
    return write_near_home_profile(tmp_path)


@pytest.fixture
def emulator(near_home_profile):
    proc = subprocess.Popen([sys.executable, "-m", "console", "card-emulator", "--profile", near_home_profile,
                             *LINK], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    path = proc.stdout.readline().strip()
    yield proc, path
    stop_process(proc)


def test_engine_process_runs_a_program_on_the_emulator_and_faults_when_it_dies(emulator, near_home_profile):
    proc, path = emulator
    profile = fast_homing(load_profile(near_home_profile))
    assert profile.sim.axes["x"].start == NEAR_HOME["x"]
    # CPU 0: the engine's default is the last CPU, where other engine processes (other tests on
    # this machine) spin at the same SCHED_FIFO priority and could hold ours off for periods.
    client = connect(profile, f"serial:{path}", virtual=False, cpu=0)
    try:
        assert client.status().engine_alive, client.status().fault
        assert client.estop_reset().ok and client.machine_on().ok
        assert client.home().ok
        assert client.wait_until(lambda s: s.state != S.HOMING, 60.0, 0.05)
        st = client.status()
        assert st.homed == (True, True, True), (st.state, st.fault, [(e.kind, e.text) for e in client.events()])
        program = blocks_to_array([Block(Kind.LINE, 1, end=(0.1, 0.05, -0.02), feed=18.0), Block(Kind.END, 2)])
        assert client.load_program(program, "serial-smoke").ok and client.run().ok
        assert client.wait_until(lambda s: s.state != S.AUTO, 60.0, 0.05)
        client.sleep(0.3)
        st = client.status()
        assert st.fault == "" and st.state == S.IDLE
        assert st.machine_pos[:2] == pytest.approx((0.1, 0.05), abs=3e-4)
        assert "program_end" in [e.kind for e in client.events()]
        assert client.jog("x", +1).ok
        client.sleep(0.2)
        proc.kill()                                       # the card dies: its pty closes
        proc.wait(timeout=5)
        assert client.wait_until(lambda s: s.state == S.FAULT, 10.0, 0.02)
        st = client.status()
        assert "link lost" in st.fault and st.dac == (0, 0, 0) and not st.enabled
    finally:
        client.close()

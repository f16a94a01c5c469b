"""Processes killed at random points while a program runs on the wall clock against the card emulator.

Victims: the CLI client, the engine process, the resource tracker, or all three.
After each kill: nothing is left running, the card ends with its DAC at zero and
the amps off (its watchdog trips when the engine's frames stop), and no shared
memory outlives the next start-up.
"""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import time

import pytest

from faults_tally import FULL
from near_home import write_near_home_profile

from console.engine import TaskState as S
from console.engine.ipc import SEGMENT_PREFIX, SHM_DIR, EngineShm, owner_of, remove_stale_segments
from console.engine.status_layout import IDX, STATES
from console.pids import pid_alive

pytestmark = pytest.mark.realtime

# the short share kills everything at once (the hardest case: nobody is left to zero the card but its watchdog)
VICTIMS = ("client", "engine", "tracker", "all") if FULL else ("all",)
# the card's watchdog is 5 periods (33 ms at 150 Hz); the emulator is asked for its summary well after that,
# or a run whose processes all die within a few ms would be judged before the card had time to trip
CARD_TRIP_WAIT_S = 0.5
PROGRAM = "G90 G0 X0.5 Y0.5\nG1 X2 F30\nG1 Y2\nG1 X0.5\nG1 Y0.5\nG4 P2\nM2\n"


@pytest.fixture
def near_home(tmp_path):
    prog = tmp_path / "square.nc"
    prog.write_text(PROGRAM)
    return write_near_home_profile(tmp_path), str(prog)


def _children(pid: int) -> dict[str, int]:
    """The client's engine and resource tracker, by their command lines."""
    found = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            with open(f"/proc/{entry}/cmdline", "rb") as f:
                cmd = f.read().decode(errors="replace")
        except (OSError, IndexError, ValueError):
            continue
        if ppid != pid:
            continue
        if "resource_tracker" in cmd:
            found["tracker"] = int(entry)
        elif "multiprocessing" in cmd or "spawn" in cmd:
            found["engine"] = int(entry)
    return found


def _wait_for_motion(owner: int, timeout_s: float) -> bool:
    """Read the client's engine state from its shared memory until it homes or runs."""
    deadline = time.monotonic() + timeout_s
    shm = None
    try:
        while time.monotonic() < deadline:
            if shm is None:
                names = [n for n in os.listdir(SHM_DIR) if n.startswith(SEGMENT_PREFIX) and owner_of(n) == owner]
                if names:
                    shm = EngineShm.attach(names[0], 150.0)
            elif STATES[int(shm.vec[IDX["state"]])] in (S.HOMING, S.AUTO):
                return True
            time.sleep(0.05)
        return False
    finally:
        if shm is not None:
            shm.close()


def _kill(pid):
    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def _wait_gone(pids, timeout_s):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if not any(pid_alive(p) and not _zombie(p) for p in pids):
            return True
        time.sleep(0.05)
    return False


def _zombie(pid) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] == "Z"
    except OSError:
        return True


def test_random_kills_leave_nothing_running_and_the_card_at_zero(near_home, tally):
    profile, program = near_home
    rng = random.Random(1216)
    for victim in VICTIMS:
        emu = subprocess.Popen([sys.executable, "-m", "console", "card-emulator", "--profile", profile, "--tcp", "0"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        url = emu.stdout.readline().strip()
        client = subprocess.Popen([sys.executable, "-m", "console", "run", program, "--profile", profile,
                                   "--card", f"serial:{url}", "--json"],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            deadline = time.monotonic() + 30
            kids = {}
            while time.monotonic() < deadline and len(kids) < 2:
                kids = _children(client.pid)
                time.sleep(0.05)
            assert set(kids) == {"engine", "tracker"}, kids
            assert _wait_for_motion(client.pid, 60.0), "the engine never started moving"
            time.sleep(rng.uniform(0.0, 3.0))             # homing or the program, somewhere
            targets = {"client": [client.pid], "engine": [kids["engine"]], "tracker": [kids["tracker"]],
                       "all": [client.pid, kids["engine"], kids["tracker"]]}[victim]
            for pid in targets:
                _kill(pid)
            tally["kills"] += len(targets)
            out, _ = client.communicate(timeout=60)      # a killed tracker does not stop the run
            assert _wait_gone([client.pid, *kids.values()], 15.0), f"left running after killing {victim}"
            time.sleep(CARD_TRIP_WAIT_S)
        finally:
            for pid in [client.pid, *kids.values()]:
                _kill(pid)
            emu.send_signal(signal.SIGTERM)
            _, err = emu.communicate(timeout=30)
        tally["runs"] += 1
        card = json.loads(err.rsplit("stopped; ", 1)[1].splitlines()[0])
        assert card["dac"] == [0, 0, 0] and card["enable"] is False, (victim, card)
        if victim == "tracker":
            assert client.returncode == 0 and json.loads(out)["ok"], out    # the run went on to its end
        else:
            assert card["watchdog_trips"] >= 1, card          # the card latched: its host's frames stopped
            tally["faults_latched"] += 1
        remove_stale_segments()                                     # what the next start does
        left = [n for n in os.listdir(SHM_DIR) if n.startswith(SEGMENT_PREFIX) and owner_of(n) == client.pid]
        assert left == [], left

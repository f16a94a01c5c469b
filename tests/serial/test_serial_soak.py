"""Issue 20's soak: task after task on one `mill-console card-emulator` over a real pty, every run checked.

- On the virtual clock (deterministic, the whole list with the seed's Fig. 3.8 program): the link,
  the protocol and the emulator are the real ones; the card watchdog and the reply deadline are
  lengthened, as every virtual-clock host must (docs/decisions.md): virtual time waits.
- On the real clock, the engine process (short, for CI, over TCP loopback): the card's own watchdog
  (5 periods) must never trip, so the engine's longest gap between two frames stays below it in
  every task state (printed), a reconnect after the card died included.
- `make soak` (MILL_SOAK_ROUNDS=N): the real clock over a pty, the whole list with the seed's logo,
  N rounds; prints runs, faults and the largest frame gap per task state.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
from near_home import write_near_home_profile
from serial_helpers import fast_homing, stop_process
from soak_runner import Soak, long_line, mdi_lines, run_sequence, stops_program

from console.cards.serial import SerialCard
from console.engine import connect
from console.profile import load_profile

ROUNDS = int(os.environ.get("MILL_SOAK_ROUNDS", "0") or 0)     # make soak sets it

VIRTUAL_WATCHDOG_S = 2.0       # the test's own pauses between sleep() calls must not trip the card
VIRTUAL_REPLY_S = 0.5          # nor a reply the loaded pty hands over late: virtual time waits for it


@pytest.fixture
def near_home(tmp_path):
    return write_near_home_profile(tmp_path)


@pytest.fixture
def link():
    return ("--pty",)


class Emulator:
    """The card-emulator process (a pty unless the test says --tcp): its path, its tally, a restart."""

    def __init__(self, profile_path: str, link: tuple, log_dir):
        self.profile_path, self.link, self.log_dir = profile_path, link, log_dir
        self.tallies: list[dict] = []           # of every process stopped, in order
        self.proc = None
        self._start(link)

    def _start(self, link) -> None:
        self.log = open(self.log_dir / f"emulator{len(self.tallies)}.err", "w+")
        self.proc = subprocess.Popen([sys.executable, "-m", "console", "card-emulator", "--profile",
                                      self.profile_path, *link], stdout=subprocess.PIPE, stderr=self.log, text=True)
        self.path = self.proc.stdout.readline().strip()
        assert self.path.startswith(("/dev/", "socket://")), self.path

    def stop(self) -> dict:
        """Stop it and read its tally (the last one, when stopped already)."""
        if self.proc.poll() is None or not self.log.closed:
            stop_process(self.proc)
            self.log.seek(0)
            tail = [line for line in self.log.read().splitlines() if "stopped;" in line]
            self.log.close()
            self.tallies.append(json.loads(tail[-1].split("stopped; ", 1)[1]) if tail else {})
        return self.tallies[-1]

    def restart(self) -> None:
        """The card dies; a new one comes up on the same TCP port (the host's URL stays valid)."""
        port = self.path.rsplit(":", 1)[1]
        self.stop()
        self._start(("--tcp", port))


@pytest.fixture
def emulator(near_home, tmp_path, link):
    emu = Emulator(near_home, link, tmp_path)
    yield emu
    emu.stop()


def _check(soak: Soak) -> None:
    print("\n" + soak.report())
    bad = [r for r in soak.results if not r.ok]
    assert not bad, soak.report()


def test_soak_on_the_virtual_clock_over_a_real_pty(emulator, near_home):
    path, counts = emulator.path, emulator.stop
    profile = fast_homing(load_profile(near_home))
    client = connect(profile, card=SerialCard(path, profile, watchdog_s=VIRTUAL_WATCHDOG_S,
                                                   reply_timeout_s=VIRTUAL_REPLY_S))
    try:
        soak = Soak(client, profile)
        run_sequence(soak, seed_programs=("fig3_8",))
        _check(soak)
        assert [r.name for r in soak.results][:2] == ["homing", "fig3_8"]
    finally:
        client.close()
    tally = counts()
    assert tally["watchdog_trips"] == 0 and tally["rx_bad"] == 0 and tally["rx_missing"] == 0, tally


@pytest.mark.realtime
@pytest.mark.parametrize("link", [("--tcp", "0")])
def test_soak_on_the_real_clock_never_trips_the_cards_watchdog(emulator, near_home):
    """Short, for the suite (make test's real-time phase, alone): every leg ends on its end point with no
    fault, the longest frame gap stays under the card's watchdog (a gap that does not trip it is no
    failure; the longest is printed, per task state, with the engine's warnings of where it went),
    and the card counted no watchdog trip until the engine closed."""
    # TCP loopback: what is asserted is the host's own frame gaps; over a pty a loaded machine
    # delays the pty's kernel worker by up to ~90 ms (docs/decisions.md), which trips the card
    # whatever the host does. The long soak (make soak) runs the real clock on a pty.
    profile = fast_homing(load_profile(near_home))
    # The default CPU choice (rt.least_crowded_cpu): not the one other engines crowd at our priority.
    client = connect(profile, f"serial:{emulator.path}", virtual=False)
    try:
        soak = Soak(client, profile, timeout_s=60.0)
        soak.leg("homing", soak.homing)
        soak.leg("M0 and M1", soak.program, "stops", stops_program())
        soak.leg("feed hold, resume", soak.feed_hold, long_line())
        soak.leg("MDI sequence", soak.mdi, mdi_lines())
        soak.leg("jog", soak.jog)
        soak.leg("E-stop, recovery", soak.estop_and_recovery, expect_faults=("E-stop command",))
        soak.leg("card lost and back", soak.card_lost_and_back, emulator.restart, expect_faults=("card lost",))
        _check(soak)
        st = client.status()
        watchdog_ms = max(5 * profile.period_s, 0.02) * 1e3          # the card's default (driver.py)
        assert st.max_frame_gap_ms < watchdog_ms, st.frame_gaps_ms
        assert {"IDLE", "HOMING", "AUTO:RUNNING", "AUTO:STOPPED", "AUTO:HELD", "MDI:RUNNING", "JOG", "FAULT"} \
            <= dict(st.frame_gaps_ms).keys()
    finally:
        client.close()
    first, last = emulator.tallies[0], emulator.stop()
    assert first["watchdog_trips"] == 0, first          # stopped while the host still sent its frames
    assert last["watchdog_trips"] <= 1, last             # the one at the end: the engine closed, frames stopped


@pytest.mark.realtime
@pytest.mark.skipif(ROUNDS <= 0, reason="the long soak: make soak (MILL_SOAK_ROUNDS=N)")
def test_long_soak_on_the_real_clock(emulator, near_home):
    path, counts = emulator.path, emulator.stop
    profile = fast_homing(load_profile(near_home))
    client = connect(profile, f"serial:{path}", virtual=False)
    try:
        soak = Soak(client, profile)
        for _ in range(ROUNDS):
            run_sequence(soak, seed_programs=("fig3_10_logo", "fig3_8"))
        st = client.status()
        runs, failed = len(soak.results), [r for r in soak.results if not r.ok]
        print(f"\nlong soak: {ROUNDS} round(s), {runs} runs, {len(failed)} failed, "
              f"longest frame gap {st.max_frame_gap_ms:.1f} ms")
        _check(soak)
    finally:
        client.close()
        print(f"emulator: {counts()}")

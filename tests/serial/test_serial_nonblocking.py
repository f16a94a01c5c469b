"""Issue 20: a card's reset and a reconnect proceed across samples; the loop never waits for a late reply.

The card is an in-process emulator behind a LatePort: its configuration replies come LATE samples
after the request, and a sample passes only when the engine cycles. A host that waited for the reply
inside one command (as the blocking handshake did, for 322 ms on the real clock) never sees it there.
"""

from __future__ import annotations

import time

import pytest
from late_port import LatePort

from console.cards.serial import SerialCard
from console.cards.serial import frames as fr
from console.engine import TaskState as S
from console.engine import connect
from console.engine import process_main as pm
from console.engine.dispatch import handle

LATE = 10           # samples a configuration reply takes


@pytest.fixture
def rig(profile):
    port = LatePort(profile)
    card = SerialCard("late://", profile, watchdog_s=2.0)
    card.port = port
    client = connect(profile, card=card)          # the handshake at open: replies at once
    client.on_cycle = port.tick
    assert client.estop_reset().ok
    client.cycles(3)
    yield port, card, client
    client.close()


def _watchdog_trip(port, client):
    port.emu.fault = fr.FAULT_WATCHDOG             # the card's watchdog tripped (host frames stopped)
    client.cycles(3)
    st = client.status()
    assert st.state == S.FAULT and "watchdog" in st.fault, st.fault


def _lose_link(port, client):
    port.silent = True                             # the card hangs: no reply for 3 periods = link lost
    client.cycles(4)
    st = client.status()
    assert st.state == S.FAULT and "link lost" in st.fault, st.fault
    port.silent = False                            # the card is back


def test_a_card_reset_sends_a_cyclic_frame_every_sample_while_its_reply_is_late(rig):
    port, card, client = rig
    before = port.sample
    _watchdog_trip(port, client)
    port.late = LATE
    first = port.sample
    ack = client.reset()
    assert ack.ok, ack.reason
    assert client.status().state == S.OFF and port.emu.fault == fr.FAULT_NONE
    assert port.sample - first >= LATE             # the reset took samples, not one blocking call
    client.cycles(3)
    per_sample = port.cyclic_per_sample(before, port.sample)
    assert per_sample == [1] * len(per_sample)     # FAULT, the reset and after: one frame each sample


def test_a_reconnect_proceeds_across_samples_while_each_reply_is_late(rig):
    port, card, client = rig
    _lose_link(port, client)
    port.late = LATE
    first = port.sample
    ack = client.reset()
    assert ack.ok, ack.reason
    assert client.status().state == S.OFF
    # HELLO, CONFIG, RESET, START: each reply LATE samples after its request, the loop cycling meanwhile
    requests = [kind for sample, kind in port.sent if sample >= first and kind != fr.HOST_CYCLIC]
    assert list(dict.fromkeys(requests)) == [fr.HELLO, fr.CONFIG, fr.RESET, fr.START]   # (a slow machine may retry one)
    assert port.sample - first >= 4 * LATE
    assert client.machine_on().ok
    resumed = port.sample
    client.cycles(5)
    assert port.cyclic_per_sample(resumed, port.sample) == [1] * 5
    assert card.read().status.ok


def test_a_second_reset_while_the_card_resets_is_refused_and_an_estop_overtakes_it(rig):
    port, card, client = rig
    _watchdog_trip(port, client)
    port.late = LATE
    eng = client.engine
    later = handle(eng, "reset", {})
    assert handle(eng, "reset", {}) == (False, "a reset of the card is already in progress")
    assert handle(eng, "estop", {}) == (True, "")
    outcome = None
    for _ in range(10 * LATE):
        client.cycles(1)
        outcome = later.poll()
        if outcome is not None:
            break
    assert outcome == (False, "reset overtaken: E-stop is active")
    assert client.status().state == S.ESTOP


class _Pipe:
    """The engine end of the command pipe: the commands queued, nothing sent back."""

    def __init__(self, commands):
        self.commands = list(commands)

    def recv(self):
        return self.commands.pop(0)


def test_the_engine_process_acks_a_reset_when_the_card_has_answered_and_cycles_meanwhile(rig):
    port, card, client = rig
    _watchdog_trip(port, client)
    port.late = LATE
    eng = client.engine
    acks, later = [], []
    running, taken = pm._handle_commands(eng, _Pipe([(7, "reset", {})]), acks, later, 1, float("inf"),
                                         time.perf_counter)
    assert running and taken == 1 and acks == [] and len(later) == 1
    samples = 0
    while later and samples < 10 * LATE:
        client.cycles(1)                       # what the loop does each sample: cycle, then poll
        pm._poll_later(eng, acks, later)
        samples += 1
    assert acks == [(7, True, "")] and samples >= LATE
    assert eng.state == S.OFF


def test_the_handshake_asks_for_the_first_cyclic_frame_again_when_it_is_lost(profile):
    """The card answers START with one cyclic frame; on a lossy link that one may not arrive."""
    port = LatePort(profile)
    port.drop_cyclic = 1
    card = SerialCard("late://", profile, watchdog_s=2.0)
    card.port = port
    card.open()
    try:
        assert [k for _, k in port.sent].count(fr.START) == 2 and card.read().status.ok
    finally:
        card.close()


def test_every_sample_of_the_soak_list_sends_one_cyclic_frame_a_card_reset_included(tmp_path):
    """Homing, M0/M1, hold, single block, MDI, jog, homing again, E-stop and recovery, then a watchdog
    trip and its reset with the card's reply late: one HOST_CYCLIC frame in every sample."""
    from near_home import write_near_home_profile
    from serial_helpers import fast_homing
    from soak_runner import Soak, run_sequence

    from console.cards.sim import SimCard
    from console.profile import load_profile
    profile = fast_homing(load_profile(write_near_home_profile(tmp_path)))
    port = LatePort(profile, SimCard(profile))
    card = SerialCard("late://", profile, watchdog_s=2.0)
    card.port = port
    client = connect(profile, card=card)
    client.on_cycle = port.tick
    try:
        soak = Soak(client, profile, timeout_s=120.0)
        run_sequence(soak, seed_programs=())
        assert all(r.ok for r in soak.results), soak.report()
        _watchdog_trip(port, client)
        port.late = LATE
        assert client.reset().ok and client.machine_on().ok
        client.cycles(3)
        per_sample = port.cyclic_per_sample(1, port.sample)
        assert len(per_sample) > 1000 and set(per_sample) == {1}
    finally:
        client.close()


def test_a_reconnect_to_a_busy_port_does_not_scan_proc_for_its_holder(emulator_factory, profile, cards,
                                                                       monkeypatch):
    """Naming who holds a device reads /proc (~20 ms): fine for open() before the loop, not in a sample."""
    import fcntl
    import os

    from console.cards.serial import port as port_module
    scans = []
    monkeypatch.setattr(port_module, "holder_text", lambda path: scans.append(path) or "someone")
    _, path = emulator_factory()
    card = SerialCard(path, profile, watchdog_s=2.0)
    card.open()
    cards.append(card)
    card._lose("the test pulled the cable")
    card.port.close()
    fd = os.open(path, os.O_RDWR | os.O_NOCTTY | os.O_NONBLOCK)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)     # another console took the device meanwhile
        card.start_clear_faults()
        ok, reason = card.clear_faults_result()
        assert not ok and "port busy" in reason and scans == []
    finally:
        os.close(fd)

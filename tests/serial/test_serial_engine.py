"""The engine on the emulator over a real pty: same end position as on the SimCard; unplug and watchdog faults."""

from __future__ import annotations

import dataclasses
import time

import pytest

from serial_helpers import fast_homing

from console.cards.serial import SerialCard
from console.cards.serial import frames as fr
from console.cards.sim import SimCard
from console.engine import connect

GENEROUS_S = 2.0


def wait_for(predicate, limit_s: float = 5.0) -> bool:
    end = time.monotonic() + limit_s
    while time.monotonic() < end and not predicate():
        time.sleep(0.002)
    return predicate()


@pytest.fixture
def clients():
    made = []
    yield made
    for c in made:
        c.close()


def engine_on(profile, card, clients):
    client = connect(profile, virtual=True, card=card)
    clients.append(client)
    assert client.estop_reset().ok and client.machine_on().ok
    return client


def home_and_move(client):
    assert client.home().ok
    assert client.wait_until(lambda s: s.state.value != "HOMING", 200.0, 0.5)
    assert all(client.status().homed), client.status().fault
    assert client.jog_increment("x", 0.5).ok and client.jog_increment("y", 0.25).ok
    client.sleep(3.0)
    assert client.jog_increment("y", 0.25).ok
    client.sleep(3.0)
    return client.status()


def test_homing_and_moves_end_where_they_do_on_the_sim_card(emulator_factory, profile, clients):
    prof = near_home(profile)
    on_sim = home_and_move(engine_on(prof, SimCard(prof), clients))
    _, path = emulator_factory(SimCard(prof))
    card = SerialCard(path, prof, reply_timeout_s=GENEROUS_S, watchdog_s=GENEROUS_S)
    on_link = home_and_move(engine_on(prof, card, clients))
    assert on_link.machine_pos == on_sim.machine_pos == (0.5, 0.5, 0.0)
    assert on_link.time_s == on_sim.time_s and on_link.state == on_sim.state
    assert card.stats()["missing"] == 0 and card.stats()["bad"] == 0


def jogging_on_the_emulator(emulator_factory, profile, clients, **card_args):
    emu, path = emulator_factory(SimCard(profile))
    card = SerialCard(path, profile, reply_timeout_s=card_args.pop("reply_timeout_s", 0.05), **card_args)
    client = engine_on(profile, card, clients)
    assert client.jog("x", +1).ok
    client.sleep(0.2)
    assert client.status().enabled and any(client.status().dac)
    return emu, card, client


def test_unplugging_faults_the_engine_within_three_periods_with_dac_zero(emulator_factory, profile, clients):
    emu, card, client = jogging_on_the_emulator(emulator_factory, profile, clients, watchdog_s=GENEROUS_S)
    emu.unplug()
    assert wait_for(lambda: emu.link.closed)
    periods = 0
    while client.status().state.value != "FAULT" and periods < 10:
        client.cycles(1)
        periods += 1
    status = client.status()
    assert periods <= 3
    assert status.state.value == "FAULT" and "link lost" in status.fault
    assert status.dac == (0, 0, 0) and not status.enabled


def test_stopping_the_host_trips_the_emulators_watchdog(emulator_factory, profile, clients):
    emu, card, client = jogging_on_the_emulator(emulator_factory, profile, clients, watchdog_s=0.05)
    assert emu.enable and any(emu.dac)
    # the engine stops cycling (a hung host): the card zeroes its DAC on its own clock
    assert wait_for(lambda: emu.fault == fr.FAULT_WATCHDOG)
    assert emu.dac == [0, 0, 0] and not emu.enable
    client.cycles(2)                     # the host comes back: the card's latched fault faults the engine
    status = client.status()
    assert status.state.value == "FAULT" and "watchdog" in status.fault
    assert status.dac == (0, 0, 0) and not status.enabled
    assert card.clear_faults() and client.reset().ok
    client.cycles(2)
    assert client.status().state.value == "OFF" and emu.fault == fr.FAULT_NONE


PROGRAM = "G90 G20\nG1 X0.4 Y0.2 F24\nG2 X0.6 Y0.4 I0.2 J0\nG0 Z-0.05\nG1 X0.5 Y0.3 F18\nM2\n"


def near_home(profile):
    """The lc30a with its simulated axes starting just off their home switches (short homing)."""
    axes = {name: dataclasses.replace(ax, start=ax.home_switch + (0.1 if name != "z" else -0.1))
            for name, ax in profile.sim.axes.items()}
    return fast_homing(dataclasses.replace(profile, sim=dataclasses.replace(profile.sim, axes=axes)))


def run_program(client, profile):
    from console.gcode import decode_text
    program = decode_text(PROGRAM, profile, "ngc")
    assert not program.errors
    assert client.home().ok
    assert client.wait_until(lambda s: s.state.value != "HOMING", 200.0, 0.5)
    assert all(client.status().homed), client.status().fault
    assert client.load_program(program.blocks, "serial-test").ok
    assert client.run().ok
    kinds = []
    for _ in range(600):                 # at most 300 s of engine time
        client.sleep(0.5)
        kinds += [e.kind for e in client.events()]
        if "program_end" in kinds or client.status().state.value == "FAULT":
            break
    client.sleep(0.5)
    return client.status(), kinds


def test_a_program_ends_where_it_does_on_the_sim_card(emulator_factory, profile, clients):
    prof = near_home(profile)
    on_sim, sim_kinds = run_program(engine_on(prof, SimCard(prof), clients), prof)
    assert "program_end" in sim_kinds
    _, path = emulator_factory(SimCard(prof))
    card = SerialCard(path, prof, reply_timeout_s=GENEROUS_S, watchdog_s=GENEROUS_S)
    on_link, link_kinds = run_program(engine_on(prof, card, clients), prof)
    assert link_kinds == sim_kinds
    assert on_link.machine_pos == on_sim.machine_pos and on_link.time_s == on_sim.time_s
    assert card.stats()["missing"] == 0 and card.stats()["bad"] == 0


def test_a_program_completes_with_one_percent_dropped_and_corrupted_frames(emulator_factory, profile, clients):
    prof = near_home(profile)
    on_sim, _ = run_program(engine_on(prof, SimCard(prof), clients), prof)
    emu, path = emulator_factory(SimCard(prof), drop_rate=0.01, corrupt_rate=0.01, seed=11, record=True)
    card = SerialCard(path, prof, reply_timeout_s=0.05, watchdog_s=GENEROUS_S)
    card.sent_log = []
    status, kinds = run_program(engine_on(prof, card, clients), prof)
    # A STATS round trip: the card has handled all we sent, and we have read all it sent before.
    assert card.card_stats() is not None
    counts = emu.counts()
    assert "program_end" in kinds and status.state.value != "FAULT", status.fault
    for got, want in zip(status.machine_pos, on_sim.machine_pos):
        assert abs(got - want) <= 3 * prof.axes["x"].units_per_count
    assert counts["injected_tx_corrupt"] > 0 and counts["injected_rx_corrupt"] > 0
    assert counts["injected_tx_drop"] > 0 and counts["injected_rx_drop"] > 0
    assert card.stats()["bad"] == counts["injected_tx_corrupt"]      # every corrupted frame counted
    assert counts["rx_bad"] == counts["injected_rx_corrupt"]
    sent = {}
    for tick, dac, en in card.sent_log:  # ticks wrap at 16 bits: keep the order of both logs
        sent.setdefault(tick, []).append((dac, en))
    seen = {}
    for tick, dac, en in emu.applied_log:
        k = seen.get(tick, 0)
        assert sent[tick][k] == (dac, en)     # no corrupted setpoint was ever applied
        seen[tick] = k + 1

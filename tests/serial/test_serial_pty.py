"""SerialCard against the emulator over a real pseudo-terminal: same numbers as the SimCard, faults, watchdog."""

from __future__ import annotations

import dataclasses
import time

import pytest
from serial_helpers import MOVE_COUNTS, FakePlant, closed_loop_move

from console.cards.serial import SerialCard, SerialCardError
from console.cards.serial import frames as fr
from console.cards.sim import SimCard

GENEROUS_S = 2.0     # reply deadline and watchdog for tests: a loaded machine must not fake a fault


def wait_for(predicate, limit_s: float = 5.0) -> bool:
    """Poll until predicate() holds (a bound on waiting, not a timing assertion)."""
    end = time.monotonic() + limit_s
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.002)
    return predicate()


def open_card(path, profile, cards, **kwargs):
    kwargs.setdefault("reply_timeout_s", GENEROUS_S)
    kwargs.setdefault("watchdog_s", GENEROUS_S)
    card = SerialCard(path, profile, **kwargs)
    card.open()
    cards.append(card)
    return card


def test_hello_reports_the_card(emulator_factory, profile, cards):
    _, path = emulator_factory()
    card = open_card(path, profile, cards)
    assert card.hello["counter_bits"] == profile.counter_bits and card.hello["dac_bits"] == profile.dac_bits
    assert card.hello["caps"] & fr.CAP_TABLE_POS
    assert card.read().status.ok


def test_a_card_that_does_not_match_the_profile_is_refused(emulator_factory, profile):
    _, path = emulator_factory()
    other = dataclasses.replace(profile, counter_bits=16)
    with pytest.raises(SerialCardError, match="counter bits 12 \\(profile 16\\)"):
        SerialCard(path, other).open()


def test_nothing_on_the_port_is_a_clean_error(profile, tmp_path):
    with pytest.raises(SerialCardError, match="cannot open"):
        SerialCard(str(tmp_path / "no-such-tty"), profile).open()


def test_emulated_sim_card_gives_the_sim_cards_numbers(emulator_factory, profile, cards):
    direct_readings, link_readings = [], []
    direct = closed_loop_move(SimCard(profile), profile, readings=direct_readings)
    emu, path = emulator_factory(SimCard(profile))
    card = open_card(path, profile, cards)
    over_link = closed_loop_move(card, profile, readings=link_readings)
    assert over_link == direct
    assert abs(direct[0] - MOVE_COUNTS[0]) <= 2          # the move really happened
    assert [r.counters for r in link_readings] == [r.counters for r in direct_readings]
    assert [r.home_switch for r in link_readings] == [r.home_switch for r in direct_readings]
    assert card.stats()["missing"] == 0 and card.stats()["bad"] == 0
    assert emu.periods == len(link_readings) - 1


def test_drops_and_corruption_are_counted_and_never_applied(emulator_factory, profile, cards):
    emu, path = emulator_factory(SimCard(profile), drop_rate=0.01, corrupt_rate=0.01, seed=7, record=True)
    card = open_card(path, profile, cards, reply_timeout_s=0.05)
    card.sent_log = []
    final = closed_loop_move(card, profile, ramp_periods=600, settle_periods=200)
    # A STATS round trip: the card has handled all we sent, and we have read all it sent before.
    assert card.card_stats() is not None
    counts = emu.counts()
    assert card.read().status.ok, card.read().status.reason
    for got, want in zip(final, MOVE_COUNTS):
        assert abs(got - want) <= 3                     # the run completes at its target
    assert counts["injected_tx_corrupt"] > 0 and counts["injected_rx_corrupt"] > 0
    assert counts["injected_tx_drop"] > 0 and counts["injected_rx_drop"] > 0
    # every corrupted frame is detected and counted, at each end
    assert card.stats()["bad"] == counts["injected_tx_corrupt"]
    assert counts["rx_bad"] == counts["injected_rx_corrupt"]
    # a setpoint applied by the card is exactly one the host sent for that tick
    sent = {tick: (dac, en) for tick, dac, en in card.sent_log}
    assert len(emu.applied_log) < len(sent)
    for tick, dac, en in emu.applied_log:
        assert sent[tick] == (dac, en)
    assert card.stats()["missing"] >= counts["injected_tx_drop"]


def test_unplugging_faults_within_three_periods(emulator_factory, profile, cards):
    emu, path = emulator_factory(SimCard(profile))
    card = open_card(path, profile, cards, reply_timeout_s=0.05)
    for _ in range(20):
        card.read()
        card.write([30, 30, 30], True)
    assert card.read().status.ok
    emu.unplug()
    assert wait_for(lambda: emu.link.closed)
    periods = 0
    while card.read().status.ok and periods < 10:
        card.write([30, 30, 30], True)
        periods += 1
    status = card.read().status
    assert not status.ok and "link lost" in status.reason
    assert periods <= 3


def test_a_hung_card_faults_the_host_within_three_periods(emulator_factory, profile, cards):
    emu, path = emulator_factory(SimCard(profile), stall_after_s=0.0)
    card = open_card(path, profile, cards, reply_timeout_s=0.02)
    assert card.read().status.ok
    statuses = []
    for _ in range(5):
        card.write([10, 10, 10], True)
        statuses.append(card.read().status)
    assert [s.ok for s in statuses] == [True, True, False, False, False]
    assert "3 periods" in statuses[2].reason


def test_watchdog_zeroes_the_dac_and_stays_faulted_until_reset(emulator_factory, profile, cards):
    plant = FakePlant(profile)
    emu, path = emulator_factory(plant, record=True)
    card = open_card(path, profile, cards, watchdog_s=0.05)
    for _ in range(10):
        card.read()
        card.write([40, -40, 8], True)
    reading = card.read()
    assert reading.status.ok and card.latest.dac_applied == [40, -40, 8] and card.latest.enable_applied
    # the host stops: the card's watchdog trips on its own clock
    assert wait_for(lambda: emu.fault == fr.FAULT_WATCHDOG)
    assert emu.dac == [0, 0, 0] and not emu.enable and emu.watchdog_trips == 1
    pos = list(plant.pos)
    assert wait_for(lambda: emu.periods > 10 + 3)      # free-running periods with the amps off
    assert plant.pos == pos
    # the host comes back: the card answers but applies nothing until reset
    applied = len(emu.applied_log)
    card.write([50, 50, 50], True)
    reading = card.read()
    assert not reading.status.ok and "watchdog" in reading.status.reason
    assert card.latest.dac_applied == [0, 0, 0] and not card.latest.enable_applied
    assert len(emu.applied_log) == applied
    assert card.clear_faults()
    card.write([50, 50, 50], True)
    assert card.read().status.ok and card.latest.dac_applied == [50, 50, 50]


def test_arm_index_reaches_the_card(emulator_factory, profile, cards):
    plant = FakePlant(profile)
    _, path = emulator_factory(plant)
    card = open_card(path, profile, cards)
    card.read()
    card.arm_index(0)
    for _ in range(60):
        card.write([40, 0, 0], True)          # 10 counts per period: passes a multiple of 100
        if card.read().index_latched[0]:
            break
    assert card.read().index_latched[0] and not card.read().index_latched[1]


def test_a_very_noisy_link_trips_the_error_counter(emulator_factory, profile, cards):
    emu, path = emulator_factory(seed=3)
    card = open_card(path, profile, cards, reply_timeout_s=0.05)
    emu.tx_faults.corrupt_rate = emu.rx_faults.corrupt_rate = 0.4     # noise starts after the handshake
    reasons = []
    for _ in range(400):
        card.write([0, 0, 0], False)
        status = card.read().status
        if not status.ok:
            reasons.append(status.reason)
            break
    assert reasons and ("error limit" in reasons[0] or "link lost" in reasons[0])
    assert card.stats()["bad"] > 0


def test_a_new_session_after_a_watchdog_trip_starts_clean(emulator_factory, profile, cards):
    plant = FakePlant(profile)
    emu, path = emulator_factory(plant)
    first = open_card(path, profile, cards, watchdog_s=0.05)
    first.read()
    first.write([40, 40, 40], True)
    first.read()
    first.close()                                   # the host goes away
    assert wait_for(lambda: emu.fault == fr.FAULT_WATCHDOG)
    second = open_card(path, profile, cards)        # the same pty, opened again
    reading = second.read()
    assert reading.status.ok and second.latest.fault == fr.FAULT_NONE
    second.write([8, 8, 8], True)
    assert second.read().status.ok and second.latest.dac_applied == [8, 8, 8]


def test_clear_faults_reconnects_after_a_lost_link(emulator_factory, profile, cards):
    emu, path = emulator_factory(FakePlant(profile), stall_after_s=0.0)
    card = open_card(path, profile, cards, reply_timeout_s=0.02)
    for _ in range(4):
        card.write([0, 0, 0], False)
        card.read()
    assert not card.read().status.ok
    assert not card.clear_faults()                  # the card still hangs: still lost, with the reason
    assert "no card answers" in card.read().status.reason
    emu.stalled, emu.stall_after_s = False, None    # the card recovers
    assert card.clear_faults()
    card.write([5, 5, 5], True)
    assert card.read().status.ok and card.latest.dac_applied == [5, 5, 5]


def test_a_profile_wider_than_the_protocol_is_refused(emulator_factory, profile):
    wide = dataclasses.replace(profile, dac_bits=20)
    _, path = emulator_factory(FakePlant(wide), )
    with pytest.raises(SerialCardError, match="at most 16"):
        SerialCard(path, wide).open()

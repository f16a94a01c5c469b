"""SimCard as a Card: counters and rollover, index latch, switches, linear encoder, noise, faults."""

import dataclasses

import pytest

from console.cards.base import CardReading
from console.cards.sim import SimCard
from console.profile import load_profile
from console.servo import CounterUnwrapper


@pytest.fixture(scope="module")
def lc30a():
    return load_profile("lc30a")


def test_counters_start_at_zero_and_power_on_counts_seat_them(lc30a):
    card = SimCard(lc30a)
    r = card.read()
    assert isinstance(r, CardReading) and r.counters == [0, 0, 0] and r.status.ok
    assert card.power_on_counts() == [30000, 20000, -10000]


@pytest.mark.parametrize("bits", [12, 8])
def test_counter_rolls_over_many_times_at_top_speed_without_a_lost_count(lc30a, bits):
    prof = dataclasses.replace(lc30a, counter_bits=bits)
    card = SimCard(prof)
    u = [CounterUnwrapper(bits) for _ in range(3)]
    for ax, c0 in zip(u, card.power_on_counts()):
        ax.reset(0, c0)
    n = 150 * 9                                  # 9 s at full speed, short of the hard stops
    for k in range(n):
        card.write([127, 127, -127 if k < n // 2 else 127], True)
        raw = card.read().counters
        counts = [ax.update(r) for ax, r in zip(u, raw)]
    truth = [round(card.motor_pos(i) * 10000) for i in range(3)]
    assert counts == truth
    assert abs(counts[0] - 30000) / (1 << bits) > 8          # many rollovers


def test_index_pulse_once_per_motor_rev_with_latch(lc30a):
    card = SimCard(lc30a)
    card.arm_index(0)
    cpr = lc30a.axes["x"].counts_per_motor_rev
    latched_at = None
    for _ in range(300):
        card.write([10, 0, 0], True)
        r = card.read()
        if r.index_latched[0] and latched_at is None:
            latched_at = r.index_counts[0]
    assert latched_at is not None
    assert (latched_at + card.power_on_counts()[0]) % cpr == 0
    assert card.read().index_counts[0] == latched_at          # latched: later marks do not overwrite
    card.arm_index(0)
    assert not card.read().index_latched[0]


def test_home_and_limit_switches(lc30a):
    card = SimCard(lc30a)
    assert card.read().home_switch == [False, False, False]
    for _ in range(150 * 10):
        card.write([-127, 0, 127], True)
    r = card.read()
    assert r.home_switch[0] and r.limit_min[0] and not r.home_switch[1]
    assert r.home_switch[2] and r.limit_max[2]


def test_linear_encoder_on_x_and_dial_gauge_elsewhere(lc30a):
    card = SimCard(lc30a)
    for _ in range(37):
        card.write([33, 17, 0], True)
    r = card.read()
    res = lc30a.sim.axes["x"].linear_encoder_resolution
    assert r.table_pos[0] == pytest.approx(round(card.dial_gauge(0) / res) * res)
    assert r.table_pos[0] != card.dial_gauge(0)
    assert r.table_pos[1] == card.dial_gauge(1)


def _run(card, n=300):
    out = []
    for k in range(n):
        card.write([(k % 50) - 25, 40, -30], True)
        out.append(tuple(card.read().counters))
    return out


def test_same_seed_same_noise_different_seed_differs(lc30a):
    noisy = dataclasses.replace(lc30a, sim=dataclasses.replace(lc30a.sim, noise_counts=2.0))
    a, b, c = _run(SimCard(noisy)), _run(SimCard(noisy)), _run(SimCard(noisy, seed=99))
    assert a == b
    assert a != c


def test_disable_coasts_to_rest(lc30a):
    card = SimCard(lc30a)
    for _ in range(60):
        card.write([60, 0, 0], True)
    for _ in range(60):
        card.write([60, 0, 0], False)
    assert abs(card.plants[0].motor_vel) < 1e-6


def test_faults(lc30a):
    card = SimCard(lc30a)
    card.inject("stall", 0)
    card.inject("encoder_loss", 1)
    card.inject("wrong_polarity", 2)
    for _ in range(30):
        card.write([50, 50, 50], True)
    r = card.read()
    assert card.motor_pos(0) == 3.0 and r.counters[0] == 0
    assert card.motor_pos(1) > 2.0 and r.counters[1] == 0
    assert card.motor_pos(2) < -1.0 and r.counters[2] > 1 << 11      # counting down: wraps below 0
    card.clear_faults()
    card.inject("link_lost")
    stale = card.read()
    assert not stale.status.ok and stale.status.reason == "link lost"
    card.write([127, 127, 127], True)                                  # the watchdog has the amps off
    assert card.read().counters == stale.counters
    with pytest.raises(ValueError):
        card.inject("gremlins")


def test_estop_input_cuts_the_drives(lc30a):
    card = SimCard(lc30a)
    card.set_estop_input(True)
    for _ in range(30):
        card.write([100, 0, 0], True)
    assert card.read().status.estop_input
    assert card.motor_pos(0) == 3.0


def test_one_reading_refilled_in_place_and_a_lost_link_reading_kept_apart(lc30a):
    """read() refills one reading (no object per sample); the link-lost reading is a copy that stays put."""
    card = SimCard(lc30a)
    first = card.read()
    for _ in range(20):
        card.write([60, 0, 0], True)
    assert card.read() is first and first.counters[0] > 0          # the same object, this sample's values
    card.inject("link_lost")
    stale = card.read()
    held = list(stale.counters)
    card.clear_faults()
    for _ in range(20):
        card.write([60, 0, 0], True)
    assert card.read().counters[0] > held[0] and stale.counters == held

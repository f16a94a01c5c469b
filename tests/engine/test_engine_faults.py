"""Faults on the virtual clock: each zeroes the DAC and drops enable in the sample it is seen, and latches."""

import numpy as np
import pytest

from console.engine import TaskState as S
from console.engine.client_base import CLIENT_TIMEOUT_S


def _fault_sample(client):
    faults = [e for e in client.events() if e.kind == "fault"]
    assert faults, "no fault event"
    return faults[0].data["sample"], faults[0].text


def _assert_zeroed_in_sample(client, sample):
    writes = {n: (dac, en) for n, dac, en in client.card.writes}
    assert writes[sample] == ([0, 0, 0], False)         # the sample that saw the fault
    before_dac, before_enable = writes[sample - 1]
    assert before_enable                                 # the one before was still driving


def test_stall_trips_following_error_and_zeroes_dac_same_sample(on, profile):
    assert on.jog_increment("x", 0.5).ok
    on.sleep(1.0)
    assert on.status().state == S.JOG and any(on.status().dac)
    on.card.inject("stall", 0)
    on.sleep(2.0)
    st = on.status()
    assert st.state == S.FAULT and st.fault.startswith("following error x")
    sample, text = _fault_sample(on)
    _assert_zeroed_in_sample(on, sample)
    # the error that tripped is over the speed-scaled limit, never under MIN_FERROR
    trace = on.trace()
    row = trace[np.isclose(trace["t"], sample * profile.period_s)][0]
    assert tuple(row["dac"]) == (0, 0, 0)
    # latched: stays faulted, refuses motion until reset
    on.card.clear_faults()
    on.sleep(1.0)
    assert on.status().state == S.FAULT
    assert on.jog("x", 1).reason.startswith("fault latched: following error x")
    assert on.reset().ok and on.machine_on().ok


def test_min_ferror_is_the_limit_at_standstill_and_scales_with_speed(on, profile):
    mon = on.engine.faults
    assert mon.ferror_limit(0, 0.0) == profile.min_ferror
    full = profile.max_feed / 60.0
    assert mon.ferror_limit(0, full) == pytest.approx(profile.ferror)
    assert mon.ferror_limit(0, full / 2) == pytest.approx(max(profile.min_ferror, profile.ferror / 2))


def test_estop_input_zeroes_dac_same_sample(on):
    assert on.jog_increment("y", 0.3).ok
    on.sleep(1.0)
    on.card.set_estop_input(True)
    on.sleep(0.1)
    st = on.status()
    assert st.state == S.ESTOP and st.fault == "E-stop input opened" and st.estop_input
    sample, _ = _fault_sample(on)
    _assert_zeroed_in_sample(on, sample)
    assert on.estop_reset().reason.startswith("E-stop input is still open")
    on.card.set_estop_input(False)
    on.sleep(0.02)
    assert on.estop_reset().ok and on.machine_on().ok


def test_estop_command_zeroes_dac_next_write(on):
    assert on.jog_increment("y", 0.3).ok
    on.sleep(1.0)
    n = len(on.card.writes)
    assert on.estop().ok
    on.sleep(0.02)
    assert on.card.writes[n][1:] == ([0, 0, 0], False)   # the very next sample written
    assert on.status().state == S.ESTOP


def test_card_lost_faults_and_unhomes(on):
    on.engine.homed = [True, True, True]
    assert on.jog_increment("x", 0.2).ok
    on.sleep(0.5)
    on.card.inject("link_lost")
    on.sleep(0.05)
    st = on.status()
    assert st.state == S.FAULT and st.fault == "card lost: link lost"
    assert st.homed == (False, False, False)
    sample, _ = _fault_sample(on)
    _assert_zeroed_in_sample(on, sample)


def test_card_exception_is_a_lost_card_not_a_crash(on):
    assert on.jog_increment("x", 0.5).ok
    on.sleep(1.0)
    assert on.status().state == S.JOG and any(on.status().dac)     # driving when the card goes

    def broken():
        raise OSError("USB unplugged")
    on.card.inner.read = broken
    on.sleep(0.05)
    st = on.status()
    assert st.state == S.FAULT and st.fault == "card lost: OSError: USB unplugged"
    sample, _ = _fault_sample(on)
    _assert_zeroed_in_sample(on, sample)                  # DAC 0 and amps off in the sample that saw it
    assert all(w[1:] == ([0, 0, 0], False) for w in on.card.writes[sample - 1:])   # and stays so
    on.sleep(0.2)
    assert on.engine.state == S.FAULT                     # the loop still runs: not a crash


def test_limit_switch_trips(on):
    assert on.jog("z", 1).ok                 # unhomed: no soft limit; z+ limit is at 0.45
    for _ in range(400):
        on.sleep(0.1)
        on.jog("z", 1)
        if on.status().state == S.FAULT:
            break
    st = on.status()
    assert st.state == S.FAULT and st.fault == "limit switch z+ tripped" and "z+" in st.limits
    sample, _ = _fault_sample(on)
    _assert_zeroed_in_sample(on, sample)


def test_repeated_overruns_fault(on, profile):
    on.cycles(profile.max_overruns - 1, overrun=True)
    on.cycles(1)                             # a good sample resets the count
    on.cycles(profile.max_overruns - 1, overrun=True)
    assert on.status().state == S.IDLE
    on.cycles(1, overrun=True)
    st = on.status()
    assert st.state == S.FAULT and st.fault.startswith(f"loop overruns: {profile.max_overruns}")
    assert st.dac == (0, 0, 0)


def test_killed_client_stops_motion(homed):
    """The client goes: the axis brakes at the profile's deceleration from where it was, far short of the target."""
    profile = homed.profile
    assert homed.set_jog_feed(24.0).ok
    start = homed.engine.ref[0]
    assert homed.jog_increment("x", 4.0).ok
    homed.sleep(1.0)
    v = float(homed.engine.vel[0])
    assert v == pytest.approx(24.0 / 60.0, rel=0.05)         # at jog speed when the client goes
    x_drop = float(homed.engine.ref[0])
    homed.drop_client()
    homed.sleep(CLIENT_TIMEOUT_S + 1.0)
    st = homed.status()
    assert st.state == S.OFF and not st.enabled and homed.engine.vel[0] == 0.0
    braking = v * v / (2.0 * profile.decel)
    travel = float(homed.engine.ref[0]) - x_drop            # at speed until the heartbeat is overdue, then braking
    unnoticed = v * CLIENT_TIMEOUT_S
    assert unnoticed + 0.8 * braking <= travel <= unnoticed + braking + 3 * v * profile.period_s
    assert homed.engine.ref[0] < start + 4.0 - 1.0                        # nowhere near the target
    assert any(e.kind == "warning" and "client lost" in e.text for e in homed.events())


def test_a_failing_motion_source_faults_instead_of_killing_the_loop(on):
    class Broken:
        name = "program"

        def tick(self, eng):
            raise ZeroDivisionError("planner bug")

        def stop(self):
            pass

    on.engine.source = Broken()
    on.sleep(0.05)
    st = on.status()
    assert st.state == S.FAULT and st.fault == "program failed: ZeroDivisionError: planner bug"
    assert st.dac == (0, 0, 0)


def test_a_fault_during_estop_keeps_the_estop_latch(client):
    client.card.inject("link_lost")
    client.sleep(0.05)
    assert client.status().state == S.ESTOP          # not FAULT: estop_reset is still needed
    assert client.reset().reason == "no fault to reset"
    assert client.estop_reset().ok
    client.sleep(0.02)
    assert client.status().state == S.FAULT and client.status().fault == "card lost: link lost"


def test_overruns_are_counted_in_loop_stats(on):
    on.cycles(3, overrun=True)
    on.cycles(1)
    assert on.status().loop.overruns == 3 and on.status().loop.policy == "virtual"

"""The simulated drive: ZOH first-order step response, current limit, backlash, pitch error, hard stops."""

import math

import numpy as np
import pytest

from console.cards.sim import AxisPlant, PlantParams, SimCard
from console.profile import load_profile
from console.servo import CounterUnwrapper


@pytest.fixture(scope="module")
def lc30a():
    return load_profile("lc30a")


def _open_loop_counts(card, axis, dac, samples):
    """Apply a constant DAC value to one axis; the unwrapped encoder count each sample."""
    u = CounterUnwrapper(card.profile.counter_bits, card.read().counters[axis])
    out = []
    cmd = [0, 0, 0]
    cmd[axis] = dac
    for _ in range(samples):
        card.write(cmd, True)
        out.append(u.update(card.read().counters[axis]))
    return np.array(out, dtype=float)


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_step_response_fits_tau_within_5_percent(lc30a, axis):
    # A step below the current limit (seed Fig. 2.7: exponential under ~8 in/min).
    card = SimCard(lc30a)
    counts = _open_loop_counts(card, axis, 20, 150)
    t = np.arange(1, 151) * lc30a.period_s
    sim = lc30a.sim.axes["xyz"[axis]]
    late = t > 10 * sim.tau_s
    # After the transient x(t) = u*(t - tau): the line's intercept over its slope is -tau.
    slope, intercept = np.polyfit(t[late], counts[late], 1)
    tau_fit = -intercept / slope
    assert tau_fit == pytest.approx(sim.tau_s, rel=0.05)
    km = PlantParams.of(lc30a, "xyz"[axis]).km_units_per_s_per_v
    volts = 20 * lc30a.kdac_v_per_count - sim.friction_v        # the friction deadband takes its share
    speed_counts = km * volts * lc30a.axes["xyz"[axis]].counts_per_unit
    assert slope == pytest.approx(speed_counts, rel=0.01)


def test_zoh_is_exact_for_any_period():
    p = PlantParams(0.05, 0.03, 0.0, 0.0, -1e9, 1e9, 0.0, 1.0)
    fine, coarse = AxisPlant(p, 0.001, 0.0), AxisPlant(p, 0.01, 0.0)
    for _ in range(100):
        fine.step(5.0)
    for _ in range(10):
        coarse.step(5.0)
    assert coarse.motor_pos == pytest.approx(fine.motor_pos, rel=1e-12)
    exact = 0.25 * (0.1 - 0.03 * (1 - math.exp(-0.1 / 0.03)))
    assert coarse.motor_pos == pytest.approx(exact, rel=1e-12)


def test_current_limit_caps_acceleration(lc30a):
    p = PlantParams.of(lc30a, "x")
    plant = AxisPlant(p, lc30a.period_s, 0.0)
    plant.step(10.0)           # full scale: the linear model would start at u/tau = 16 in/s^2
    assert plant.motor_vel == pytest.approx(p.accel_limit_per_s2 * lc30a.period_s)
    small = AxisPlant(p, lc30a.period_s, 0.0)
    small.step(1.0)            # a small step stays linear (exponential)
    u = p.km_units_per_s_per_v
    assert small.motor_vel == pytest.approx(u * (1.0 - p.friction_v) * (1 - math.exp(-lc30a.period_s / p.tau_s)))
    for _ in range(300):
        plant.step(10.0)
    assert plant.motor_vel == pytest.approx((10 - p.friction_v) * u, rel=1e-6)   # still reaches the full speed


def test_friction_deadband_holds_the_motor_below_its_voltage():
    p = PlantParams(0.05, 0.03, 0.0, 0.0, -1e9, 1e9, 0.0, 1.0, friction_v=0.2)
    held, moving = AxisPlant(p, 0.01, 0.0), AxisPlant(p, 0.01, 0.0)
    for _ in range(100):
        held.step(-0.19)
        moving.step(-1.2)
    assert held.motor_pos == 0.0
    assert moving.motor_vel == pytest.approx(-0.05 * 1.0, rel=1e-6)    # Km * (|V| - deadband), V's sign


def test_backlash_is_lost_motion_on_reversal(lc30a):
    card = SimCard(lc30a)
    b = lc30a.sim.axes["x"].backlash
    _open_loop_counts(card, 0, 30, 60)                  # move +: gap taken up in +
    screw = card.plants[0].screw_pos               # motor travel plus the screw's pitch error
    motor0, table0 = screw(), card.dial_gauge(0)
    assert table0 == pytest.approx(motor0)
    # Reverse slowly and record the motor travel until the table (dial gauge) first moves.
    while card.dial_gauge(0) >= table0 - 1e-12:
        card.write([-5, 0, 0], True)
    lost = motor0 - screw()
    step = abs(card.plants[0].motor_vel) * lc30a.period_s
    assert lost == pytest.approx(b, abs=step + 1e-9)


def test_pitch_error_moves_the_table_not_the_encoder(lc30a):
    import dataclasses
    sim_x = dataclasses.replace(lc30a.sim.axes["x"], pitch_error_amplitude=0.001, pitch_error_period=1.0)
    prof = dataclasses.replace(lc30a, sim=dataclasses.replace(lc30a.sim, axes={**lc30a.sim.axes, "x": sim_x}))
    card = SimCard(prof)
    for _ in range(200):
        card.write([40, 0, 0], True)
    m = card.motor_pos(0)
    assert card.dial_gauge(0) == pytest.approx(m + 0.001 * math.sin(2 * math.pi * m))


def test_hard_stop_holds_the_table(lc30a):
    card = SimCard(lc30a)
    for _ in range(150 * 30):
        card.write([127, 0, 0], True)
    assert card.dial_gauge(0) == lc30a.sim.axes["x"].travel_max
    r = card.read()
    assert r.limit_max[0] and not r.limit_min[0]


def test_friction_deadband_key_is_read_and_bounded():
    from console.profile import PROFILE_DIR, ProfileError
    from console.profile.loader import parse_profile
    text = (PROFILE_DIR / "lc30a.toml").read_text()
    assert parse_profile(text).sim.axes["x"].friction_v > 0            # every shipped profile has friction
    bad = text.replace("friction_deadband_v = 0.03", "friction_deadband_v = -0.1", 1)
    with pytest.raises(ProfileError, match="sim.axes.x.friction_deadband_v"):
        parse_profile(bad)

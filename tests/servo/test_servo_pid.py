"""The PID difference equation (seed eq. 2.8) with feedforward, clamp, deadband, limit; DAC quantising."""

import pytest

from console.servo import Pid, PidGains, quantise_dac

TS = 1.0 / 150.0


def test_eq_2_8_terms():
    pid = Pid(PidGains(kp=2.0, ki=3.0, kd=0.03, i_limit=1e9), TS, 1e9)
    out1 = pid.update(10.0)
    assert out1 == pytest.approx(2 * 10 + 3 * TS * 10 + 0.03 / TS * 10)
    out2 = pid.update(4.0)
    assert out2 == pytest.approx(2 * 4 + 3 * TS * 14 + 0.03 / TS * (4 - 10))


def test_feedforward_and_gain_factor():
    pid = Pid(PidGains(kp=0.0, ff1=0.5, ff2=0.25, gain_factor=2.0), TS, 1e9)
    assert pid.update(0.0, 100.0, 40.0) == pytest.approx(2.0 * (50.0 + 10.0))


def test_output_limit():
    pid = Pid(PidGains(kp=1.0), TS, 127)
    assert pid.update(1000.0) == 127
    assert pid.update(-1000.0) == -127


def test_integrator_clamp_and_anti_windup():
    pid = Pid(PidGains(kp=0.0, ki=100.0, i_limit=20.0), TS, 1e9)
    for _ in range(100):
        pid.update(10.0)
    assert pid.integral == pytest.approx(20.0)
    sat = Pid(PidGains(kp=1.0, ki=100.0, i_limit=1000.0), TS, 127)
    for _ in range(500):
        sat.update(500.0)              # saturated all along: the integrator must not wind up
    assert sat.integral < 1.0
    off = Pid(PidGains(kp=0.0, ki=100.0, i_limit=0.0), TS, 1e9)
    assert off.update(10.0) == 0.0


def test_deadband():
    pid = Pid(PidGains(kp=1.0, deadband=2.0), TS, 1e9)
    assert pid.update(1.5) == 0.0
    assert pid.update(-2.0) == 0.0
    assert pid.update(5.0) == pytest.approx(3.0)


def test_reset_zeroes_memory():
    pid = Pid(PidGains(kp=1.0, kd=0.03, ki=1.0, i_limit=10.0), TS, 1e9)
    pid.update(10.0)
    pid.reset()
    assert pid.update(0.0) == 0.0


def test_dac_quantise_and_clip():
    assert quantise_dac(0.49, 127) == 0
    assert quantise_dac(0.5, 127) == 1
    assert quantise_dac(-0.5, 127) == -1
    assert quantise_dac(126.6, 127) == 127
    assert quantise_dac(500.0, 127) == 127
    assert quantise_dac(-500.0, 127) == -127
    assert quantise_dac(float("nan"), 127) == 0


def test_unknown_parameter_is_refused():
    with pytest.raises(ValueError):
        PidGains().with_(kq=1.0)

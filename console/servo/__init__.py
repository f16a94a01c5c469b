"""Servo layer (seed §3.4, the CLU): PID eq. 2.8 with feedforward, counter unwrapping, DAC quantising."""

from console.servo.clu import Clu
from console.servo.counter import CounterUnwrapper
from console.servo.dac import quantise_dac
from console.servo.pid import Pid, PidGains

__all__ = ["Clu", "CounterUnwrapper", "Pid", "PidGains", "quantise_dac"]

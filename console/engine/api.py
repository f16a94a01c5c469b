"""The engine's client API: the only way in (commands with acks, status snapshots, events, trace).

The UI, the calibration wizards and the CLI use nothing but this. Two clients
implement it: the process client (real clock, engine in its own process) and
the virtual client (engine cycle in-process on a virtual clock, for tests,
`run --virtual` and calibration on the simulated card). All positions are in
machine units (inch or mm, as the profile says); speeds in units/min.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Any, Protocol

import numpy as np

# A command that finishes in a later sample (a serial card's reset: RESET or a reconnect) is refused by
# the engine if not done by then; the client waits this long and a little more for its ack.
LATER_LIMIT_S = 5.0


class TaskState(str, Enum):
    ESTOP = "ESTOP"      # E-stop active: amps off, DAC zero
    OFF = "OFF"          # E-stop reset, machine (amps) off
    IDLE = "IDLE"        # manual mode, amps on, nothing moving
    HOMING = "HOMING"
    JOG = "JOG"
    AUTO = "AUTO"        # running a program (see AutoState)
    MDI = "MDI"
    FAULT = "FAULT"      # latched until reset; amps off, DAC zero


class AutoState(str, Enum):
    NONE = "NONE"
    RUNNING = "RUNNING"
    HELD = "HELD"            # feed hold, stopped on the path
    STEP_WAIT = "STEP_WAIT"  # single block: waiting for the next step/cycle start
    STOPPED = "STOPPED"      # M0/M1 program stop, waiting for resume


@dataclass(frozen=True)
class Ack:
    seq: int
    ok: bool
    reason: str = ""     # why refused ("not homed", "machine is off", ...)


@dataclass(frozen=True)
class LoopStats:
    rate_hz: float = 0.0
    policy: str = ""            # "SCHED_FIFO" or "normal (warning: ...)" or "virtual"
    lateness_p50_us: float = 0.0
    lateness_p99_us: float = 0.0
    lateness_max_us: float = 0.0
    lateness_p999_us: float = 0.0   # added by the engine owner (additive)
    overruns: int = 0
    cpu_p50_us: float = 0.0
    cpu_p99_us: float = 0.0


XYZ = tuple[float, float, float]


@dataclass(frozen=True)
class Status:
    seq: int = 0                       # seqlock generation of this snapshot
    heartbeat: int = 0                 # increments every sample
    time_s: float = 0.0                # engine clock (virtual or real)
    state: TaskState = TaskState.ESTOP
    auto_state: AutoState = AutoState.NONE
    enabled: bool = False              # amplifiers enabled
    homed: tuple[bool, bool, bool] = (False, False, False)
    machine_pos: XYZ = (0.0, 0.0, 0.0)     # actual, machine coordinates
    commanded_pos: XYZ = (0.0, 0.0, 0.0)   # reference, machine coordinates
    work_offset: XYZ = (0.0, 0.0, 0.0)     # G54 (+G92) offset: work = machine - offset
    ferror: XYZ = (0.0, 0.0, 0.0)          # reference - actual
    dac: tuple[int, int, int] = (0, 0, 0)
    table_pos: tuple[float | None, float | None, float | None] = (None, None, None)  # dial gauge / linear enc.
    feed_override: float = 1.0             # 0..1.5
    rapid_override: float = 1.0            # 0..1
    single_block: bool = False
    line: int = 0                          # source line of the executing block (0: none)
    block_index: int = 0
    blocks_total: int = 0
    feed_cmd: float = 0.0                  # commanded path speed, units/min
    feed_actual: float = 0.0
    distance_to_go: float = 0.0            # in the current block
    spindle_rpm: float = 0.0
    spindle_dir: int = 0
    fault: str = ""                        # latched fault reason ("" when none)
    homing_axis: str = ""                  # axis being homed now
    homing_phase: str = ""                 # "search", "backoff", "latch", ...
    loop: LoopStats = field(default_factory=LoopStats)
    card: str = ""
    engine_alive: bool = True              # False: the client lost the engine (reason in fault)
    # --- added by the engine owner (additive) ---
    motion: str = ""                       # active motion source: "", "jog", "homing", "program", "mdi", "open_loop"
    program_name: str = ""
    estop_input: bool = False              # the card's hardware E-stop chain is open
    limits: tuple[str, ...] = ()           # active limit switches, e.g. ("x-",)
    # longest gap between two frames sent to the card, wall clock (issue 20): since the engine
    # started, since the last program start, and per task state it began in (("AUTO:STOPPED", ms), ...)
    max_frame_gap_ms: float = 0.0
    run_frame_gap_ms: float = 0.0
    frame_gaps_ms: tuple[tuple[str, float], ...] = ()


@dataclass(frozen=True)
class Event:
    kind: str           # "fault", "message", "warning", "program_end", "homed", "block", "ack"
    time_s: float
    text: str
    data: dict[str, Any] = field(default_factory=dict)


# One row per sample in the trace ring buffer (the last 10 s).
TRACE_DTYPE = np.dtype([
    ("t", np.float64),
    ("ref", np.float64, 3),
    ("act", np.float64, 3),
    ("ferr", np.float64, 3),
    ("dac", np.int32, 3),
    ("line", np.int32),
])


# Standard incremental jog steps (jog_increment accepts any non-zero step).
JOG_STEPS_INCH = (0.0001, 0.001, 0.01, 0.1)
JOG_STEPS_MM = (0.001, 0.01, 0.1, 1.0)


class EngineClient(Protocol):
    """Commands in, status and events out. Every command returns an Ack.

    Command names and arguments (every one may be refused with a reason):
      estop()                      enter ESTOP (always accepted)
      estop_reset()                ESTOP -> OFF
      machine_on() / machine_off() OFF <-> IDLE
      reset()                      clear a latched FAULT -> OFF
      home(axis=None)              one axis ("x"/"y"/"z") or all in the profile's order
      jog(axis, direction, rapid=False)   continuous jog, +1/-1; renew before jog_ttl_s
      jog_increment(axis, step)    signed step in units
      jog_stop(axis=None)
      set_jog_feed(feed)           units/min for continuous and incremental jog
      load_program(blocks, name)   canonical blocks (BLOCK_DTYPE array); the client chunks it
      run(from_line=0)             start the loaded program (must be verified and homed)
      step()                       single block: run one block, then wait
      hold() / resume() / abort()
      set_feed_override(value)     0..1.5
      set_rapid_override(value)    0..1
      mdi(blocks)                  canonical blocks of one MDI line (decoded client-side)
      touch_off(axis, value)       set G54 so the current position reads value
      spindle(rpm, direction)
      open_loop(axis, dac_counts, duration_s)  calibration: DAC step on one axis, others held
      set_axis(axis, **params)     runtime change: backlash, gain_factor, pitch_map, ff1, ff2, kp, kd
      set_backlash_comp(enabled)
      set_single_block(on)         (added) single block on/off, also while running
    The engine's own extras: load_program travels as program_begin/chunk/end; stops (estop,
    abort, jog_stop) are always accepted; refusals also appear as "ack" events.
    """

    def start(self) -> None: ...

    def close(self) -> None: ...

    def command(self, name: str, **args: Any) -> Ack: ...

    def status(self) -> Status: ...

    def events(self) -> list[Event]: ...

    def trace(self, seconds: float | None = None) -> np.ndarray: ...

    def sleep(self, seconds: float) -> None:
        """Let engine time pass: real sleep on the process client, cycles on the virtual one."""
        ...

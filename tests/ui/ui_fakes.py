"""A small fake engine client and fake verifier for UI tests: deterministic, no clocks, no threads."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from console.engine.api import TRACE_DTYPE, Ack, AutoState, Event, LoopStats, Status, TaskState
from console.gcode.canon import BLOCK_DTYPE, Kind

AX = {"x": 0, "y": 1, "z": 2}
DT_S = 0.01


class FakeEngineClient:
    """Implements EngineClient's commands with simple kinematics; `sleep` advances its own clock."""

    def __init__(self, profile):
        self.profile = profile
        self.t = 0.0
        self.state = TaskState.ESTOP
        self.auto = AutoState.NONE
        self.homed = [False, False, False]
        self.pos = np.zeros(3)
        self.target: np.ndarray | None = None
        self.jog_dir = np.zeros(3)
        self.jog_until = 0.0
        self.jog_rapid = False
        self.jog_feed = profile.jog_feed
        self.offset = np.zeros(3)
        self.blocks = np.zeros(0, BLOCK_DTYPE)
        self.program_name = ""
        self.index = 0
        self.single = False
        self.feed_override = 1.0
        self.fault = ""
        self.homing: list[str] = []
        self.homing_left_s = 0.0
        self._events: list[Event] = []
        self._trace: list[tuple] = []
        self.commands: list[tuple[str, dict]] = []
        self.seq = 0
        self.frame_gap_ms = 0.0         # the engine's largest gap between two card frames

    # --- protocol ---
    def start(self) -> None: ...

    def close(self) -> None: ...

    def command(self, name: str, **args) -> Ack:
        self.seq += 1
        self.commands.append((name, args))
        reason = getattr(self, f"_c_{name}", self._unknown)(**args) or ""
        return Ack(self.seq, not reason, reason)

    def load_program(self, blocks, name: str = "program", tools=None) -> Ack:
        return self.command("program", blocks=blocks, program_name=name)

    def mdi(self, blocks) -> Ack:
        return self.command("mdi_blocks", blocks=blocks)

    def status(self) -> Status:
        line = int(self.blocks[min(self.index, len(self.blocks) - 1)]["line"]) \
            if self.state == TaskState.AUTO and len(self.blocks) else 0
        return Status(seq=self.seq, heartbeat=int(self.t / DT_S), time_s=self.t, state=self.state,
                      auto_state=self.auto, enabled=self.state not in (TaskState.ESTOP, TaskState.OFF,
                                                                       TaskState.FAULT),
                      homed=tuple(self.homed), machine_pos=tuple(self.pos), commanded_pos=tuple(self.pos),
                      work_offset=tuple(self.offset), feed_override=self.feed_override,
                      single_block=self.single, line=line, block_index=self.index,
                      blocks_total=len(self.blocks), fault=self.fault,
                      homing_axis=self.homing[0] if self.homing else "",
                      homing_phase="search" if self.homing else "",
                      loop=LoopStats(rate_hz=150.0, policy="virtual"), card="fake",
                      program_name=self.program_name, max_frame_gap_ms=self.frame_gap_ms)

    def events(self) -> list[Event]:
        out, self._events = self._events, []
        return out

    def trace(self, seconds: float | None = None) -> np.ndarray:
        rows = self._trace[-int((seconds or 10.0) / DT_S):]
        return np.array(rows, dtype=TRACE_DTYPE)

    def sleep(self, seconds: float) -> None:
        for _ in range(int(round(seconds / DT_S))):
            self._tick()

    # --- test hooks ---
    def inject_fault(self, reason: str) -> None:
        self.state, self.auto, self.fault = TaskState.FAULT, AutoState.NONE, reason
        self._events.append(Event("fault", self.t, reason))

    # --- commands ---
    def _unknown(self, **_a):
        return "unknown command"

    def _c_estop(self):
        self.state, self.auto, self.target, self.jog_dir[:] = TaskState.ESTOP, AutoState.NONE, None, 0
        self.homing = []

    def _c_estop_reset(self):
        if self.state != TaskState.ESTOP:
            return "not in E-stop"
        self.state = TaskState.OFF

    def _c_machine_on(self):
        if self.state != TaskState.OFF:
            return "machine is not off"
        self.state = TaskState.IDLE

    def _c_machine_off(self):
        self.state = TaskState.OFF if self.state != TaskState.ESTOP else self.state

    def _c_reset(self):
        if self.state != TaskState.FAULT:
            return "no fault"
        self.state, self.fault = TaskState.OFF, ""

    def _idle(self) -> str:
        return "" if self.state in (TaskState.IDLE, TaskState.JOG) else f"machine is {self.state.value}"

    def _c_home(self, axis=None):
        if why := self._idle():
            return why
        self.homing = [axis] if axis else list(self.profile.homing_order)
        self.homing_left_s, self.state = 0.5, TaskState.HOMING

    def _c_jog(self, axis, direction, rapid=False):
        if why := self._idle():
            return why
        self.jog_dir[:] = 0
        self.jog_dir[AX[axis]] = direction
        self.jog_until, self.jog_rapid, self.state = self.t + self.profile.jog_ttl_s, rapid, TaskState.JOG

    def _c_jog_increment(self, axis, step):
        if why := self._idle():
            return why
        self.target = self.pos.copy()
        self.target[AX[axis]] += step
        self.state = TaskState.JOG

    def _c_jog_stop(self, axis=None):
        self.jog_dir[:] = 0

    def _c_set_jog_feed(self, feed):
        self.jog_feed = feed

    def _c_program(self, blocks, program_name):
        self.blocks, self.index, self.program_name = blocks, 0, program_name

    def _c_mdi_blocks(self, blocks):
        if why := self._idle():
            return why
        self.blocks, self.index, self.state, self.auto = blocks, 0, TaskState.AUTO, AutoState.RUNNING

    def _c_run(self, from_line=0):
        if why := self._idle():
            return why
        if not all(self.homed):
            return "not homed"
        self.state, self.auto, self.index, self.single = TaskState.AUTO, AutoState.RUNNING, 0, False

    def _c_step(self):
        if self.state == TaskState.AUTO:
            self.single, self.auto = True, AutoState.RUNNING
            return ""
        if why := self._c_run():
            return why
        self.single = True

    def _c_hold(self):
        if self.auto != AutoState.RUNNING:
            return "not running"
        self.auto = AutoState.HELD

    def _c_resume(self):
        if self.auto not in (AutoState.HELD, AutoState.STEP_WAIT, AutoState.STOPPED):
            return "not held"
        self.auto, self.single = AutoState.RUNNING, False

    def _c_abort(self):
        if self.state == TaskState.AUTO:
            self.state, self.auto = TaskState.IDLE, AutoState.NONE

    def _c_set_feed_override(self, value):
        self.feed_override = value

    def _c_touch_off(self, axis, value):
        self.offset[AX[axis]] = self.pos[AX[axis]] - value

    # --- kinematics ---
    def _tick(self) -> None:
        self.t += DT_S
        if self.state == TaskState.HOMING:
            self.homing_left_s -= DT_S
            if self.homing_left_s <= 0:
                axis = self.homing.pop(0)
                self.homed[AX[axis]] = True
                self.pos[AX[axis]] = self.profile.axes[axis].homing.offset
                self._events.append(Event("homed", self.t, f"{axis} homed, switch to index 0.0123"))
                self.homing_left_s = 0.5
                if not self.homing:
                    self.state = TaskState.IDLE
        elif self.state == TaskState.JOG:
            self._jog_tick()
        elif self.state == TaskState.AUTO and self.auto == AutoState.RUNNING:
            self._auto_tick()
        self._trace.append((self.t, self.pos, self.pos, (1e-4 * math.sin(self.t), 0.0, 0.0), (0, 0, 0), 0))

    def _jog_tick(self) -> None:
        speed_per_s = (self.profile.rapid_feed if self.jog_rapid else self.jog_feed) / 60.0
        if self.target is not None:
            if self._move_to(self.target, speed_per_s):
                self.target, self.state = None, TaskState.IDLE
        elif self.t < self.jog_until:
            self.pos += self.jog_dir * speed_per_s * DT_S
        else:
            self.jog_dir[:] = 0
            self.state = TaskState.IDLE

    def _auto_tick(self) -> None:
        block = self.blocks[self.index]
        done = True
        if int(block["kind"]) in (Kind.RAPID, Kind.LINE, Kind.ARC):
            done = self._move_to(np.array(block["end"]), max(block["feed"], 1.0) * self.feed_override / 60.0)
        elif int(block["kind"]) == Kind.END:
            self.index = len(self.blocks)
        if not done:
            return
        self.index += 1
        if self.index >= len(self.blocks):
            self.state, self.auto, self.index = TaskState.IDLE, AutoState.NONE, 0
            self._events.append(Event("program_end", self.t, "program ended"))
        elif self.single:
            self.auto = AutoState.STEP_WAIT

    def _move_to(self, target: np.ndarray, speed_per_s: float) -> bool:
        delta = target - self.pos
        dist = float(np.linalg.norm(delta))
        step = speed_per_s * DT_S
        if dist <= step:
            self.pos = target.astype(float).copy()
            return True
        self.pos = self.pos + delta / dist * step
        return False


# --- a fake verifier: "G0/G1 X Y Z F" lines; a line containing BAD is an error ---

@dataclass(frozen=True)
class FakeError:
    line: int
    col: int
    code: str
    message: str


@dataclass
class FakeProgram:
    blocks: np.ndarray
    errors: list = field(default_factory=list)
    warnings: list = field(default_factory=list)


@dataclass
class FakeReport:
    program: FakeProgram
    extents_min: tuple = (0.0, 0.0, 0.0)
    extents_max: tuple = (0.0, 0.0, 0.0)
    within_soft_limits: bool = True
    estimated_time_s: float | None = 12.0

    @property
    def ok(self) -> bool:
        return not self.program.errors and self.within_soft_limits


def fake_verifier(path, profile, dialect=None, *, progress=None) -> FakeReport:
    text = open(path, encoding="utf-8").read().splitlines()
    pos, feed, rows, errors = [0.0, 0.0, 0.0], 10.0, [], []
    for number, line in enumerate(text, 1):
        if "BAD" in line:
            errors.append(FakeError(number, line.index("BAD") + 1, "E999", "bad word"))
            continue
        words = {w[0]: w[1:] for w in line.upper().split() if len(w) > 1}
        if words.get("G") not in ("0", "1", "00", "01"):
            continue
        for i, a in enumerate("XYZ"):
            if a in words:
                pos[i] = float(words[a])
        feed = float(words.get("F", feed))
        kind = Kind.RAPID if words["G"] in ("0", "00") else Kind.LINE
        rows.append((kind, number, tuple(pos), feed if kind else 24.0))
        if progress:
            progress(number, len(text))
    blocks = np.zeros(len(rows), dtype=BLOCK_DTYPE)    # fields a row does not set stay zero
    for i, (kind, number, end, block_feed) in enumerate(rows):
        blocks[i]["kind"], blocks[i]["plane"], blocks[i]["line"] = kind, 17, number
        blocks[i]["end"], blocks[i]["feed"] = end, block_feed
    ends = blocks["end"] if len(blocks) else np.zeros((1, 3))
    return FakeReport(FakeProgram(blocks, errors), tuple(ends.min(axis=0)), tuple(ends.max(axis=0)))


def frozen_client(profile) -> FakeEngineClient:
    """A client in the middle of a program, for snapshot tests: same picture every time."""
    client = FakeEngineClient(profile)
    client.state, client.auto, client.homed = TaskState.AUTO, AutoState.RUNNING, [True, True, True]
    client.pos = np.array([1.2345, 0.5, -0.1])
    client._trace = [(i * DT_S, (0, 0, 0), (0, 0, 0), (0.008 * math.sin(i / 40), 0.006 * math.cos(i / 30),
                      0.001 * math.sin(i / 10)), (0, 0, 0), 0) for i in range(500)]
    client.t = 5.0
    client.frame_gap_ms = 7.1
    return client


def status_with(client: FakeEngineClient, **changes) -> Status:
    return replace(client.status(), **changes)

"""Program motion source: the loaded canonical blocks (received in chunks) run through the motion planner."""

from __future__ import annotations

import numpy as np

from console.engine.api import AutoState, TaskState
from console.engine.mover import AxisMover, tick_into
from console.gcode.canon import BLOCK_DTYPE, Kind

PLANNER_TO_AUTO = {"RUNNING": AutoState.RUNNING, "HOLDING": AutoState.RUNNING, "HELD": AutoState.HELD,
                   "STEP_WAIT": AutoState.STEP_WAIT, "STOPPED": AutoState.STOPPED, "DONE": AutoState.NONE}


class ProgramBuffer:
    """Blocks arrive in chunks into one preallocated array; complete once every block has come."""

    def __init__(self, name: str, total: int, tools: dict | None = None):
        self.name = name
        self.tools = tools or {}   # tool number -> tool table comment, for the M6 prompt
        self.blocks = np.zeros(total, dtype=BLOCK_DTYPE)
        self.filled = 0
        self.complete = False
        self.boxes = None          # engine/program_boxes.ProgramBoxes: per-move boxes, measured chunk by chunk

    def add(self, chunk: bytes) -> np.ndarray:
        """Append a chunk; returns the rows it added (for the caller to check)."""
        if len(chunk) % BLOCK_DTYPE.itemsize:
            raise ValueError(f"program chunk of {len(chunk)} bytes is not a whole number of blocks")
        rows = np.frombuffer(chunk, dtype=BLOCK_DTYPE)
        end = self.filled + len(rows)
        if end > len(self.blocks):
            raise ValueError(f"program chunk overflows the announced {len(self.blocks)} blocks")
        self.blocks[self.filled:end] = rows
        self.filled = end
        return self.blocks[end - len(rows):end]


def make_planner(profile, blocks, start):
    from console.motion import Planner    # the motion layer (issue 4)
    return Planner(profile, blocks, start=tuple(float(v) for v in start))


class ProgramSource:
    """AUTO (a loaded program) or MDI (one line's blocks). Maps the planner's states onto the task state."""

    def __init__(self, eng, blocks: np.ndarray, *, mdi: bool, first_block: int = 0, planner=None):
        self.name = "mdi" if mdi else "program"
        self.mdi = mdi
        self.blocks = blocks
        self.first_block = first_block
        release = eng.backlash_release()
        self.planner = planner if planner is not None else make_planner(eng.profile, blocks, eng.ref + release)
        self.release = None
        if release.any():         # first bring the nuts to the planner's starting contact
            speed = eng.profile.backlash_takeup_feed / 60.0
            self.release = [AxisMover(eng.ref[i], eng.profile.accel, eng.profile.decel, eng.period_s)
                            for i in range(3)]
            for i, m in enumerate(self.release):
                m.go(eng.ref[i] + release[i], speed)

        self.aborted = False
        self.last_block = -1
        self.carries_spindle = "spindle_dir" in (blocks.dtype.names or ())
        self.auto_state = AutoState.RUNNING
        self._planner_state, self._mapped = None, AutoState.RUNNING
        eng.apply_overrides(self)

    def numbers(self) -> tuple:
        p = self.planner
        return (p.line, p.block_index + self.first_block, len(self.blocks) + self.first_block,
                p.feed_per_min, p.distance_to_go)

    def stop(self) -> None:
        self.aborted = True
        self.planner.abort()

    def shift(self, axis: int, delta: float) -> None:
        pass

    def _release_tick(self, eng) -> None:
        """The motor crosses the backlash gap; the table (and the DRO's path) stands still."""
        if not tick_into(self.release, eng):
            self.release = None
            eng.comp[:] = (0.0, 0.0, 0.0)
            eng.mech_dir[:] = [1, 1, 1]

    def tick(self, eng) -> bool:
        if self.release is not None:
            self._release_tick(eng)
            return True
        eng.comp[:] = (0.0, 0.0, 0.0)
        p = self.planner
        more = p.tick()
        eng.ref[:] = p.ref_tuple             # plain floats: the engine's vectors hold no numpy scalars
        eng.path_ref[:] = p.path_ref_tuple
        eng.vel[:] = p.vel_tuple
        eng.acc[:] = p.acc_tuple
        for kind, line, value in p.pop_events():
            self._event(eng, kind, line, value)
        if p.block_index != self.last_block:
            self._follow_spindle(eng, self.last_block + 1, p.block_index + 1)
            self.last_block = p.block_index
            eng.emit("block", f"block {p.block_index + self.first_block} line {p.line}",
                     block=int(p.block_index + self.first_block), line=int(p.line))
        planner_state = p.state
        if planner_state is not self._planner_state:  # mapped once per change, not per sample
            self._planner_state = planner_state
            self._mapped = PLANNER_TO_AUTO.get(getattr(planner_state, "name", str(planner_state)), AutoState.RUNNING)
        state = self._mapped
        if more and state != self.auto_state:
            self.auto_state = state
            eng.set_state(TaskState.MDI if self.mdi else TaskState.AUTO, state)
        return more

    def _follow_spindle(self, eng, first: int, stop: int) -> None:
        """The spindle blocks passed since the last tick set the display from the state they carry
        (M3 with no S is on at 0 rpm; the signed rpm of the planner's event would read off)."""
        if not self.carries_spindle or stop <= first:
            return
        passed = self.blocks[max(first, 0):stop]
        spindle = passed[passed["kind"] == Kind.SPINDLE]
        if len(spindle):
            eng.spindle_rpm = float(spindle[-1]["spindle_rpm"])
            eng.spindle_dir = int(spindle[-1]["spindle_dir"])

    def _event(self, eng, kind: str, line: int, value: float) -> None:
        if kind == "spindle" and self.carries_spindle:
            return                       # _follow_spindle has it from the block's own state
        if kind == "spindle":            # signed rpm: + M3, - M4, 0 off
            eng.spindle_rpm = abs(float(value))
            eng.spindle_dir = (value > 0) - (value < 0)
        elif kind in ("stop", "optional_stop"):
            eng.emit("message", f"program stop (line {line}): resume to continue", line=int(line))
        elif kind == "tool":             # M6: the planner stopped; Cycle Start (resume) goes on
            tool = int(value)
            comment = (eng.program.tools.get(tool, "") if eng.program is not None and not self.mdi else "")
            named = f" ({comment})" if comment else ""
            eng.emit("tool_change", f"tool change (line {line}): put in T{tool}{named}, then Cycle Start",
                     line=int(line), tool=tool, comment=comment)
        elif kind == "coolant":
            eng.emit("message", f"coolant {int(value)} (line {line})", line=int(line))

    def finished(self, eng) -> None:
        eng.auto_state = AutoState.NONE
        what = "MDI" if self.mdi else "program"
        if self.aborted:
            eng.emit("message", f"{what} aborted at line {self.planner.line}", line=int(self.planner.line))
        elif not self.mdi:
            eng.emit("program_end", f"program {eng.program.name if eng.program else ''} ended",
                     line=int(self.planner.line))

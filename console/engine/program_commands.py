"""Commands of the automatic modes: program load (chunks), run, step, hold, resume, MDI."""

from __future__ import annotations

import numpy as np

from console.engine.api import AutoState, TaskState
from console.engine.commands import Refused, need
from console.engine.program import ProgramBuffer, ProgramSource
from console.engine.program_boxes import ProgramBoxes
from console.engine.validate import BlockRefused, check_run_limits, check_soft_limits, check_values

S = TaskState
MAX_BLOCKS = 20_000_000
TOOL_COMMENT_CHARS = 200   # an event must fit its shared-memory slot


def program_begin(eng, program_name, total, tools=None):
    """tools: tool number -> tool table comment (the M6 "tool_change" event names the tool with it)."""
    need(eng, S.ESTOP, S.OFF, S.IDLE, S.FAULT, S.JOG, S.HOMING)
    total = int(total)
    if not 0 < total <= MAX_BLOCKS:
        raise Refused(f"a program needs 1..{MAX_BLOCKS} blocks, got {total}")
    try:
        names = {int(k): str(v)[:TOOL_COMMENT_CHARS] for k, v in dict(tools or {}).items()}
    except (TypeError, ValueError):
        raise Refused("tools must map tool numbers to comments") from None
    eng.program = ProgramBuffer(str(program_name), total, names)
    eng.program.boxes = ProgramBoxes(eng.ref)           # measured chunk by chunk as they come
    eng.touch_text()


def program_chunk(eng, data):
    if eng.program is None or eng.program.complete:
        raise Refused("no program load in progress")
    try:
        rows = eng.program.add(bytes(data))
        check_values(rows, eng.profile)
        eng.program.boxes.add(rows)
    except ValueError as exc:            # a bad block (BlockRefused) or a chunk of the wrong size
        eng.program = None
        raise Refused(f"program {exc}" if isinstance(exc, BlockRefused) else str(exc)) from None


def program_end(eng):
    prog = eng.program
    if prog is None or prog.complete:
        raise Refused("no program load in progress")
    if prog.filled != len(prog.blocks):
        eng.program = None
        raise Refused(f"program incomplete: {prog.filled} of {len(prog.blocks)} blocks arrived")
    # the boxes were measured as the chunks came; a run checks them against the soft limits from
    # where the machine stands then
    prog.complete = True
    eng.emit("message", f"program {prog.name} loaded: {prog.filled} blocks", blocks=prog.filled)


def _ready_to_run(eng) -> None:
    need(eng, S.IDLE)
    if eng.program is None or not eng.program.complete:
        raise Refused("no program loaded")
    if not all(eng.homed):
        raise Refused("not homed")


def _start(eng, from_line: int, single_block: bool) -> None:
    blocks = eng.program.blocks
    first = 0
    if from_line:
        later = np.nonzero(blocks["line"] >= from_line)[0]
        if len(later) == 0:
            raise Refused(f"no block at or after line {from_line}")
        first = int(later[0])
        eng.emit("warning", f"running from line {from_line}: modal state before it (spindle, coolant) "
                 "is not replayed", line=from_line)
    start = eng.ref + eng.backlash_release()          # where the planner starts (make_planner's default)
    try:
        check_run_limits(blocks, first, eng.program.boxes, eng.profile, start)
    except BlockRefused as exc:
        raise Refused(f"program refused: {exc}") from None
    eng.single_block = eng.single_block or single_block
    try:
        eng.source = ProgramSource(eng, blocks[first:], mdi=False, first_block=first,
                                   planner=eng.make_planner(blocks[first:], start))
    except (ValueError, RuntimeError) as exc:
        raise Refused(f"planner refused the program: {exc}") from None
    eng.set_state(S.AUTO, AutoState.RUNNING)
    eng.frame_gaps.new_run()


def run(eng, from_line=0):
    _ready_to_run(eng)
    _start(eng, int(from_line), single_block=False)


def step(eng):
    src = eng.source
    if eng.state in (S.AUTO, S.MDI) and isinstance(src, ProgramSource):
        eng.single_block = True
        eng.apply_overrides()
        if eng.auto_state in (AutoState.STEP_WAIT, AutoState.HELD, AutoState.STOPPED):
            if eng.auto_state == AutoState.STEP_WAIT:
                src.planner.step()
            else:
                src.planner.resume()
        return
    _ready_to_run(eng)
    _start(eng, 0, single_block=True)


def hold(eng):
    src = eng.source
    if eng.state not in (S.AUTO, S.MDI) or not isinstance(src, ProgramSource):
        raise Refused("nothing is running")
    if eng.auto_state != AutoState.RUNNING:
        raise Refused(f"program is not running ({eng.auto_state.value.lower()})")
    src.planner.hold()


def resume(eng):
    src = eng.source
    if eng.state not in (S.AUTO, S.MDI) or not isinstance(src, ProgramSource):
        raise Refused("nothing to resume")
    if eng.auto_state == AutoState.RUNNING:
        raise Refused("program is already running")
    if eng.auto_state == AutoState.STEP_WAIT:
        eng.single_block = False              # cycle start out of single block: run on
        eng.apply_overrides()
        src.planner.step()
    else:
        src.planner.resume()


def mdi(eng, blocks):
    need(eng, S.IDLE)
    if not all(eng.homed):
        raise Refused("not homed")
    try:
        arr = np.frombuffer(bytes(blocks), dtype=eng.block_dtype) if isinstance(blocks, (bytes, bytearray)) \
            else np.asarray(blocks)
    except ValueError:
        raise Refused("MDI blocks are not a whole number of canonical blocks") from None
    if len(arr) == 0:
        return
    if arr.dtype != eng.block_dtype:
        raise Refused("MDI blocks must be canonical blocks (BLOCK_DTYPE)")
    start = eng.ref + eng.backlash_release()
    try:
        check_values(arr, eng.profile)
        check_soft_limits(arr, eng.profile, start)
    except BlockRefused as exc:
        raise Refused(f"MDI refused: {exc}") from None
    try:
        eng.source = ProgramSource(eng, arr.copy(), mdi=True, planner=eng.make_planner(arr.copy(), start))
    except (ValueError, RuntimeError) as exc:
        raise Refused(f"planner refused the MDI line: {exc}") from None
    eng.set_state(S.MDI, AutoState.RUNNING)

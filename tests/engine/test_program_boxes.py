"""Issue 20: a program's per-move boxes are measured chunk by chunk as it loads, not whole in one sample.

Measured whole at program_end, a 200,000-line program took 25-38 ms of CPU inside one sample (the
card's watchdog is 33 ms); the boxes and the run's refusals must stay what they were.
"""

import numpy as np
import pytest

from console.engine import program_boxes, validate
from console.engine.client_base import CHUNK_BLOCKS
from console.engine.program_boxes import ProgramBoxes
from console.gcode.canon import Block, Kind, blocks_to_array
from console.gcode.extents import geometry


def _zigzag(n: int, z: float = -0.1) -> list[Block]:
    """Lines and arcs, with dwells between (blocks that are not moves), all inside lc30a's limits."""
    out, line = [], 1
    for i in range(n):
        x = 0.5 + 0.3 * (i % 2)            # from the other x: a half circle about (0.65, 0.5) or a line
        if i % 7 == 3:
            out.append(Block(Kind.ARC, line, end=(x, 0.5, z), center=(0.65, 0.5, z), direction=1 if i % 2 else -1,
                             turns=1, feed=24.0))
        else:
            out.append(Block(Kind.LINE, line, end=(x, 0.5, z), feed=24.0))
        line += 1
        if i % 50 == 0:
            out.append(Block(Kind.DWELL, line, p=0.01))
            line += 1
    return out


def _measured(blocks, start):
    boxes = ProgramBoxes(start)
    for a in range(0, len(blocks), CHUNK_BLOCKS):
        boxes.add(blocks[a:a + CHUNK_BLOCKS])
    return boxes


def test_chunk_by_chunk_boxes_equal_the_whole_programs():
    blocks = blocks_to_array(_zigzag(1000) + [Block(Kind.END, 99999)])
    start = (0.1, 0.2, -0.05)
    boxes, whole = _measured(blocks, start), geometry(blocks, start)
    lo, hi, line, rows = boxes.arrays()
    assert boxes.moves == len(whole.lo) > 4 * CHUNK_BLOCKS // 2
    assert np.array_equal(lo, whole.lo) and np.array_equal(hi, whole.hi) and np.array_equal(line, whole.line)
    assert np.array_equal(rows, np.flatnonzero(blocks["kind"] <= Kind.ARC))
    for block in (0, 1, 257, 600, len(blocks) - 1, len(blocks)):      # block -> its move and back
        j = boxes.first_move_at_or_after(block)
        assert j == int(np.searchsorted(rows, block))
        assert j == boxes.moves or boxes.move_row(j) == rows[j]


@pytest.mark.parametrize("bad_at", [5, 300, 900])
def test_a_run_refuses_the_first_move_out_of_the_limits_naming_its_line(profile, bad_at):
    moves = _zigzag(1000)
    bad = moves[bad_at]
    moves[bad_at] = Block(Kind.LINE, bad.line, end=(0.6, 9.0, -0.1), feed=24.0)   # far above Y's soft max
    moves[bad_at + 40] = Block(Kind.LINE, moves[bad_at + 40].line, end=(-9.0, 0.5, -0.1), feed=24.0)
    moves[bad_at + 41] = Block(Kind.LINE, moves[bad_at + 41].line, end=(0.5, 0.5, -0.1), feed=24.0)
    blocks = blocks_to_array(moves + [Block(Kind.END, 99999)])
    start = np.array([0.5, 0.5, -0.1])
    with pytest.raises(validate.BlockRefused) as chunked:
        validate.check_run_limits(blocks, 0, _measured(blocks, start), profile, start)
    assert f"line {bad.line}: Y goes to 9.0000" in str(chunked.value)
    later = int(np.flatnonzero(blocks["line"] > moves[bad_at + 41].line)[0])
    validate.check_run_limits(blocks, later, _measured(blocks, start), profile, start)   # after both: fine


def test_no_command_of_a_load_and_run_measures_more_than_a_chunk(homed, monkeypatch):
    """Each command's share of the loop stays bounded: no measurement spans the whole program."""
    sizes = []

    def counting(blocks, start=(0.0, 0.0, 0.0)):
        sizes.append(len(blocks))
        return geometry(blocks, start)

    monkeypatch.setattr(program_boxes, "geometry", counting)
    monkeypatch.setattr(validate, "geometry", counting)
    blocks = blocks_to_array(_zigzag(3000) + [Block(Kind.END, 99999)])
    assert homed.load_program(blocks, "long").ok
    ack = homed.run()
    assert ack.ok, ack.reason
    assert sizes and max(sizes) <= CHUNK_BLOCKS

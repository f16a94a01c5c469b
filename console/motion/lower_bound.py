"""The shortest time a program could take: every move at its feed (or rapid) within the limits, no acceleration."""

from __future__ import annotations

from console.motion import ops as O
from console.motion.stream import MotionParams, OpStream, as_block_array


def lower_bound_s(profile, blocks, start=(0.0, 0.0, 0.0), dialect=None) -> float:
    """sum(length / min(F, machine and axis limits)) over the moves the planner would run, seconds."""
    p = MotionParams(profile, dialect)
    stream = OpStream(p, as_block_array(blocks), start)
    samples = 0.0
    while True:
        ops = stream.next_ops()
        if ops is None:
            return samples * p.period_s
        for op in ops:
            if op.kind == O.MOVE and op.rate_blu > 0.0:
                samples += op.length_blu / op.rate_blu

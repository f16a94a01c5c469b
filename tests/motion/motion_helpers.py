"""Helpers for the motion tests: block builders and a full-run recorder."""

from __future__ import annotations

from console.gcode.canon import Block, Kind, Plane, blocks_to_array
from console.motion import Planner, PlannerState


def line(n, end, feed):
    return Block(Kind.LINE, n, end=tuple(end), feed=feed)


def rapid(n, end, feed=0.0):
    return Block(Kind.RAPID, n, end=tuple(end), feed=feed)


def arc(n, end, center, feed, direction=-1, plane=Plane.XY, turns=1):
    return Block(Kind.ARC, n, end=tuple(end), center=tuple(center), feed=feed, direction=direction,
                 plane=plane, turns=turns)


def program(*blocks):
    return blocks_to_array(list(blocks))


def run(planner: Planner, limit: int = 2_000_000, auto_resume: bool = True):
    """Tick to DONE; returns a list of per-sample records (resuming M0/M1 and steps)."""
    out = []
    for _ in range(limit):
        if not planner.tick():
            return out
        out.append((tuple(planner.ref), tuple(planner.path_ref), planner.speed_blu, planner.line,
                    planner.block_index, planner.state, planner.feed_per_min, planner.in_takeup))
        if auto_resume and planner.state in (PlannerState.STOPPED, PlannerState.STEP_WAIT):
            planner.resume()
    raise AssertionError("planner did not finish")

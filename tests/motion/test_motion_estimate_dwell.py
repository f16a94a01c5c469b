"""A long dwell is counted, not walked: the offset-mode tail replays at most a ramp's worth of it."""

from dataclasses import replace

import pytest

from motion_helpers import line, program, run
from console.gcode.canon import Block, Kind
from console.motion import Planner
from console.motion import planner as planner_module
from console.motion.estimate import count_samples


class CountingPlanner(Planner):
    ticks = 0

    def tick(self):
        CountingPlanner.ticks += 1
        return super().tick()


@pytest.mark.parametrize("where", ["between", "after"])
def test_offset_tail_counts_a_long_dwell_without_walking_it(mm, monkeypatch, where):
    prof = replace(mm, backlash_mode="offset")
    dwell_s = 20.0
    moves = [line(1, (10.0, 0, 0), 600.0), line(2, (5.0, 3.0, 0), 600.0)]
    dwell = Block(Kind.DWELL, 3, p=dwell_s)
    blocks = program(*moves, dwell, line(4, (0.0, 0, 0), 600.0)) if where == "between" else \
        program(*moves, line(4, (0.0, 0, 0), 600.0), dwell)
    pl = Planner(prof, blocks, (0, 0, 0))
    run(pl)
    monkeypatch.setattr(planner_module, "Planner", CountingPlanner)
    CountingPlanner.ticks = 0
    for fast in (True, False):
        assert count_samples(prof, blocks, fast=fast) == pl.samples
    assert CountingPlanner.ticks < dwell_s * prof.sample_hz      # two replays, neither walked the dwell

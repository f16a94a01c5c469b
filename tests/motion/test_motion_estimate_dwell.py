"""A long dwell is counted, not walked: a replay (offset-mode tail, look-ahead count) runs a ramp's worth of it."""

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


@pytest.mark.parametrize("path_mode", ["G61.1", "G64"])      # trapezoids, or the look-ahead's own count
@pytest.mark.parametrize("where", ["between", "after"])
def test_a_long_dwell_is_counted_without_walking_it(mm, monkeypatch, where, path_mode):
    prof = replace(mm, backlash_mode="offset", path_mode=path_mode)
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


@pytest.mark.parametrize("path_mode", ["G61.1", "G64"])
def test_a_dwell_after_the_program_end_is_not_counted(mm, path_mode):
    prof = replace(mm, backlash_mode="offset", path_mode=path_mode)
    blocks = program(line(1, (10.0, 0, 0), 600.0), Block(Kind.END, 2), Block(Kind.DWELL, 3, p=5.0))
    pl = Planner(prof, blocks, (0, 0, 0))
    run(pl)
    assert count_samples(prof, blocks) == count_samples(prof, blocks, fast=False) == pl.samples

"""Operator controls: feed override, feed hold (mid-arc), single block, abort, M0/M1, dwell, events."""

import math
from dataclasses import replace

import pytest

from motion_helpers import arc, line, program, rapid, run
from console.gcode.canon import Block, Kind
from console.motion import Planner, PlannerState
from console.motion.path import distance_to_path


@pytest.fixture
def flat(lc30a):
    return replace(lc30a, backlash_mode="none")


def ticks(pl, n):
    for _ in range(n):
        assert pl.tick()


def test_feed_override_takes_effect_next_sample_within_accel(flat):
    pl = Planner(flat, program(line(1, (2, 0, 0), 12)), (0, 0, 0))
    ticks(pl, 100)                                    # at 12 in/min after 30 samples
    rate = pl.params.rate_blu(12)
    assert pl.speed_blu == pytest.approx(rate)
    pl.set_feed_override(1.5)
    pl.tick()
    assert pl.speed_blu == pytest.approx(rate + pl.params.acl_blu)      # changing already
    speeds = []
    for _ in range(60):
        pl.tick()
        speeds.append(pl.speed_blu)
    assert max(speeds) == pytest.approx(1.5 * rate)
    pl.set_feed_override(0.25)
    prev = pl.speed_blu
    pl.tick()
    assert pl.speed_blu == pytest.approx(prev - pl.params.dcl_blu)
    recs = run(pl)
    assert recs[-1][1] == (2.0, 0.0, 0.0)
    assert all(r[2] <= 0.25 * rate + 1e-12 for r in recs[60:])
    sp = [r[2] for r in recs]
    assert max(abs(b - a) for a, b in zip(sp, sp[1:])) <= pl.params.dcl_blu * (1 + 1e-9)


def test_override_above_machine_max_is_clamped(flat):
    pl = Planner(flat, program(line(1, (2, 0, 0), 24)), (0, 0, 0))
    pl.set_feed_override(1.5)
    recs = run(pl)
    assert max(r[2] for r in recs) <= pl.params.rate_blu(24.0) * (1 + 1e-12)


def test_zero_override_stands_still_then_continues(flat):
    pl = Planner(flat, program(line(1, (1, 0, 0), 12)), (0, 0, 0))
    ticks(pl, 50)
    pl.set_feed_override(0.0)
    ticks(pl, 100)
    x = pl.path_ref[0]
    ticks(pl, 10)
    assert pl.path_ref[0] == x and pl.state is PlannerState.RUNNING
    pl.set_feed_override(1.0)
    assert run(pl)[-1][1] == (1.0, 0.0, 0.0)


def test_hold_mid_arc_stops_on_the_arc_and_resumes_to_the_end(flat):
    blocks = program(arc(1, (1.0, 0, 0), (0.5, 0, 0), 18, direction=-1))   # a half circle
    start = (0.0, 0.0, 0.0)
    pl = Planner(flat, blocks, start)
    ticks(pl, 200)
    pl.hold()
    assert pl.state is PlannerState.HOLDING
    prev = pl.speed_blu
    n = 0
    while pl.state is PlannerState.HOLDING:
        pl.tick()
        n += 1
        assert prev - pl.speed_blu <= pl.params.dcl_blu * (1 + 1e-9)
        prev = pl.speed_blu
        assert distance_to_path(pl.path_ref, blocks[0], start) < 1e-12
    assert pl.state is PlannerState.HELD and n > 5
    held_at = tuple(pl.path_ref)
    ticks(pl, 30)
    assert tuple(pl.path_ref) == held_at and pl.feed_per_min == 0.0
    assert 0 < held_at[0] < 1.0 and held_at[1] > 0.1          # mid-arc, on the upper half
    pl.resume()
    recs = run(pl)
    assert recs[-1][1] == (1.0, 0.0, 0.0)
    assert all(distance_to_path(r[1], blocks[0], start) < 1e-12 for r in recs)


def test_hold_during_line_then_abort_ends_on_the_path(flat):
    blocks = program(line(1, (1, 1, 0), 24), line(2, (2, 1, 0), 24))
    pl = Planner(flat, blocks, (0, 0, 0))
    ticks(pl, 80)
    pl.abort()
    assert pl.state is PlannerState.HOLDING
    recs = run(pl)
    assert pl.state is PlannerState.DONE
    x, y, _ = recs[-1][1]
    assert x == pytest.approx(y, abs=1e-15) and 0 < x < 1
    assert ("end", 1, -1.0) in pl.pop_events()
    assert not pl.tick()


def test_single_block_stops_at_every_block_end(flat):
    ends = [(0.5, 0, 0), (0.5, 0.5, 0), (0.0, 0.5, 0.1), (0.0, 0.0, 0.1)]
    blocks = program(*[line(i + 1, e, 20) for i, e in enumerate(ends)])
    pl = Planner(flat, blocks, (0, 0, 0))
    pl.set_single_block(True)
    stops = []
    for _ in range(100000):
        if not pl.tick():
            break
        if pl.state is PlannerState.STEP_WAIT:
            stops.append(tuple(pl.path_ref))
            for _ in range(3):                         # it waits
                pl.tick()
                assert pl.state is PlannerState.STEP_WAIT and tuple(pl.path_ref) == stops[-1]
            pl.step()
    # every block end but the last, where the program simply ends
    assert stops == [tuple(float(c) for c in e) for e in ends[:-1]]
    assert pl.state is PlannerState.DONE and tuple(pl.path_ref) == ends[-1]


def test_program_stop_and_optional_stop(flat):
    blocks = program(line(1, (0.1, 0, 0), 20), Block(Kind.STOP, 2), line(3, (0.2, 0, 0), 20),
                     Block(Kind.OPTIONAL_STOP, 4), line(5, (0.3, 0, 0), 20), Block(Kind.END, 6))
    pl = Planner(flat, blocks, (0, 0, 0))
    states = []
    while pl.tick():
        if pl.state is PlannerState.STOPPED:
            states.append((pl.line, tuple(pl.path_ref)))
            pl.tick()
            assert pl.state is PlannerState.STOPPED
            pl.resume()
    assert states == [(2, (0.1, 0.0, 0.0)), (4, (0.2, 0.0, 0.0))]
    kinds = [e[0] for e in pl.pop_events()]
    assert kinds == ["stop", "optional_stop", "end"]
    pl2 = Planner(flat, blocks, (0, 0, 0))
    pl2.set_optional_stop(False)
    seen = set()
    while pl2.tick():
        seen.add(pl2.state)
        if pl2.state is PlannerState.STOPPED:
            pl2.resume()
    assert [e[0] for e in pl2.pop_events()] == ["stop", "end"]


def test_dwell_and_events(flat):
    blocks = program(Block(Kind.SPINDLE, 1, p=1200, direction=-1), Block(Kind.COOLANT, 2, p=1),
                     line(3, (0.1, 0, 0), 20), Block(Kind.DWELL, 4, p=0.5), Block(Kind.TOOL_CHANGE, 5, p=3),
                     Block(Kind.END, 6), line(7, (9, 9, 9), 20))
    pl = Planner(flat, blocks, (0, 0, 0))
    recs = run(pl)
    ev = pl.pop_events()
    assert ev == [("spindle", 1, -1200.0), ("coolant", 2, 1.0), ("dwell", 4, 0.5), ("tool", 5, 3.0),
                  ("end", 6, 0.0)]
    dwell = [r for r in recs if r[3] == 4]
    tool = [r for r in recs if r[3] == 5]
    # 0.5 s at 150 Hz: the dwell's last sample is the one the M6 stop takes over, as after an M0
    assert len(dwell) + len(tool) == 75 and all(r[1] == (0.1, 0.0, 0.0) for r in dwell + tool)
    assert [r[5] for r in tool] == [PlannerState.STOPPED]                       # M6 pauses like M0
    assert recs[-1][1] == (0.1, 0.0, 0.0)                                        # M2 ends it


def test_rapid_rate_by_dialect(flat):
    ngc = replace(flat, rapid_feed=60.0, max_feed=100.0)
    blocks = program(rapid(1, (3, 0, 0), feed=12.0))
    top = max(r[6] for r in run(Planner(ngc, blocks, (0, 0, 0), dialect="ngc")))
    assert top == pytest.approx(60.0)
    top = max(r[6] for r in run(Planner(ngc, blocks, (0, 0, 0), dialect="rs274d")))
    assert top == pytest.approx(12.0)                     # rs274d: G0 at the programmed F
    pl = Planner(ngc, blocks, (0, 0, 0), dialect="ngc")
    pl.set_rapid_override(0.5)
    assert max(r[6] for r in run(pl)) == pytest.approx(30.0)


def test_outputs_before_start_and_velocity(flat):
    pl = Planner(flat, program(line(7, (1.5, 0.25, 0), 24)), (0.5, 0.25, 0))
    assert pl.line == 0 and pl.state is PlannerState.RUNNING
    assert list(pl.ref) == [0.5, 0.25, 0.0]
    ticks(pl, 120)
    assert pl.line == 7 and pl.block_index == 0
    assert pl.vel[0] == pytest.approx(0.4) and pl.vel[1] == 0.0          # 24 in/min = 0.4 in/s
    assert pl.feed_per_min == pytest.approx(24.0)
    assert pl.distance_to_go == pytest.approx(1.5 - pl.path_ref[0])
    assert math.isclose(pl.acc[0], 0.0, abs_tol=1e-9)

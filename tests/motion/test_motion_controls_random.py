"""Random operator actions during random programs: never off the path, never over the limits."""

import math
from dataclasses import replace

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from console.gcode.canon import Kind
from console.motion import Planner, PlannerState
from console.motion.path import distance_to_path
from test_motion_invariants import programs

ACTIONS = st.lists(st.tuples(st.integers(0, 600),
                             st.sampled_from(["hold", "resume", "ovr", "ovr", "step", "single"]),
                             st.floats(0.0, 1.5)), max_size=8)


def drive(profile, blocks, actions, abort_at=None):
    pl = Planner(profile, blocks, (0.0, 0.0, 0.0))
    acl, dcl = pl.params.acl_blu, pl.params.dcl_blu
    sched = sorted(actions)
    starts, pos = [], (0.0, 0.0, 0.0)
    for b in blocks:
        starts.append(pos)
        # an arc back to its start is a full circle (ArcPath), however close the two points are
        if int(b["kind"]) == Kind.ARC or math.dist(pos, tuple(b["end"])) >= 1e-9 * profile.blu:
            pos = tuple(float(v) for v in b["end"])
    prev_v, prev_idx, ovr, t = 0.0, None, 1.0, 0
    while t < 200_000:
        while sched and sched[0][0] <= t:
            _, what, f = sched.pop(0)
            if what == "hold":
                pl.hold()
            elif what == "resume":
                pl.resume()
            elif what == "ovr":
                pl.set_feed_override(f)
            elif what == "step":
                pl.step()
            else:
                pl.set_single_block(f > 0.75)
        if abort_at is not None and t == abort_at:
            pl.abort()
        if not pl.tick():
            break
        t += 1
        if not sched:                   # the operator is done: full feed, cycle start
            pl.set_feed_override(1.0)
            if pl.state in (PlannerState.STEP_WAIT, PlannerState.STOPPED, PlannerState.HELD):
                pl.resume()
        idx = pl.block_index
        if idx < 0:
            continue
        d = distance_to_path(pl.path_ref, blocks[idx], starts[idx])
        assert d <= 1e-9 * profile.blu + 1e-12 * max(1.0, max(abs(c) for c in pl.path_ref))
        v = pl.speed_blu
        if idx == prev_idx:
            assert v - prev_v <= acl * (1 + 1e-9) and prev_v - v <= dcl * (1 + 1e-9)
        prev_v, prev_idx = v, idx
    assert pl.state is PlannerState.DONE
    return pl, pos


SETTINGS = settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(st.data(), ACTIONS)
def test_random_actions_keep_to_the_path(lc30a, data, actions):
    blocks = data.draw(programs(0.4, 24.0))
    pl, final = drive(lc30a, blocks, actions)
    assert tuple(pl.path_ref) == final          # whatever happened on the way, it ends on the end


@SETTINGS
@given(st.data(), ACTIONS, st.integers(0, 400))
def test_random_abort_stops_on_the_path(mm, data, actions, when):
    drive(replace(mm, backlash_mode="takeup"), data.draw(programs(10.0, 5000.0)), actions, abort_at=when)

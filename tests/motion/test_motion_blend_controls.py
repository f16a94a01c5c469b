"""Operator controls on the blended path (G64): hold, abort, single block, M0, overrides; G61.1 unchanged."""

from __future__ import annotations

import math

import numpy as np

from blend_helpers import (axis_acceleration, limited_profile, limits_of, mode_block, path_deviation,
                           record)
from console.gcode.canon import Block, Kind, blocks_to_array
from console.motion import Planner, PlannerState
from console.profile import load_profile

START = (100.0, 80.0, -20.0)
TOL = 0.02


def polygon(n=36, r=20.0, feed=2000.0, extra=()):
    """A closed n-gon around START + (−r, 0), in G64 P TOL."""
    cx, cy = START[0] - r, START[1]
    blocks = [mode_block(1, 64.0, p=TOL)]
    for k in range(1, n + 1):
        a = 2 * math.pi * k / n
        blocks.append(Block(Kind.LINE, k + 1, end=(cx + r * math.cos(a), cy + r * math.sin(a), START[2]),
                            feed=feed))
    blocks.extend(extra)
    blocks.append(Block(Kind.END, n + 10, end=START))
    return blocks_to_array(blocks)


def test_g64_polygon_holds_its_feed_and_stays_within_p():
    prof = limited_profile()
    blocks = polygon()
    planner = Planner(prof, blocks, START)
    speeds = []
    path, _, idx = record(planner, on_sample=lambda k, p: speeds.append(p.feed_per_min))
    assert path_deviation(blocks, START, idx, path) <= TOL
    assert abs(np.median(speeds) - 2000.0) < 1e-9         # G61.1 would stop at each of the 36 corners
    assert np.all(axis_acceleration(path, prof.sample_hz, START) <= limits_of(prof)[1] * (1 + 1e-6))


def test_hold_mid_run_decelerates_on_the_blended_path_and_resume_ends_exactly():
    prof = limited_profile()
    blocks = polygon()
    planner = Planner(prof, blocks, START)
    states = []

    def hold_once(k, p):
        if k == 900:
            p.hold()
        if p.state is PlannerState.HELD:
            states.append(k)
            if len(states) == 50:
                p.resume()
    path, _, idx = record(planner, on_sample=hold_once)
    assert len(states) == 50                    # it stood still, held, on the path
    held = path[states[0] - 1]
    assert np.all(path[states[0]:states[0] + 49] == held)
    assert path_deviation(blocks, START, idx, path) <= TOL
    assert np.all(axis_acceleration(path, prof.sample_hz, START) <= limits_of(prof)[1] * (1 + 1e-6))
    assert tuple(path[-1]) == tuple(blocks[-2]["end"])


def test_abort_stops_within_p_and_ends():
    prof = limited_profile()
    blocks = polygon()
    planner = Planner(prof, blocks, START)
    path, _, idx = record(planner, on_sample=lambda k, p: p.abort() if k == 700 else None)
    assert planner.state is PlannerState.DONE
    assert ("end", planner.line, -1.0) in planner.pop_events()
    assert len(path) < 1000
    assert path_deviation(blocks, START, idx, path) <= TOL
    assert np.all(axis_acceleration(path, prof.sample_hz, START) <= limits_of(prof)[1] * (1 + 1e-6))


def test_single_block_stops_at_every_block_end_point():
    prof = limited_profile()
    blocks = polygon(n=6)
    planner = Planner(prof, blocks, START)
    planner.set_single_block(True)
    stops = []
    for _ in range(200_000):
        if not planner.tick():
            break
        if planner.state is PlannerState.STEP_WAIT:
            stops.append((planner.block_index, planner.path_ref_tuple))
            planner.step()
    assert stops == [(i, tuple(blocks[i]["end"])) for i in range(1, 6)]


def test_m0_inside_a_g64_program_stops_at_rest_on_its_block_end():
    prof = limited_profile()
    base = list(polygon(n=8))
    m0 = np.array([(int(Kind.STOP), 17, 0, 0, 5) + tuple(base[0])[5:]], dtype=base[0].dtype)[0]
    blocks = np.concatenate([np.array(base[:5]), np.array([m0]), np.array(base[5:])])
    planner = Planner(prof, blocks, START)
    seen = []
    for _ in range(200_000):
        if not planner.tick():
            break
        if planner.state is PlannerState.STOPPED:
            seen.append(planner.path_ref_tuple)
            planner.resume()
    assert seen == [tuple(blocks[4]["end"])]


def test_override_changes_keep_every_axis_inside_its_limits():
    prof = limited_profile()
    blocks = polygon(feed=2500.0)
    planner = Planner(prof, blocks, START)
    feeds = []

    def overrides(k, p):
        if k == 300:
            p.set_feed_override(1.5)
        if k == 800:
            p.set_feed_override(0.2)
        if k == 1500:
            p.set_feed_override(1.0)
        feeds.append(p.feed_per_min)
    path, _, idx = record(planner, on_sample=overrides)
    assert max(feeds) > 2500.0 and min(feeds[900:1500]) < 600.0
    assert path_deviation(blocks, START, idx, path) <= TOL
    assert np.all(axis_acceleration(path, prof.sample_hz, START) <= limits_of(prof)[1] * (1 + 1e-6))
    assert tuple(path[-1]) == tuple(blocks[-2]["end"])


def test_g61_1_block_runs_exactly_as_the_seed_profile():
    """A program in G61.1 on a G64 profile gives the samples of the G61.1 profile, one by one."""
    blocks = polygon(n=5)
    g611 = blocks.copy()
    g611[0]["p"] = 61.1
    seed = limited_profile(mode="G61.1")
    blended = limited_profile(mode="G64")
    a = record(Planner(seed, blocks[1:], START))[1]
    b = record(Planner(blended, g611, START))[1]
    assert np.array_equal(a, b)


def test_seed_1_inch_at_24_ipm_is_still_60_315_62_samples():
    prof = load_profile("lc30a")
    assert prof.path_mode == "G61.1"
    blocks = blocks_to_array([Block(Kind.LINE, 1, end=(1.0, 0.0, 0.0), feed=24.0)])
    planner = Planner(prof, blocks, (0.0, 0.0, 0.0))
    path = record(planner)[0]
    assert len(path) == 60 + 315 + 62


def test_single_block_pressed_mid_run_stops_at_the_end_of_the_block_it_can_stop_at():
    """Not at the end of what the look-ahead had queued (~11 blocks on): the current block, or the next."""
    prof = limited_profile()
    blocks = polygon()                            # 36 sides of 3.5 mm at 2000 mm/min, one run
    planner = Planner(prof, blocks, START)
    path, idx, stops, pressed = [], [], [], None
    for k in range(200_000):
        if k == 900:
            pressed = planner.block_index
            planner.set_single_block(True)
        if not planner.tick():
            break
        path.append(planner.path_ref_tuple), idx.append(planner.block_index)
        if planner.state is PlannerState.STEP_WAIT:
            stops.append((planner.block_index, planner.path_ref_tuple))
            planner.set_single_block(False)
            planner.step()
    path, idx = np.array(path), np.array(idx)
    assert stops and stops[0][0] in (pressed, pressed + 1), (pressed, stops)
    assert stops[0][1] == tuple(blocks[stops[0][0]]["end"])       # exactly on its end point
    assert len(stops) == 1
    assert path_deviation(blocks, START, idx, path) <= TOL
    assert np.all(axis_acceleration(path, prof.sample_hz, START) <= limits_of(prof)[1] * (1 + 1e-6))
    assert tuple(path[-1]) == tuple(blocks[-2]["end"])                # and the program still ends

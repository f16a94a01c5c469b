"""Backlash (seed §3.4.3): takeup moves with the Fig. 3.8 look-ahead, and the ramped offset mode."""

from dataclasses import replace
from pathlib import Path

import pytest

from motion_helpers import arc, line, program, rapid, run
from console.motion import Planner
from console.motion.backlash import ramp_samples
from console.motion.estimate import count_samples

FIG3_8 = Path(__file__).resolve().parents[1] / "data" / "fig3_8.nc"


def fig3_8_blocks(profile):
    """The part program of Fig. 3.8 (decoded when the file and the decoder are there)."""
    try:
        from console.gcode import decode_text
        prog = decode_text(FIG3_8.read_text(), profile)
        assert not prog.errors
        return prog.blocks
    except (ImportError, OSError):
        return program(rapid(1, (0, 0, 0.5), 20), rapid(2, (1, 2, 0.5), 20), rapid(3, (1, 2, 0), 20),
                       line(4, (1, 2, -0.05), 5), line(5, (2, 1, -0.05), 5))


def offsets(rec):
    ref, path = rec[0], rec[1]
    return tuple(round(r - p, 12) for r, p in zip(ref, path))


def test_fig3_8_takes_up_y_before_the_z_plunge(lc30a):
    assert lc30a.backlash_mode == "takeup"
    blocks = fig3_8_blocks(lc30a)
    pl = Planner(lc30a, blocks, (0, 0, 0))
    recs = run(pl)
    takeups = {}
    for r in recs:
        if r[7]:
            takeups.setdefault(r[3], []).append(r)
    assert sorted(takeups) == [2, 4]
    # Z reverses in N03 (up in N01, down now); it stands still in N02, so the look-ahead
    # takes its 0.0010 in up one move early, at the top, before the traverse
    z = takeups[2]
    assert offsets(z[-1]) == (0.0, 0.0, -0.001) and all(r[1] == (0.0, 0.0, 0.5) for r in z)
    # N04 is the plunge; Y reverses only in N05, but it is taken up *before* N04, at Z = 0
    y = takeups[4]
    assert all(r[1] == (1.0, 2.0, 0.0) for r in y)
    assert offsets(y[0])[1] > -0.036 and offsets(y[-1]) == (0.0, -0.036, -0.001)
    assert len(y) > 10                                   # a real move at the takeup feed
    # no takeup between N04 and N05, and the X axis (still moving +) is never taken up
    plunge = [r for r in recs if r[3] == 4 and not r[7]]
    assert plunge[0][1] == (1.0, 2.0, 0.0) and all(offsets(r)[1] == -0.036 for r in plunge)
    assert all(offsets(r)[0] == 0.0 for r in recs)
    assert recs[-1][1] == (2.0, 1.0, -0.05)
    assert recs[-1][0] == pytest.approx((2.0, 1.0 - 0.036, -0.05 - 0.001), abs=1e-15)
    assert count_samples(lc30a, blocks) == len(recs)


def test_takeup_speed_is_the_profiles_takeup_feed(lc30a):
    pl = Planner(lc30a, program(line(1, (1, 0, 0), 24), line(2, (0, 0, 0), 24)), (0, 0, 0))
    recs = run(pl)
    tk = [r for r in recs if r[7]]
    assert tk and max(r[6] for r in tk) <= lc30a.backlash_takeup_feed + 1e-9
    assert offsets(recs[-1]) == (-0.041, 0.0, 0.0)


def test_full_circle_takes_up_at_each_quadrant_in_takeup_mode(lc30a):
    # CW circle of r = 0.25 from (0,0): X reverses at the left/right, Y at top/bottom
    blocks = program(arc(1, (0, 0, 0), (0.25, 0, 0), 18, direction=-1))
    pl = Planner(lc30a, blocks, (0, 0, 0))
    recs = run(pl)
    groups, cur = [], None
    for r in recs:
        if r[7] and cur is None:
            cur = r
            groups.append(r[1])
        elif not r[7]:
            cur = None
    # CW from the left point: up (+Y, +X: nothing to take up), Y turns - at the top,
    # X turns - at the right, Y turns + at the bottom
    assert len(groups) == 3
    assert groups[0] == pytest.approx((0.25, 0.25, 0.0), abs=1e-12)
    assert groups[1] == pytest.approx((0.5, 0.0, 0.0), abs=1e-12)
    assert groups[2] == pytest.approx((0.25, -0.25, 0.0), abs=1e-12)
    assert offsets(recs[-1]) == (-0.041, 0.0, 0.0)
    assert recs[-1][1] == (0.0, 0.0, 0.0)
    assert count_samples(lc30a, blocks) == len(recs)


def test_offset_mode_ramps_the_backlash_on_reversal(lc30a):
    prof = replace(lc30a, backlash_mode="offset")
    blocks = fig3_8_blocks(prof)
    pl = Planner(prof, blocks, (0, 0, 0))
    recs = run(pl)
    assert not any(r[7] for r in recs)                   # no takeup moves in this mode
    n_y = ramp_samples(0.036, prof.backlash_takeup_feed / 60, prof.accel, prof.sample_hz)
    ys = [offsets(r)[1] for r in recs]
    first = next(i for i, v in enumerate(ys) if v != 0.0)
    assert recs[first][3] == 5                           # Y reverses in N05, while it moves
    assert ys[first + n_y - 1] == -0.036 and ys[first + n_y - 2] > -0.036
    assert all(b <= a + 1e-15 for a, b in zip(ys, ys[1:]))           # monotonic ramp
    assert offsets(recs[-1]) == (0.0, -0.036, -0.001)
    # the ramp respects the takeup speed and the acceleration limit
    per_s = [(b - a) * prof.sample_hz for a, b in zip(ys, ys[1:])]
    assert max(abs(v) for v in per_s) <= prof.backlash_takeup_feed / 60 * (1 + 1e-9)
    acc = [(b - a) * prof.sample_hz for a, b in zip(per_s, per_s[1:])]
    assert max(abs(a) for a in acc) <= prof.accel * 1.01
    assert count_samples(prof, blocks) == len(recs) == pl.samples


def test_offset_ramp_still_finishing_after_the_last_move_is_counted(mm):
    assert mm.backlash_mode == "offset"
    # a last move that reverses X and is shorter than the ramp
    blocks = program(line(1, (5, 0, 0), 3000), line(2, (4.999, 0, 0), 3000))
    pl = Planner(mm, blocks, (0, 0, 0))
    recs = run(pl)
    assert recs[-1][1] == (4.999, 0.0, 0.0) and offsets(recs[-1])[0] == -0.01
    still = [r for r in recs if r[1] == (4.999, 0.0, 0.0)]
    assert len(still) > 1                               # the ramp finished after the path did
    assert count_samples(mm, blocks) == len(recs)


def test_none_mode_never_offsets(lc30a):
    prof = replace(lc30a, backlash_mode="none")
    recs = run(Planner(prof, fig3_8_blocks(prof), (0, 0, 0)))
    assert all(r[0] == r[1] for r in recs)

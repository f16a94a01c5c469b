"""estimate_time_s: the vectorised count equals the scalar op stream and the planner's samples."""

import math
import random
from dataclasses import replace

import pytest

from motion_helpers import arc, line, program, rapid, run
from console.gcode.canon import Block, Kind, Plane
from console.motion import Planner, estimate_time_s
from console.motion.estimate import count_samples
from console.motion.path import PLANE_AXES


def random_program(rnd, scale, feed, n=12):
    pos, out = [0.0, 0.0, 0.0], []
    for i in range(1, n + 1):
        r = rnd.random()
        if r < 0.1:
            out.append(Block(Kind.DWELL, i, p=rnd.choice([0.0, 0.01, 0.2])))
            continue
        if r < 0.15:
            out.append(Block(rnd.choice([Kind.SPINDLE, Kind.COOLANT, Kind.STOP, Kind.OPTIONAL_STOP]), i, p=1))
            continue
        if r < 0.45:
            plane = rnd.choice(list(Plane))
            a, b, nrm = PLANE_AXES[int(plane)]
            rad = rnd.uniform(0.05, 1) * scale
            phi = rnd.uniform(-math.pi, math.pi)
            c = list(pos)
            c[a] += rad * math.cos(phi)
            c[b] += rad * math.sin(phi)
            th = rnd.uniform(-math.pi, math.pi)
            e = list(pos)
            e[a], e[b] = c[a] + rad * math.cos(th), c[b] + rad * math.sin(th)
            e[nrm] += rnd.choice([0.0, rnd.uniform(-scale, scale)])
            out.append(arc(i, e, c, feed * rnd.uniform(0.1, 1.2), rnd.choice([-1, 1]), plane, rnd.choice([1, 2])))
        else:
            e = [pos[k] + rnd.choice([0.0, rnd.uniform(-scale, scale)]) for k in range(3)]
            f = feed * rnd.uniform(0.1, 1.2)
            out.append(line(i, e, f) if r < 0.8 else rapid(i, e, rnd.choice([0.0, f])))
        pos = list(out[-1].end)
    if rnd.random() < 0.3:
        out.insert(rnd.randrange(len(out)), Block(Kind.END, 99))
    return program(*out)


@pytest.mark.parametrize("mode", ["takeup", "offset", "none"])
@pytest.mark.parametrize("name", ["lc30a", "bench-mill-mm"])
def test_fast_equals_scalar_equals_planner(name, mode, lc30a, mm):
    prof = replace(lc30a if name == "lc30a" else mm, backlash_mode=mode)
    scale = 0.4 if name == "lc30a" else 10.0
    rnd = random.Random(hash((name, mode)) & 0xFFFF)
    for _ in range(6):
        blocks = random_program(rnd, scale, prof.max_feed)
        pl = Planner(prof, blocks, (0, 0, 0))
        run(pl)
        fast = count_samples(prof, blocks)
        assert fast == count_samples(prof, blocks, fast=False) == pl.samples
        assert estimate_time_s(prof, blocks) == pl.samples * prof.period_s


def test_empty_program_and_only_events(lc30a):
    assert estimate_time_s(lc30a, program(Block(Kind.SPINDLE, 1, p=100))) == 0.0
    assert estimate_time_s(lc30a, program(Block(Kind.DWELL, 1, p=1.0))) == pytest.approx(1.0)


def test_seed_one_inch_at_24_ipm(lc30a):
    prof = replace(lc30a, backlash_mode="none")
    blocks = program(line(1, (1, 0, 0), 24))
    assert estimate_time_s(prof, blocks) == pytest.approx(437 / 150)
    recs = run(Planner(prof, blocks, (0, 0, 0)))
    assert len(recs) == 437                            # PT1 + PT2 + PT3MOD = 60 + 315 + 62
    acl = 1.0 / 150 ** 2 / 1e-4
    assert [r[2] for r in recs[:3]] == pytest.approx([0.0, acl, 2 * acl])       # staircase under the ramp
    assert max(r[6] for r in recs) == pytest.approx(24.0)
    assert recs[59][6] == pytest.approx(24.0 * 59 / 60) and recs[60][6] == pytest.approx(24.0)
    assert recs[-1][1] == (1.0, 0.0, 0.0)


def test_fig3_10_logo_estimate_matches_the_planner(lc30a):
    from pathlib import Path

    from console.gcode import decode_text
    prog = decode_text((Path(__file__).resolve().parents[1] / "data" / "fig3_10_logo.nc").read_text(), lc30a)
    assert not prog.errors
    pl = Planner(lc30a, prog.blocks, (0, 0, 0), dialect=prog.dialect)
    run(pl)
    assert count_samples(lc30a, prog.blocks, (0, 0, 0), prog.dialect) == pl.samples


def test_a_list_of_blocks_works_like_the_array(lc30a):
    blocks = [line(1, (0.2, 0.1, 0), 12), arc(2, (0.4, 0.1, 0), (0.3, 0.1, 0), 12)]
    pl = Planner(lc30a, blocks, (0, 0, 0))
    run(pl)
    assert pl.samples == count_samples(lc30a, blocks) == count_samples(lc30a, program(*blocks)) > 0


@pytest.mark.parametrize("mode", ["takeup", "offset", "none"])
@pytest.mark.parametrize("name", ["lc30a", "bench-mill-mm"])
def test_blended_estimate_equals_the_planners_samples(name, mode, lc30a, mm):
    """G64 (issue 13): the estimate counts what the planner produces, in every backlash mode."""
    prof = replace(lc30a if name == "lc30a" else mm, backlash_mode=mode, path_mode="G64",
                   path_tolerance=0.001 if name == "lc30a" else 0.02)
    scale = 0.4 if name == "lc30a" else 10.0
    rnd = random.Random(hash((name, mode, "g64")) & 0xFFFF)
    for _ in range(3):
        blocks = random_program(rnd, scale, prof.max_feed)
        pl = Planner(prof, blocks, (0, 0, 0))
        run(pl)
        assert count_samples(prof, blocks) == pl.samples

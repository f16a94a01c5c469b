"""Random programs: on the path, speed and accel within limits, exact block ends, estimate == samples."""

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from motion_helpers import arc, line, program, rapid, run
from console.gcode.canon import Plane
from console.motion import Planner, estimate_time_s
from console.motion.estimate import count_samples
from console.motion.path import PLANE_AXES, distance_to_path


@st.composite
def programs(draw, scale, max_feed):
    """A few rapids, lines and (helical) arcs in any plane, from the origin."""
    pos = [0.0, 0.0, 0.0]
    blocks = []
    for n in range(1, draw(st.integers(1, 6)) + 1):
        kind = draw(st.sampled_from(["line", "line", "rapid", "arc"]))
        feed = draw(st.floats(0.05 * max_feed, 1.2 * max_feed))
        if kind != "arc":
            end = [pos[i] + draw(st.floats(-scale, scale)) * draw(st.sampled_from([0, 1, 1])) for i in range(3)]
            blocks.append(line(n, end, feed) if kind == "line" else rapid(n, end, draw(st.sampled_from([0.0, feed]))))
        else:
            plane = draw(st.sampled_from(list(Plane)))
            a, b, nrm = PLANE_AXES[int(plane)]
            r = draw(st.floats(0.02 * scale, scale))
            phi = draw(st.floats(-math.pi, math.pi))
            centre = list(pos)
            centre[a] += r * math.cos(phi)
            centre[b] += r * math.sin(phi)
            th_end = draw(st.floats(-math.pi, math.pi))
            end = list(pos)
            end[a] = centre[a] + r * math.cos(th_end)
            end[b] = centre[b] + r * math.sin(th_end)
            end[nrm] = pos[nrm] + draw(st.sampled_from([0.0, 0.0, draw(st.floats(-scale, scale))]))
            blocks.append(arc(n, end, centre, feed, draw(st.sampled_from([-1, 1])), plane,
                              draw(st.sampled_from([1, 1, 1, 2]))))
        pos = list(blocks[-1].end)
    return program(*blocks)


def check_program(profile, blocks, dialect=None):
    pl = Planner(profile, blocks, (0.0, 0.0, 0.0), dialect=dialect)
    recs = run(pl)
    if not recs:        # nothing moves: a program of zero-length moves
        assert count_samples(profile, blocks) == 0
        return pl, recs
    blu = profile.blu
    acl, dcl = pl.params.acl_blu, pl.params.dcl_blu
    starts, pos = [], (0.0, 0.0, 0.0)
    for b in blocks:            # a block shorter than 1e-9 BLU is no move: the next starts here
        starts.append(pos)
        if math.dist(pos, tuple(b["end"])) >= 1e-9 * profile.blu:
            pos = tuple(float(v) for v in b["end"])
    prev_v, prev_idx, prev_path = 0.0, -1, None
    for ref, path, v, ln, idx, state, feed, takeup in recs:
        b = blocks[idx]
        d = distance_to_path(path, b, starts[idx])
        assert d <= 1e-9 * blu + 1e-12 * max(1.0, max(abs(c) for c in path)), (idx, d)
        rate = pl.params.rate_blu(pl.params.feed_for(int(b["kind"]), float(b["feed"]),
                                                      _geom(pl, b, starts[idx])))
        if takeup:
            assert (prev_path is None or path == prev_path) and v <= pl.params.rate_blu(profile.backlash_takeup_feed) * (1 + 1e-12)
        else:
            assert v <= rate * (1 + 1e-12)
        if idx == prev_idx:
            dv = v - prev_v
            assert dv <= acl * (1 + 1e-9) and -dv <= dcl * (1 + 1e-9)
        elif prev_idx >= 0:
            # the previous block ended exactly on its end point, at rest
            assert prev_path == tuple(float(c) for c in blocks[prev_idx]["end"])
            assert v == 0.0 or v <= acl * (1 + 1e-9)
        prev_v, prev_idx, prev_path = v, idx, path
        assert ln == int(b["line"])
    assert recs[-1][1] == tuple(float(c) for c in blocks[recs[-1][4]]["end"])
    n = count_samples(profile, blocks, (0, 0, 0), dialect)
    assert n == pl.samples == len(recs)
    assert estimate_time_s(profile, blocks, (0, 0, 0), dialect) == n * profile.period_s
    return pl, recs


def _geom(pl, b, start):
    from console.motion.path import path_of
    return path_of(int(b["kind"]), start, tuple(float(v) for v in b["end"]), b["center"],
                   int(b["plane"]), int(b["direction"]), int(b["turns"]))


SETTINGS = settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(st.data())
def test_random_programs_lc30a(lc30a, data):
    check_program(lc30a, data.draw(programs(0.6, 24.0)))


@SETTINGS
@given(st.data())
def test_random_programs_bench_mill(mm, data):
    check_program(mm, data.draw(programs(15.0, 5000.0)))


@SETTINGS
@given(st.data())
def test_random_programs_rs274d_rapids(lc30a, data):
    check_program(lc30a, data.draw(programs(0.5, 24.0)), dialect="rs274d")


def test_full_circle_and_multi_turn(lc30a):
    blocks = program(arc(1, (0, 0, 0), (0.3, 0, 0), 24, -1), arc(2, (0, 0, 0.1), (0.3, 0, 0), 24, 1, turns=3))
    pl, recs = check_program(lc30a, blocks)
    first = [r for r in recs if r[4] == 0 and not r[7]]
    assert max(r[1][0] for r in first) == pytest.approx(0.6, abs=1e-6)      # a whole circle
    # three turns of a helix: three circumferences at the feed, and Z rises all the way
    helix = [r for r in recs if r[4] == 1 and not r[7]]
    travel = math.hypot(3 * 2 * math.pi * 0.3, 0.1)
    assert len(helix) >= travel / (24 / 60 / 150)
    assert helix[-1][1] == (0.0, 0.0, 0.1)

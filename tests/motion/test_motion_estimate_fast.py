"""The vectorised sample count (estimate_fast.fast_count) equals the scalar op stream, block for block.

Programs: the seed's two figures, the decoder benchmark's CAM-like file and a generated mix of
lines, rapids, zero-length moves, arcs in every plane (quadrant starts and ends, full circles,
helices, several turns), dwells and events, on both shipped profiles in every backlash mode.
"""

from __future__ import annotations

import importlib.util
import math
import random
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from motion_helpers import arc, line, program, rapid
from console.gcode import decode_text
from console.gcode.canon import Block, Kind, Plane
from console.motion.estimate import _scalar_count, count_samples
from console.motion.estimate_fast import fast_count
from console.motion.path import PLANE_AXES
from console.motion.stream import MotionParams

ROOT = Path(__file__).resolve().parents[2]
MODES = ["takeup", "offset", "none"]


def _bench_generate():
    spec = importlib.util.spec_from_file_location("bench_gcode_gen", ROOT / "bench" / "bench_gcode.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.generate


def mixed_program(seed: int, scale: float, feed: float, n: int = 400):
    """Every block kind the fast count handles, with the arc angles where its cuts are decided."""
    rnd = random.Random(seed)
    pos, out = [0.0, 0.0, 0.0], []
    for i in range(1, n + 1):
        r = rnd.random()
        if r < 0.04:
            out.append(Block(Kind.DWELL, i, p=rnd.choice([0.0, 0.013, 0.5])))
            continue
        if r < 0.07:
            out.append(Block(rnd.choice([Kind.SPINDLE, Kind.COOLANT, Kind.STOP, Kind.OPTIONAL_STOP]), i, p=1))
            continue
        f = feed * rnd.uniform(0.05, 1.3)
        if r < 0.5:
            plane = rnd.choice(list(Plane))
            a, b, nrm = PLANE_AXES[int(plane)]
            rad = rnd.uniform(0.02, 1.0) * scale
            quarter = [k * math.pi / 2 for k in range(-4, 5)]
            phi = rnd.choice(quarter) if rnd.random() < 0.3 else rnd.uniform(-math.pi, math.pi)
            if rnd.random() < 0.1:        # just short of a quadrant point: a first cut within u < 1e-3
                phi = rnd.choice(quarter) + rnd.choice([-1, 1]) * 10 ** rnd.uniform(-7, -4)
            c = list(pos)
            c[a] -= rad * math.cos(phi)
            c[b] -= rad * math.sin(phi)
            th = rnd.choice(quarter + [phi]) if rnd.random() < 0.3 else rnd.uniform(-math.pi, math.pi)
            e = list(pos)
            e[a], e[b] = c[a] + rad * math.cos(th), c[b] + rad * math.sin(th)
            e[nrm] += rnd.choice([0.0, 0.0, rnd.uniform(-scale, scale)])
            out.append(arc(i, e, c, f, rnd.choice([-1, 1]), plane, rnd.choice([1, 1, 1, 2, 3])))
        else:
            k = rnd.random()
            e = list(pos) if k < 0.05 else [pos[j] + rnd.choice([0.0, rnd.uniform(-scale, scale)]) for j in range(3)]
            out.append(line(i, e, f) if r < 0.85 else rapid(i, e, rnd.choice([0.0, f])))
        pos = list(out[-1].end)
    return program(*out)


def _programs(prof):
    data = ROOT / "tests" / "data"
    for name in ("fig3_10_logo.nc", "fig3_8.nc"):
        prog = decode_text((data / name).read_text(), prof)
        assert not prog.errors
        yield name, prog.blocks, prog.dialect
    prog = decode_text(_bench_generate()(800, seed=7), prof, "ngc")
    assert not prog.errors
    yield "bench generator", prog.blocks, "ngc"
    scale = 0.4 if prof.units == "inch" else 10.0
    for seed in range(3):
        yield f"mixed {seed}", mixed_program(seed, scale, prof.max_feed), "ngc"


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("name", ["lc30a", "bench-mill-mm"])
def test_fast_count_equals_the_scalar_walk(name, mode, lc30a, mm):
    prof = replace(lc30a if name == "lc30a" else mm, backlash_mode=mode)
    for label, blocks, dialect in _programs(prof):
        p = MotionParams(prof, dialect)
        got = fast_count(p, blocks, (0.0, 0.0, 0.0))
        assert got is not None, label                  # the fast path itself is what is checked
        total, info = got
        ref_total, ref_info = _scalar_count(p, blocks, (0.0, 0.0, 0.0))
        assert total == ref_total, label
        checked = 4 if mode == "offset" else 3            # end directions: only the offset tail reads them
        for mine, ref, what in list(zip(info, ref_info, ("blocks", "starts", "samples after", "end dirs")))[:checked]:
            assert np.array_equal(mine, ref), f"{label}: {what}"
        assert count_samples(prof, blocks, (0, 0, 0), dialect) == count_samples(prof, blocks, (0, 0, 0), dialect,
                                                                               fast=False)


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("chunk", [1, 7, 50, 1000])
def test_a_program_fed_in_chunks_counts_as_the_whole(mode, chunk, lc30a, monkeypatch):
    """StreamEstimate (verify's streaming path) over chunks of blocks equals count_samples on the whole."""
    from console.motion import estimate_stream
    from console.motion.estimate_stream import StreamEstimate
    monkeypatch.setattr(estimate_stream, "TAIL_BLOCKS", 40)       # the offset tail from a window, not the whole
    prof = replace(lc30a, backlash_mode=mode)
    for label, blocks, dialect in _programs(prof):
        est = StreamEstimate(prof, (0.0, 0.0, 0.0), dialect)
        for k in range(0, len(blocks), chunk):
            est.add(blocks[k:k + chunk])
        assert est.samples() == count_samples(prof, blocks, (0, 0, 0), dialect), label


def test_chunks_with_a_move_too_short_for_the_fast_count_use_the_op_stream(lc30a):
    from console.motion.estimate_stream import StreamEstimate
    blocks = mixed_program(11, 0.4, lc30a.max_feed, n=120)
    motion = blocks["kind"] <= int(Kind.ARC)
    k = int(np.flatnonzero(motion[1:] & motion[:-1] & (blocks["kind"][1:] == int(Kind.LINE)))[20]) + 1
    blocks["end"][k] = blocks["end"][k - 1] + np.array([1e-14, 0.0, 0.0])    # 1e-10 BLU: not a move, not zero
    assert fast_count(MotionParams(lc30a), blocks, (0.0, 0.0, 0.0)) is None
    est = StreamEstimate(lc30a)
    for i in range(0, len(blocks), 30):
        est.add(blocks[i:i + 30])
    assert est.samples() == count_samples(lc30a, blocks, fast=False)

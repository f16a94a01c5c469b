"""simulate's figures of the reference (issue 13): path deviation, axis velocity and acceleration."""

import dataclasses
import math

import numpy as np

from console.gcode import decode_text
from console.offline.runner import simulate
from console.profile import load_profile

START = (100.0, 80.0, -20.0)


def _polygon(mode: str, n=24, r=10.0, feed=1500.0) -> str:
    cx, cy = START[0] - r, START[1]
    pts = [f"X{cx + r * math.cos(2 * math.pi * k / n):.6f} Y{cy + r * math.sin(2 * math.pi * k / n):.6f}"
           for k in range(1, n + 1)]
    return "\n".join(["G21 G90 " + mode, f"G1 F{feed}"] + pts + ["M2"])


def _bench(**kw):
    prof = load_profile("bench-mill-mm")
    axes = {a: dataclasses.replace(ax, max_accel=400.0) for a, ax in prof.axes.items()}
    return dataclasses.replace(prof, axes=axes, **kw)


def _sim(prof, text):
    prog = decode_text(text, prof, start=START)
    assert not prog.errors
    return simulate(prof, prog.blocks, start=START, settle_s=0.05, estimate=False).to_json()


def test_g64_figures_are_within_p_and_the_axis_limits():
    prof = _bench()
    out = _sim(prof, _polygon("G64 P0.005"))
    assert 0.0005 < out["max_path_deviation"] <= 0.005       # the corners are rounded, within P
    assert max(out["max_axis_velocity"].values()) <= 1500.0 * (1 + 1e-9)
    assert set(out["max_axis_acceleration"]) == {"x", "y", "z"}
    # the offset-mode backlash ramp comes on top of the path's acceleration (docs/decisions.md)
    path_only = _sim(dataclasses.replace(prof, backlash_mode="none"), _polygon("G64 P0.005"))
    assert all(v <= 400.0 * (1 + 1e-6) for v in path_only["max_axis_acceleration"].values())


def test_g61_1_keeps_the_reference_on_the_path_and_stops_at_corners():
    prof = _bench(backlash_mode="none")
    exact = _sim(prof, _polygon("G61.1"))
    blended = _sim(prof, _polygon("G64 P0.005"))
    assert exact["max_path_deviation"] < 1e-9
    assert exact["samples"] > 1.1 * blended["samples"]          # a stop at each of the 24 corners
    assert np.isclose(exact["max_axis_velocity"]["y"], 1500.0, rtol=0.01)


def test_a_point_after_a_full_circle_is_measured_against_the_circle():
    """A blend out of a full circle reports its second half in the next block: the move before it is the
    circle (which ends where it starts), not the move before the circle."""
    from console.gcode.canon import Block, Kind, blocks_to_array
    from console.offline.reference import path_deviation
    blocks = blocks_to_array([
        Block(Kind.LINE, 1, end=(1.0, 0.0, 0.0), feed=100.0),
        Block(Kind.ARC, 2, end=(1.0, 0.0, 0.0), center=(0.0, 0.0, 0.0), direction=1, turns=1, feed=100.0),
        Block(Kind.LINE, 3, end=(1.0, 1.0, 0.0), feed=100.0),
    ])
    on_circle = np.array([[math.cos(-0.1), math.sin(-0.1), 0.0]])      # the circle's last stretch
    assert path_deviation(blocks, (0.0, 0.0, 0.0), np.array([2]), on_circle) < 1e-9

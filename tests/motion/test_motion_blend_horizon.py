"""A corner is blended however long the line before it: the queue knows the corner before its blend starts."""

from __future__ import annotations

from blend_helpers import limited_profile
from console.gcode.canon import Block, Kind, blocks_to_array
from console.motion import Planner
from console.motion.lookahead import horizon_blu

START = (1.0, 1.0, -0.5)


def test_blend_longer_than_the_horizon_is_still_cut():
    """lc30a, G64 P0.07 in: the corner arc starts ~0.24 in before the corner, farther than the horizon."""
    prof = limited_profile(name="lc30a", tol=0.07 * 25.4)   # limited_profile takes mm
    pl = Planner(prof, [], START)
    horizon_in = horizon_blu(pl.params, pl._limits) * prof.blu
    long_in = 5.0 * horizon_in + 1.0
    corner = (START[0] + long_in, START[1], START[2])
    blocks = blocks_to_array([Block(Kind.LINE, 1, end=corner, feed=20.0),
                              Block(Kind.LINE, 2, end=(corner[0], corner[1] + 1.0, corner[2]), feed=20.0)])
    pl = Planner(prof, blocks, START)
    assert 0.2 > horizon_in            # the blend distance (0.239 in) is beyond the horizon
    feeds, idx = [], []
    while pl.tick():
        feeds.append(pl.feed_per_min), idx.append(pl.block_index)
    jump_ipm = pl._limits.jump_limit((1.0, 0.0, 0.0), (0.0, 1.0, 0.0)) * pl._to_per_min
    k = idx.index(1)                   # the first sample of the second block
    # through the corner at the blend's speed, not at the sharp corner's crawl
    assert min(feeds[k - 20: k + 20]) > 4.0 * jump_ipm

"""Test helper for the simulator tests: LINE blocks through a list of moves."""

from console.gcode.canon import Block, Kind, blocks_to_array


def line_blocks(start, moves, feed_per_min):
    """LINE blocks from start through each (dx, dy, dz) in turn."""
    here = list(start)
    out = []
    for n, d in enumerate(moves, 1):
        here = [h + v for h, v in zip(here, d)]
        out.append(Block(Kind.LINE, n, end=tuple(here), feed=feed_per_min))
    return blocks_to_array(out)

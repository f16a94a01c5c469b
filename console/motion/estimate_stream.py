"""The run-time estimate of a program fed in chunks of blocks, keeping counters, not the blocks.

`verify` streams big files (console.gcode.stream_verify): each chunk of blocks is counted as
soon as it is decoded, from the position, takeup state and look-ahead the last chunk left
(estimate_fast.count_window), so the sum equals estimate_time_s on the whole program for
exact-stop programs. Held back between chunks: LOOKAHEAD_BLOCKS blocks (the takeup look-ahead),
in backlash_mode "offset" the last TAIL_BLOCKS (the offset ramps' tail is replayed from them).
A program that blends (G61/G64) is estimated chunk by chunk with the blended estimate, each chunk
from rest to rest: a little more than the whole program's (decisions.md).
"""

from __future__ import annotations

import numpy as np

from console.gcode.canon import BLOCK_DTYPE, Kind
from console.motion import ops as O
from console.motion.backlash import offset_for
from console.motion.estimate import _offset_tail, blends, estimate_time_s
from console.motion.estimate_fast import TakeupState, Window, count_window
from console.motion.stream import LOOKAHEAD_BLOCKS, MotionParams, OpStream

TAIL_BLOCKS = 4096          # offset mode: blocks kept for the tail replay (its ramps last a few hundred samples)


class StreamEstimate:
    """add(blocks) chunk by chunk, then samples() once: what count_samples gives for the whole program."""

    def __init__(self, profile, start=(0.0, 0.0, 0.0), dialect=None):
        self.profile = profile
        self.dialect = dialect
        self.p = MotionParams(profile, dialect)
        self.pos = tuple(float(v) for v in start)
        self.state = TakeupState()
        self.pending = np.zeros(0, dtype=BLOCK_DTYPE)
        self.total = 0
        self.ended = False
        self.blended = self.p.path_mode != 0
        self.path_mode = None          # the last G61/G64 block, carried into the next blended chunk
        self.last = None               # offset mode: (blocks, info, samples) of the last window

    def add(self, blocks: np.ndarray) -> None:
        if self.ended or not len(blocks):
            return
        if not self.blended and blends(self.p, blocks):
            self.blended = True
            self._commit(self.pending, len(self.pending))     # exact up to here, blended from here on
        if self.blended:
            self._blended(blocks)
            return
        window = np.concatenate((self.pending, blocks)) if len(self.pending) else blocks
        keep = TAIL_BLOCKS if self.p.offset_ramps else LOOKAHEAD_BLOCKS
        self._commit(window, max(len(window) - keep, 0))

    def samples(self) -> int:
        if not self.blended:
            self._commit(self.pending, len(self.pending))
            if self.p.offset_ramps and self.last is not None and len(self.last[1][0]):
                blocks, info, samples = self.last
                self.total += _offset_tail(self.p, blocks, info, samples)
        return self.total

    def _commit(self, window: np.ndarray, commit: int) -> None:
        if self.ended or not len(window):
            self.pending = window
            return
        got = count_window(self.p, window, self.pos, self.state, commit, with_info=self.p.offset_ramps)
        if got is None:
            got = self._scalar(window, commit)
        self.total += got.samples
        self.pos, self.state, self.ended = got.pos, got.takeup, got.ended
        self.pending = window[commit:]
        if self.p.offset_ramps:
            self.last = (window[:commit], got.info, got.samples)

    def _scalar(self, window: np.ndarray, commit: int) -> Window:
        """The planner's op stream over the committed blocks, from this state (moves shorter than 1e-9 BLU)."""
        stream = OpStream(self.p, window, self.pos)
        if stream.takeup is not None:
            stream.takeup.last_dir = list(self.state.last)
            stream.takeup.offset = [offset_for(d, b) for d, b in zip(self.state.took, self.p.backlash)]
        total, ended = 0, False
        acl, dcl = self.p.acl_blu, self.p.dcl_blu
        while stream.i < commit:
            ops = stream.next_ops()
            if ops is None:
                break
            for op in ops:
                if op.kind in (O.MOVE, O.TAKEUP):
                    trap = op.trap(acl, dcl)
                    total += 0 if trap is None else trap.samples
                elif op.kind == O.DWELL:
                    total += op.samples
                ended = ended or op.kind == O.END
        t = stream.takeup
        state = self.state if t is None else TakeupState(tuple(t.last_dir), tuple(1 if o == 0.0 else -1
                                                                                   for o in t.offset))
        empty = (np.zeros(0, dtype=np.int64),) * 4
        return Window(total, empty, state, stream.pos, ended)

    def _blended(self, blocks: np.ndarray) -> None:
        """One chunk by the blended estimate, from rest to rest, in the path mode the last chunk left."""
        kinds = blocks["kind"]
        ends = np.flatnonzero(kinds == int(Kind.END))
        if len(ends):
            blocks, self.ended = blocks[:ends[0] + 1], True
        chunk = blocks if self.path_mode is None else np.concatenate((self.path_mode, blocks))
        modes = np.flatnonzero(blocks["kind"] == int(Kind.PATH_MODE))
        if len(modes):
            self.path_mode = blocks[modes[-1]:modes[-1] + 1].copy()
        seconds = estimate_time_s(self.profile, chunk, self.pos, self.dialect)
        self.total += round(seconds / self.profile.period_s)
        moves = np.flatnonzero(blocks["kind"] <= int(Kind.ARC))
        if len(moves):
            self.pos = tuple(float(v) for v in blocks["end"][moves[-1]])

"""Vectorised fast path: runs of plain G0-G3 lines decoded with numpy, with the interpreter's results.

A line is "plain" when console.gcode.veclex reads it (only N G X Y Z I J K R F words, simple numbers)
and its G, if any, is G0, G1, G2 or G3. A run of plain lines in G90 ngc is decoded at once:
modal motion and feed are forward-filled, end points come from the last given value of each axis, arc
centres and LinuxCNC's radius checks are computed on whole arrays. Anything unusual in a run (an error,
an arc that fails its check, a zero feed) sends that run back to the full interpreter, which then
reports it exactly as it would have without the fast path.

Contract: not an entry point. `gcode.decode_file` / `decode_text` are the only
ones; they use this for the runs it covers and the interpreter (interp.py, the
reference) for everything else. Output must be identical to the interpreter's,
block for block and error for error (tests/gcode/test_gcode_fastpath.py
compares them on generated programs, the corpus and word soup); change the
interpreter first.
"""

from __future__ import annotations

import re

import numpy as np

from console.gcode.arcs import PLANE_AXES, PLANE_OFFSETS, REL_TOLERANCE, centre_r
from console.gcode.canon import BLOCK_DTYPE
from console.gcode.errors import BlockError
from console.gcode.veclex import lex_columns

CHUNK_LINES = 16384         # a failing run falls back to the interpreter one chunk at a time
MIN_RUN = 4                 # shorter runs are not worth the numpy set-up


class FastPath:
    """Decodes runs of plain lines for an Interp; run_from() returns the first line it did not decode.

    data: the program's bytes, or a console.gcode.chunks.ProgramChunks (verify's streaming
    decoder), lexed one chunk at a time as the decoder reaches it.
    """

    def __init__(self, interp, data, n_lines: int):
        self.interp = interp
        self.n_lines = n_lines
        self.source = data if not isinstance(data, (bytes, bytearray)) else None
        self.base = self.end = 0                # the lexed lines [base, end)
        self.slow_until = 0
        if self.source is None:
            self._lex(0, bytes(data), n_lines)

    def _lex(self, base: int, data: bytes, n_lines: int) -> None:
        columns = lex_columns(data, n_lines)
        self.values = columns.values
        g = self.values["G"]
        plain = columns.plain & (np.isnan(g) | (g == 0) | (g == 1) | (g == 2) | (g == 3))
        self.base, self.end = base, base + n_lines
        self.breaks = np.flatnonzero(~plain) + base      # lines the interpreter must read
        # parameters, O-words: all interpreter. Only lines the lexer did not read can hold them ('#', 'O', 'M')
        odd = columns.lines_text(data, np.flatnonzero(~columns.plain))
        if uses_language(odd):
            self.slow_until = max(self.slow_until, self.end)

    def run_from(self, i: int) -> int:
        """Decode plain lines from i on while they last; return the index of the next line to interpret."""
        st = self.interp.state
        while True:
            if i < self.slow_until or st.ended or not st.absolute or st.comp is not None or st.comp_exit is not None:
                return i                 # cutter compensation's queue and exit move are the interpreter's
            if self.source is not None and not self.base <= i < self.end:
                if i >= self.n_lines:
                    return i
                chunk = self.source.chunk_at(i)
                self._lex(chunk.base, chunk.data, chunk.n_lines)
                continue
            k = np.searchsorted(self.breaks, i)
            end = int(self.breaks[k]) if k < len(self.breaks) else self.end
            end = min(end, i + CHUNK_LINES)
            if end - i < MIN_RUN:
                return i
            if not self._decode(i, end):
                self.slow_until = end
                return i
            i = end

    def _decode(self, a: int, b: int) -> bool:
        interp, st = self.interp, self.interp.state
        sc = interp.scale(st.metric)
        n = b - a
        la, lb = a - self.base, b - self.base             # rows of the lexed chunk
        words = {letter: self.values[letter][la:lb] for letter in "XYZIJKRF"}
        present = {letter: ~np.isnan(v) for letter, v in words.items()}
        g_values = self.values["G"][la:lb]
        g = np.where(np.isnan(g_values), -1, g_values).astype(np.int64)
        first_mode = st.motion // 10 if st.motion in (0, 10, 20, 30) else -1
        mode = _ffill(g, g >= 0, first_mode)
        has_axes = present["X"] | present["Y"] | present["Z"]
        has_ijk = present["I"] | present["J"] | present["K"]
        arc_words = has_ijk | present["R"]
        is_arc_mode = (mode == 2) | (mode == 3)
        bare_arc = ((g == 2) | (g == 3)) & ~has_axes & ~arc_words      # LinuxCNC refuses it: the interpreter says why
        if np.any(has_axes & (mode < 0)) or np.any(arc_words & ~is_arc_mode) or np.any(bare_arc):
            return False
        if np.any(words["F"][present["F"]] < 0):
            return False
        feed = _ffill(words["F"] * sc, present["F"], st.feed_per_min)
        moving = np.where(is_arc_mode, has_axes | arc_words, has_axes)
        if np.any(moving & (mode > 0) & (feed <= 0.0)):
            return False
        off = st.offset()
        ends = np.empty((n, 3))
        for axis, letter in enumerate("XYZ"):
            ends[:, axis] = _ffill(words[letter] * sc + off[axis], present[letter], st.pos[axis])
        idx = np.flatnonzero(moving)
        m = len(idx)
        out = np.zeros(m, dtype=BLOCK_DTYPE)
        if m:
            end_m = ends[idx]
            start_m = np.empty_like(end_m)
            start_m[0] = st.pos
            start_m[1:] = end_m[:-1]
            mode_m = mode[idx]
            out["kind"] = np.where(mode_m >= 2, 2, mode_m)
            out["plane"] = st.plane // 10
            out["direction"] = np.where(mode_m == 2, -1, np.where(mode_m == 3, 1, 0))
            out["turns"] = (mode_m >= 2).astype(np.int32)
            out["line"] = idx + a + 1
            out["end"] = end_m
            out["feed"] = np.where(mode_m == 0, interp.rapid_feed(st), feed[idx])
            out["spindle_rpm"], out["spindle_dir"], out["coolant"] = st.speed_rpm, st.spindle_dir, st.coolant
            arcs = np.flatnonzero(mode_m >= 2)
            if len(arcs) and not self._arcs(out, arcs, idx[arcs], start_m[arcs], end_m[arcs], words, present, sc):
                return False
        interp.out.add_array(out)
        st.pos = tuple(float(v) for v in ends[-1])
        st.feed_per_min = float(feed[-1])
        if mode[-1] >= 0:
            st.motion = int(mode[-1]) * 10
        return True

    def _arcs(self, out, arcs, lines, start, end, words, present, sc) -> bool:
        interp, st = self.interp, self.interp.state
        i1, i2, n = PLANE_AXES[st.plane]
        l1, l2, ln = PLANE_OFFSETS[st.plane]
        has_r = present["R"][lines]
        has_off = present[l1][lines] | present[l2][lines]
        if np.any(present[ln][lines]) or np.any(has_r & has_off) or np.any(~has_r & ~has_off):
            return False
        s1, s2, e1, e2 = start[:, i1], start[:, i2], end[:, i1], end[:, i2]
        o1 = np.where(present[l1][lines], words[l1][lines] * sc, 0.0)
        o2 = np.where(present[l2][lines], words[l2][lines] * sc, 0.0)
        if st.ijk_absolute:
            off = st.offset()
            c1, c2 = o1 + off[i1], o2 + off[i2]
        else:
            c1, c2 = s1 + o1, s2 + o2
        tol = interp.arc_tolerance(st.metric)
        centre_fmt = ~has_r
        r1 = np.hypot(c1 - s1, c2 - s2)
        r2 = np.hypot(c1 - e1, c2 - e2)
        abs_err = np.abs(r1 - r2)
        bad = (r1 < 0.1 * tol) | (r2 < 0.1 * tol) | (abs_err > 100.0 * tol) | \
              ((abs_err > tol) & (abs_err > REL_TOLERANCE * np.maximum(r1, r2)))
        if np.any(bad & centre_fmt):
            return False
        c1, c2 = c1.copy(), c2.copy()
        for k in np.flatnonzero(has_r):        # R arcs: the interpreter's own scalar code, rare in CAM output
            try:
                c1[k], c2[k] = centre_r(float(s1[k]), float(s2[k]), float(e1[k]), float(e2[k]),
                                        float(words["R"][lines[k]] * sc), out["direction"][arcs[k]] < 0,
                                        interp.r_tolerance, 1, str)
            except BlockError:
                return False
        centre = np.zeros((len(arcs), 3))
        centre[:, i1], centre[:, i2], centre[:, n] = c1, c2, start[:, n]
        out["center"][arcs] = centre
        return True


_CONTROL = re.compile(rb"(?im)^[ \t]*(?:/[ \t]*)?(?:n[ \t0-9.]*)?o|m[ \t0]*9[ \t]*[89]")


def uses_language(data: bytes) -> bool:
    """Does the program use # parameters, O-words or M98/M99? Then every line goes to the interpreter."""
    return b"#" in data or _CONTROL.search(data) is not None


def _ffill(values: np.ndarray, given: np.ndarray, initial: float) -> np.ndarray:
    """values where given, else the last given value before it, else initial."""
    idx = np.where(given, np.arange(len(values)), -1)
    np.maximum.accumulate(idx, out=idx)
    filled = np.where(idx >= 0, values[np.maximum(idx, 0)], initial)
    return filled.astype(values.dtype) if values.dtype.kind == "i" else filled

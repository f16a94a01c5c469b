"""The interpreter: one source line at a time, check the whole block on a scratch state, then commit it."""

from __future__ import annotations

from console.gcode.arcs import PLANE_AXES, PLANE_OFFSETS, centre_r, centre_unsigned, check_ijk
from console.gcode.block import CYCLES, Block, collect, uses
from console.gcode.canon import Kind
from console.gcode.cycles import run_cycle
from console.gcode.errors import BlockError, GcodeError
from console.gcode.lexer import lex_line
from console.gcode.params import Params
from console.gcode.records import Sink
from console.gcode.records import rec as _rec
from console.gcode.state import ModalState, initial_state

MM_PER_INCH = 25.4
R_TOLERANCE_INCH = 0.00005      # R-format: radius shorter than half the chord by more than this is an error


class Interp:
    """Modal state plus the canonical blocks and diagnostics produced so far."""

    def __init__(self, profile, dialect: str, start=(0.0, 0.0, 0.0), work_offsets=None):
        self.profile = profile
        self.dialect = dialect
        self.machine_metric = profile.units == "mm"
        self.state: ModalState = initial_state(profile, start, work_offsets)
        self.out = Sink()
        self.errors: list[GcodeError] = []
        self.warnings: list[GcodeError] = []
        self.r_tolerance = R_TOLERANCE_INCH * (MM_PER_INCH if self.machine_metric else 1.0)
        self.params = Params(self)       # # parameters; O-word flow is console.gcode.flow

    # --- units ---
    def scale(self, metric: bool) -> float:
        """Program units -> machine units."""
        if metric == self.machine_metric:
            return 1.0
        return MM_PER_INCH if self.machine_metric else 1.0 / MM_PER_INCH

    def arc_tolerance(self, metric: bool) -> float:
        """Centre-format tolerance in machine units; LinuxCNC's pair is 0.002828 in / 0.02828 mm (ratio 10)."""
        tol = self.profile.arc_tolerance
        if metric == self.machine_metric:
            return tol
        return tol * 10.0 / MM_PER_INCH if metric else tol * MM_PER_INCH / 10.0

    def rapid_feed(self, st: ModalState) -> float:
        if self.dialect == "rs274d" and st.feed_per_min > 0:
            return min(st.feed_per_min, self.profile.rapid_feed)
        return self.profile.rapid_feed

    # --- one line ---
    def execute_line(self, raw: str, line_no: int) -> str:
        """'ok', 'empty', 'tape' (a % marker), 'skipped' (block delete) or 'error'."""
        params = self.params
        params.discard()
        try:
            lexed = lex_line(raw, self.dialect, self.profile.implied_decimals, self.profile.feed_implied_decimals,
                             params)
            if lexed.tape_marker:
                return "tape"
            if lexed.block_delete:
                params.discard()
                return "skipped"
            if not lexed.words:
                params.commit()          # a line of parameter settings only
                return "empty"
            block = collect(lexed.words)
            scratch = self.state.copy()
            out: list[tuple] = []
            warns: list[GcodeError] = []
            self.run_block(scratch, block, line_no, out, warns)
        except BlockError as exc:
            self.errors.append(GcodeError(line_no, exc.col, exc.code, exc.message))
            return "error"
        except (ArithmeticError, ValueError) as exc:   # a number no check foresaw: still no traceback
            self.errors.append(GcodeError(line_no, 1, "E026", f"value out of range in this block ({exc})"))
            return "error"
        self.state = scratch
        params.commit()                  # settings take effect after the line (LinuxCNC)
        self.out.extend(out)
        self.warnings.extend(warns)
        return "ok"

    def run_block(self, st: ModalState, block: Block, line: int, out: list, warns: list) -> None:
        w, g = block.w, block.g
        if 6 in g:                       # the block's own G20/G21 applies to all of its numbers (as grbl)
            st.metric = g[6][0] == 210
        sc = self.scale(st.metric)
        motion = g[1][0] if 1 in g else st.motion
        nonmodal = block.gcode(0)
        self.check(st, block, motion, nonmodal)
        if "F" in w:
            st.feed_per_min = w["F"].value * sc
        if "S" in w:
            changed = w["S"].value != st.speed_rpm
            st.speed_rpm = w["S"].value
            if changed and st.spindle_dir and 7 not in block.m:
                out.append(_rec(Kind.SPINDLE, st, line, p=st.speed_rpm, direction=st.spindle_dir))
        if "T" in w:
            st.tool_selected = int(w["T"].value)
        if 6 in block.m:
            out.append(_rec(Kind.TOOL_CHANGE, st, line, p=float(st.tool_selected)))
        if 7 in block.m:
            st.spindle_dir = {3: 1, 4: -1, 5: 0}[block.m[7][0]]
            out.append(_rec(Kind.SPINDLE, st, line, p=st.speed_rpm if st.spindle_dir else 0.0,
                            direction=st.spindle_dir))
        if 8 in block.m:
            out.append(_rec(Kind.COOLANT, st, line, p=float({7: 2, 8: 1, 9: 0}[block.m[8][0]])))
        if nonmodal == 40:
            out.append(_rec(Kind.DWELL, st, line, p=w["P"].value))
        self.modal_codes(st, block, line, out, warns)
        if nonmodal == 920:
            self.set_g92(st, block, sc, line, out)
        elif motion in (0, 10) and block.has_axes():
            self.straight(st, block, motion, sc, line, out, nonmodal == 530)
            if motion == 0 and self.dialect == "rs274d" and st.feed_per_min > self.profile.rapid_feed:
                warns.append(GcodeError(line, block.first_col, "W004", "G0 at the programmed feed "
                                        f"is limited to the machine's rapid rate {self.profile.rapid_feed:g}/min"))
        elif motion in (20, 30) and (1 in g or block.has_axes() or any(k in w for k in "IJKR")):   # bare G2: E017
            self.arc(st, block, motion, sc, line, out)
        elif motion in CYCLES and block.has_axes():
            run_cycle(self, st, block, motion, sc, line, out)
        if 4 in block.m:
            number = block.m[4][0]
            kind = {0: Kind.STOP, 1: Kind.OPTIONAL_STOP}.get(number, Kind.END)
            out.append(_rec(kind, st, line))
            st.ended = kind == Kind.END

    def check(self, st: ModalState, block: Block, motion: int, nonmodal: int | None) -> None:
        w = block.w
        uses(block, motion)
        if block.has_axes() and nonmodal != 920 and motion == 800:
            first = min((w[a].col for a in "XYZ" if a in w))
            raise BlockError("E024", first, "X, Y, Z words need a motion code (G0, G1, G2, G3, G81-G83); "
                                            "G80 or no motion mode is active")
        if nonmodal == 40 and "P" not in w:
            raise BlockError("E028", block.g[0][1], "G4 dwell needs a P word: the time in seconds")
        if nonmodal == 920 and not block.has_axes():
            raise BlockError("E029", block.g[0][1], "G92 needs at least one of X, Y, Z")
        if nonmodal == 530:
            distance = block.gcode(3) or (900 if st.absolute else 910)
            if motion not in (0, 10) or distance != 900:
                raise BlockError("E030", block.g[0][1], "G53 (machine coordinates) works only with G0 or G1 "
                                                        "in absolute mode (G90)")
        if self.dialect == "rs274d" and block.gcode(4) is not None:
            raise BlockError("E035", block.g[4][1], "G90.1/G91.1 are not available in the rs274d dialect: "
                                                    "I and J are unsigned offsets from the start point")

    def modal_codes(self, st: ModalState, block: Block, line: int, out: list, warns: list) -> None:
        g = block.g
        if 2 in g:
            st.plane = g[2][0]
        if 12 in g:
            st.coord_index = (g[12][0] - 540) // 10
            out.append(_rec(Kind.OFFSETS, st, line, center=st.offset(), p=54.0 + st.coord_index))
        if 13 in g:
            st.exact_stop = g[13][0] == 610
            if g[13][0] == 640 and ("P" in block.w or "Q" in block.w):
                col = block.col_of("P") if "P" in block.w else block.col_of("Q")
                warns.append(GcodeError(line, col, "W003", "G64 P/Q blend tolerance is ignored: "
                                                           "this controller stops at every block end"))
        if 3 in g:
            st.absolute = g[3][0] == 900
        if 4 in g:
            st.ijk_absolute = g[4][0] == 901
        if 10 in g:
            st.retract_r = g[10][0] == 990
        if 1 in g:
            st.motion = g[1][0]

    def target(self, st: ModalState, block: Block, sc: float, machine: bool = False) -> tuple:
        w, pos, off = block.w, st.pos, st.offset()
        end = list(pos)
        for i, letter in enumerate("XYZ"):
            word = w.get(letter)
            if word is not None:
                v = word.value * sc
                end[i] = v if machine else (v + off[i] if st.absolute else pos[i] + v)
        return tuple(end)

    def set_g92(self, st: ModalState, block: Block, sc: float, line: int, out: list) -> None:
        coord = st.coord_offsets[st.coord_index]
        g92 = list(st.g92)
        for i, letter in enumerate("XYZ"):
            if letter in block.w:
                g92[i] = st.pos[i] - coord[i] - block.w[letter].value * sc
        st.g92 = tuple(g92)
        out.append(_rec(Kind.OFFSETS, st, line, center=st.offset(), p=92.0))

    def need_feed(self, st: ModalState, block: Block, motion: int) -> None:
        if st.feed_per_min <= 0.0:
            col = block.motion_col()
            name = {10: "G1", 20: "G2", 30: "G3"}.get(motion, f"G{motion // 10}")
            raise BlockError("E016", col, f"{name} with zero feed rate: give an F word (feed per minute) first")

    def straight(self, st: ModalState, block: Block, motion: int, sc: float, line: int, out: list,
                 machine: bool) -> None:
        end = self.target(st, block, sc, machine)
        if motion == 0:
            feed = self.rapid_feed(st)
            out.append(_rec(Kind.RAPID, st, line, end=end, feed=feed))
        else:
            self.need_feed(st, block, motion)
            out.append(_rec(Kind.LINE, st, line, end=end, feed=st.feed_per_min))
        st.pos = end

    def arc(self, st: ModalState, block: Block, motion: int, sc: float, line: int, out: list) -> None:
        w = block.w
        col = block.motion_col()
        i1, i2, n = PLANE_AXES[st.plane]
        l1, l2, ln = PLANE_OFFSETS[st.plane]
        if ln in w:
            raise BlockError("E022", w[ln].col, f"{ln} word given for an arc in the "
                                                f"G{st.plane // 10} plane")
        has_r, has_off = "R" in w, (l1 in w or l2 in w)
        if has_r and has_off:
            raise BlockError("E022", w["R"].col, "arc mixes R with I/J/K: give either the radius or the centre")
        if not has_r and not has_off:
            raise BlockError("E017", col, "arc needs R (radius) or I, J, K (centre offsets)")
        start, end = st.pos, self.target(st, block, sc)
        s1, s2, e1, e2 = start[i1], start[i2], end[i1], end[i2]
        cw = motion == 20
        unit = "mm" if st.metric else "in"

        def show(v: float) -> str:
            return f"{v / sc:.4f} {unit}"

        if has_r:
            c1, c2 = centre_r(s1, s2, e1, e2, w["R"].value * sc, cw, self.r_tolerance, w["R"].col, show)
        else:
            o1 = w[l1].value * sc if l1 in w else 0.0
            o2 = w[l2].value * sc if l2 in w else 0.0
            tol = self.arc_tolerance(st.metric)
            if self.dialect == "rs274d":
                c1, c2 = centre_unsigned(s1, s2, e1, e2, o1, o2, cw, tol, col, show)
            else:
                if st.ijk_absolute:
                    off = st.offset()
                    c1, c2 = o1 + off[i1], o2 + off[i2]
                else:
                    c1, c2 = s1 + o1, s2 + o2
                check_ijk(s1, s2, e1, e2, c1, c2, tol, col, show)
        turns = 1
        if "P" in w:
            p = w["P"].value
            if p != int(p) or p < 1 or p > 10000:
                raise BlockError("E027", w["P"].col, f"P on an arc counts turns: a whole number from 1 (P{p:g})")
            turns = int(p)
        self.need_feed(st, block, motion)
        centre = [0.0, 0.0, 0.0]
        centre[i1], centre[i2], centre[n] = c1, c2, start[n]
        out.append(_rec(Kind.ARC, st, line, end=end, center=tuple(centre), feed=st.feed_per_min,
                        direction=-1 if cw else 1, turns=turns))
        st.pos = end


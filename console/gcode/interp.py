"""The interpreter: one source line at a time, check the whole block on a scratch state, then commit it."""

from __future__ import annotations

from console.gcode.arcs import PLANE_AXES, PLANE_OFFSETS, centre_r, centre_unsigned, check_ijk
from console.gcode.block import CYCLES, Block, collect, uses
from console.gcode.canon import Kind
from console.gcode import cutter_comp, feed_modes, modal_save, nurbs, offsets, polar, rotary, splines, tool_words
from console.gcode.cycles import run_cycle
from console.gcode.errors import BlockError, GcodeError
from console.gcode.lexer import lex_line
from console.gcode.params import Params
from console.gcode.records import Sink
from console.gcode.records import rec as _rec
from console.gcode.machine_data import MachineData
from console.gcode.state import ModalState, axis_scale, initial_state, rotate_xy
from console.gcode.varfile import apply_params, params_of

MM_PER_INCH = 25.4
R_TOLERANCE_INCH = 0.00005      # R-format: radius shorter than half the chord by more than this is an error


class Interp:
    """Modal state plus the canonical blocks and diagnostics produced so far."""

    def __init__(self, profile, dialect: str, start=(0.0, 0.0, 0.0), work_offsets=None, machine=None):
        self.profile = profile
        self.dialect = dialect
        self.machine_metric = profile.units == "mm"
        self.machine: MachineData = machine or MachineData()
        self.state: ModalState = initial_state(profile, start, None)
        self.state.tools = self.machine.tools.or_rs274_sample(self.machine_metric)
        apply_params(self.state, self.machine.params)
        if work_offsets:                 # the command line's offsets win over the stored ones
            given = initial_state(profile, start, work_offsets).coord_offsets[:len(work_offsets)]
            self.state.coord_offsets = given + self.state.coord_offsets[len(given):]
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

    def finish(self) -> None:
        """After the last line: moves that cutter compensation still holds back go out."""
        cutter_comp.finish(self.state, self.out)

    def final_params(self) -> dict[int, float]:
        """The persistent parameters as the program leaves them (what a run writes to the .var file)."""
        return params_of(self.state, self.machine.params)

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
        self.sample_warnings(scratch, line_no)
        self.state = scratch
        params.commit()                  # settings take effect after the line (LinuxCNC)
        self.out.extend(out)
        self.warnings.extend(warns)
        return "ok"

    def sample_warnings(self, scratch: ModalState, line_no: int) -> None:
        """W012 for each rs274 sample tool this line used first (no tool table was found)."""
        for number, col, letter in scratch.sample_used[len(self.state.sample_used):]:
            text = tool_words.sample_warning(scratch.tools.get(number), letter, self.machine_metric)
            self.warnings.append(GcodeError(line_no, col, "W012", text))

    def run_block(self, st: ModalState, block: Block, line: int, out: list, warns: list) -> None:
        w, g = block.w, block.g
        if 6 in g:                       # the block's own G20/G21 applies to all of its numbers (as grbl)
            st.metric = g[6][0] == 210
        sc = self.scale(st.metric)
        block = polar.resolve(self, st, block, sc)
        nurbs.guard(st, block)
        w = block.w
        motion = g[1][0] if 1 in g else st.motion
        self.prev_motion = st.motion
        nonmodal = block.gcode(0)
        self.check(st, block, motion, nonmodal)
        rotary.track(self, st, block, motion, line, warns)
        if st.comp is not None or 7 in g:  # records wait behind the move cutter compensation holds back
            out = cutter_comp.QueueSink(st, out)
        feed_modes.set_mode_and_f(st, block, sc)
        if "S" in w:
            changed = w["S"].value != st.speed_rpm
            st.speed_rpm = w["S"].value
            if changed and st.spindle_dir and 7 not in block.m:
                out.append(_rec(Kind.SPINDLE, st, line, p=st.speed_rpm, direction=st.spindle_dir))
        feed_modes.per_rev_rate(st)
        tool_words.select_and_change(st, block, line, out)
        if 7 in block.m:
            st.spindle_dir = {3: 1, 4: -1, 5: 0}[block.m[7][0]]
            out.append(_rec(Kind.SPINDLE, st, line, p=st.speed_rpm if st.spindle_dir else 0.0,
                            direction=st.spindle_dir))
        if 8 in block.m:
            code = block.m[8][0]
            st.coolant = 0 if code == 9 else st.coolant | (2 if code == 7 else 1)
            out.append(_rec(Kind.COOLANT, st, line, p=float({7: 2, 8: 1, 9: 0}[code])))
        if nonmodal == 40:
            out.append(_rec(Kind.DWELL, st, line, p=w["P"].value))
        self.modal_codes(st, block, line, out, warns)
        if 7 in g or 8 in g:
            self.comp_and_length(st, block, sc, line, out)
        if nonmodal is not None and nonmodal not in (40, 530):
            self.nonmodal(st, block, nonmodal, sc, line, out)
            return self.stops(st, block, line, out)
        if motion not in CYCLES:
            st.cycle_il = None           # the next run of cycle blocks measures its initial level afresh
        moved = not block.axes_taken() and self.motion(st, block, motion, nonmodal, sc, line, out, warns)
        if moved:
            st.comp_exit = None
        modal_save.run(self, st, block, line, out)
        self.stops(st, block, line, out)

    def comp_and_length(self, st: ModalState, block: Block, sc: float, line: int, out) -> None:
        """G40/G41/G42 (+ .1), then G43/G49 (LinuxCNC's order)."""
        comp = block.g.get(7)
        if comp is not None:
            if comp[0] == 400:
                cutter_comp.stop(st, getattr(out, "real", out))
            else:
                cutter_comp.start(self, st, block, comp[0], sc)
        tool_words.length_offset(self, st, block, sc, line, out)

    def nonmodal(self, st: ModalState, block: Block, code: int, sc: float, line: int, out) -> None:
        """G10, G28/G30 (+ .1), G92 family: they take the axis words, nothing moves as a motion mode."""
        if code in (920, 921, 922, 923):
            offsets.g92_family(st, block, code, sc, line, out)
        elif code == 100:
            self.g10(st, block, sc, line, out)
        elif code in (280, 300):
            offsets.go_home(self, st, block, code, sc, line, out)
            st.comp_exit = None
        elif code in (281, 301):
            offsets.store_home(st, block, code)

    def g10(self, st: ModalState, block: Block, sc: float, line: int, out) -> None:
        w, col = block.w, block.g[0][1]
        level = w["L"].value if "L" in w else None
        if level not in (1, 2, 10, 11, 20):
            shown = "no L word" if level is None else f"L{level:g}"
            raise BlockError("E062", col, f"G10 needs L1, L10, L11 (tool table), L2 or L20 (coordinate system): "
                                          f"{shown}")
        if "P" not in w:
            raise BlockError("E062", col, f"G10 L{level:g} needs a P word")
        if level in (1, 10, 11):
            tool_words.set_tool_entry(self, st, block, int(level), sc)
        else:
            offsets.g10_coord(st, block, int(level), sc, line, out)

    def stops(self, st: ModalState, block: Block, line: int, out) -> None:
        if 4 in block.m:
            number = block.m[4][0]
            kind = {0: Kind.STOP, 1: Kind.OPTIONAL_STOP}.get(number, Kind.END)
            out.append(_rec(kind, st, line))
            st.ended = kind == Kind.END

    def motion(self, st: ModalState, block: Block, motion: int, nonmodal, sc: float, line: int, out,
               warns: list) -> bool:
        w, g = block.w, block.g
        if motion in (nurbs.OPEN, nurbs.CLOSE) or st.nurbs is not None:
            return nurbs.step(self, st, block, motion, sc, line, out)
        if motion != splines.CUBIC:
            st.spline_c2 = None              # only a G5 straight after a G5 may mirror its control point
        if motion in (splines.CUBIC, splines.QUADRATIC) and block.has_axes():
            splines.move(self, st, block, motion, sc, line, out)
            return True
        if motion in (0, 10) and block.has_axes():
            self.straight(st, block, motion, sc, line, out, nonmodal == 530)
            if motion == 0 and self.dialect == "rs274d" and st.feed_per_min > self.profile.rapid_feed:
                warns.append(GcodeError(line, block.first_col, "W004", "G0 at the programmed feed "
                                        f"is limited to the machine's rapid rate {self.profile.rapid_feed:g}/min"))
        elif motion in (20, 30) and (1 in g or block.has_axes() or any(k in w for k in "IJKR")):   # bare G2: E017
            self.arc(st, block, motion, sc, line, out)
        elif motion in CYCLES and block.has_axes():
            run_cycle(self, st, block, motion, sc, line, out, first=self.prev_motion != motion)
        else:
            return False
        return True

    def check(self, st: ModalState, block: Block, motion: int, nonmodal: int | None) -> None:
        w = block.w
        uses(block, motion)
        if block.has_axes() and not block.axes_taken() and motion == 800:
            first = min((w[a].col for a in "XYZ" if a in w))
            if block.gcode(1) == 800:
                raise BlockError("E024", first, "axis words with G80 in the same block: G80 ends the canned "
                                                "cycle and moves nothing (as LinuxCNC)")
            raise BlockError("E024", first, "X, Y, Z words need a motion code (G0-G3, G73, G81-G83, G85, G89); "
                                            "G80 or no motion mode is active")
        if nonmodal == 40 and "P" not in w:
            raise BlockError("E028", block.g[0][1], "G4 dwell needs a P word: the time in seconds")
        if nonmodal == 920 and not block.has_axes() and not any(k in w for k in "ABC"):
            raise BlockError("E029", block.g[0][1], "G92 needs at least one of X, Y, Z (or A, B, C)")
        if nonmodal == 530 and st.comp is not None:
            raise BlockError("E066", block.g[0][1], "G53 with cutter radius compensation on: G40 first")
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
            offsets.select_system(st, g[12][0], g[12][1], line, out)
        if 13 in g:
            code = g[13][0]
            st.exact_stop = code != 640
            sc = self.scale(st.metric)
            tol = [block.w[k].value * sc if code == 640 and k in block.w else -1.0 for k in "PQ"]
            out.append(_rec(Kind.PATH_MODE, st, line, center=(tol[0], tol[1], 0.0), p=code / 10.0))
        if 3 in g:
            st.absolute = g[3][0] == 900
        if 4 in g:
            st.ijk_absolute = g[4][0] == 901
        if 10 in g:
            st.retract_r = g[10][0] == 990
        if 15 in g:
            st.diameter_mode = g[15][0] == 70
        if 1 in g:
            st.motion = g[1][0]

    def target(self, st: ModalState, block: Block, sc: float, machine: bool = False) -> tuple:
        if st.rotation_deg() and not machine:
            return self.rotated_target(st, block, sc)
        w, pos, off = block.w, cutter_comp.base(st), st.offset()
        end = list(pos)
        for i, letter in enumerate("XYZ"):
            word = w.get(letter)
            if word is not None:
                v = word.value * axis_scale(st, letter, sc)
                end[i] = v if machine else (v + off[i] if st.absolute else pos[i] + v)
        return tuple(end)

    def rotated_target(self, st: ModalState, block: Block, sc: float) -> tuple:
        """The end point in a system turned by G10 L2 R: the axis words are read in the turned frame."""
        prog = list(st.to_program(cutter_comp.base(st)))
        for i, letter in enumerate("XYZ"):
            word = block.w.get(letter)
            if word is not None:
                v = word.value * axis_scale(st, letter, sc)
                prog[i] = v if st.absolute else prog[i] + v
        return st.to_machine(prog)

    def need_feed(self, st: ModalState, block: Block, motion: int) -> None:
        col = block.motion_col()
        name = {10: "G1", 20: "G2", 30: "G3"}.get(motion, f"G{motion // 10}")
        feed_modes.check(st, block, name, col)
        if st.feed_per_min <= 0.0 and st.feed_mode != feed_modes.INVERSE:
            raise BlockError("E016", col, f"{name} with zero feed rate: give an F word (feed per minute) first")

    def straight(self, st: ModalState, block: Block, motion: int, sc: float, line: int, out: list,
                 machine: bool) -> None:
        end = self.target(st, block, sc, machine)
        if motion != 0:
            self.need_feed(st, block, motion)
        if st.comp is not None and st.feed_mode == feed_modes.INVERSE:
            raise BlockError("E066", block.motion_col(), "cutter radius compensation in inverse time (G93) is not "
                                                         "supported here: G94 first")
        if st.comp is not None:
            feed = self.rapid_feed(st) if motion == 0 else st.feed_per_min
            cutter_comp.straight(self, st, motion, end, feed, line, block.motion_col(), getattr(out, "real", out))
            return
        if motion == 0:
            feed = self.rapid_feed(st)
            out.append(_rec(Kind.RAPID, st, line, end=end, feed=feed))
        else:
            out.append(_rec(Kind.LINE, st, line, end=end, feed=feed_modes.line_rate(st, st.pos, end)))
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
        if st.comp_exit is not None:
            raise BlockError("E066", col, "the move just after G40 must be straight, not an arc (as LinuxCNC)")
        start, end = cutter_comp.base(st), self.target(st, block, sc)
        s1, s2, e1, e2 = start[i1], start[i2], end[i1], end[i2]
        cw = motion == 20
        unit = "mm" if st.metric else "in"

        def show(v: float) -> str:
            return f"{v / sc:.4f} {unit}"

        rotation = st.rotation_deg()
        if rotation and st.plane != 170:
            raise BlockError("E067", col, f"a G{st.plane // 10} arc in a coordinate system turned {rotation:g} "
                                          "degrees about Z (G10 L2 R) lies in a tilted plane; this controller's "
                                          "arcs lie in XY, XZ or YZ")
        if rotation and self.dialect == "rs274d":
            raise BlockError("E067", col, "an rs274d arc (unsigned I, J) in a turned coordinate system (G10 L2 R)")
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
                    c1, c2 = st.to_machine((o1, o2, 0.0))[:2] if rotation else \
                        (o1 + st.offset()[i1], o2 + st.offset()[i2])
                else:
                    o1, o2 = rotate_xy(o1, o2, rotation)      # rotation is 0 unless in G17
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
        if st.comp is not None and st.feed_mode == feed_modes.INVERSE:
            raise BlockError("E066", col, "cutter radius compensation in inverse time (G93) is not supported here: "
                                          "G94 first")
        if st.comp is not None:
            cutter_comp.arc(self, st, end, centre, cw, turns, st.feed_per_min, line, col, getattr(out, "real", out))
            return
        feed = feed_modes.arc_rate(st, start, end, centre, cw, turns)
        out.append(_rec(Kind.ARC, st, line, end=end, center=tuple(centre), feed=feed,
                        direction=-1 if cw else 1, turns=turns))
        st.pos = end


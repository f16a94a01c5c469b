"""Running a program with O-words and M98/M99: calls, returns, conditions and loops, bounded by loop_limit.

The main file's lines run through run_lines (console.gcode.program), one step() at a time; step() says which
line comes next. A subroutine found in a file on the search path runs here to its end, its blocks carrying
the main-file line of the call, its diagnostics naming its own file and line.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from console.gcode import modal_save
from console.gcode.canon import Kind
from console.gcode.errors import BlockError, GcodeError
from console.gcode.expr import parse_expression
from console.gcode.oblocks import Structure, scan, uses_control
from console.gcode.owords import FanucCall, OLine
from console.gcode.records import rec
from console.gcode.subfiles import SubFiles

MAX_CALL_DEPTH = 64             # deeper is runaway recursion (LinuxCNC stops far earlier)


@dataclass
class Source:
    lines: list[str]
    structure: Structure
    path: Path | None = None    # None: the main program


@dataclass
class Frame:
    source: Source
    start: int                   # the sub / O-number line
    return_to: int               # next line in the caller's source
    saved: list[float] | None    # caller's #1..#30 (None for M98, which shares the caller's parameters)
    repeat_left: int = 1         # M98 L
    report_line: int = 0         # main-file line the blocks of a file subroutine carry
    repeats: dict[int, int] = field(default_factory=dict)


class Stop(Exception):
    """A control line failed: the error is recorded and the program stops there (as in LinuxCNC)."""


class Flow:
    def __init__(self, interp, lines: list[str], program_dir: Path | None):
        self.interp = interp
        self.main = Source(lines, scan(lines))
        self.stack: list[Frame] = [Frame(self.main, -1, len(lines), None)]
        self.files = SubFiles(interp.profile, program_dir)
        self.executed = 0
        self.limit = interp.profile.loop_limit + len(lines)
        self.branch_jump: int | None = None     # the elseif a failed condition jumped to
        self.visited: set[int] = set()          # main-file lines that ran

    @classmethod
    def of(cls, interp, lines: list[str], program_dir: Path | None = None) -> "Flow | None":
        """A Flow when the program uses O-words or M98/M99, else None (lines then simply run in order)."""
        return cls(interp, lines, program_dir) if uses_control(lines) else None

    # --- the main file ---
    def step(self, i: int) -> tuple[str, int]:
        """Run main-file line i; (status, index of the next main-file line). len(lines) means stop."""
        self.visited.add(i)
        try:
            return self._step(self.main, i)
        except Stop:
            return "error", len(self.main.lines)

    def in_call(self) -> bool:
        return len(self.stack) > 1

    def lines_run(self) -> list[str]:
        """The main file with the lines that never ran blanked (definitions, branches not taken)."""
        return [raw if k in self.visited else "" for k, raw in enumerate(self.main.lines)]

    def lines_outside_definitions(self) -> list[str]:
        """The main file with sub and O ... M99 definitions blanked (for the text-after-the-end check)."""
        inside = self.main.structure.definition_lines()
        return ["" if k in inside else raw for k, raw in enumerate(self.main.lines)]

    # --- one line of any source ---
    def _step(self, src: Source, i: int) -> tuple[str, int]:
        self.executed += 1
        if self.executed > self.limit:
            self._fail(src, i, 1, "E080", f"more than {self.interp.profile.loop_limit:,} lines run beyond one "
                                          "pass of the file ([gcode] loop_limit): the program does not end")
        problem = src.structure.problems.get(i)
        if problem is not None:
            self._fail(src, i, problem.col, problem.code, problem.message)
        control = src.structure.controls.get(i)
        if control is None:
            return self._plain(src, i), i + 1
        try:
            if isinstance(control, FanucCall):
                return "ok", self._fanuc(src, i, control)
            return "ok", self._oword(src, i, control)
        except BlockError as exc:
            self._fail(src, i, exc.col, exc.code, exc.message)

    def _plain(self, src: Source, i: int) -> str:
        interp = self.interp
        if src is self.main:
            return interp.execute_line(src.lines[i], i + 1)
        n_err, n_warn = len(interp.errors), len(interp.warnings)
        status = interp.execute_line(src.lines[i], self.stack[-1].report_line)
        for lst, start in ((interp.errors, n_err), (interp.warnings, n_warn)):
            lst[start:] = [self._foreign(src, i, e.col, e.code, e.message) for e in lst[start:]]
        return status

    def _foreign(self, src: Source, i: int, col: int, code: str, message: str) -> GcodeError:
        call = self.stack[-1]
        return GcodeError(call.report_line, 1, code, f"in {src.path.name} line {i + 1}, col {col}: {message}")

    def _fail(self, src: Source, i: int, col: int, code: str, message: str):
        if src is self.main:
            self.interp.errors.append(GcodeError(i + 1, col, code, message))
        else:
            self.interp.errors.append(self._foreign(src, i, col, code, message))
        raise Stop

    def value(self, c: OLine, k: int) -> float:
        params = self.interp.params
        params.discard()
        value, _ = parse_expression(c.text, c.exprs[k], list(c.cols), params)
        return value

    # --- O-words ---
    def _oword(self, src: Source, i: int, c: OLine) -> int:
        s = src.structure
        kw = c.keyword
        if kw == "":                                  # program number, or a subprogram met in sequence
            return s.partner[i] + 1 if i in s.partner else i + 1
        if kw == "sub":
            return s.jump(s.partner, i) + 1         # a definition: skipped where it stands
        if kw == "call":
            return self._call(src, i, c)
        if kw in ("endsub", "return"):
            return self._return(src, i, c)
        if kw in ("if", "elseif"):
            return self._condition(s, i, c)
        if kw == "else":
            return self._endif(s, i)
        if kw == "endif":
            return i + 1
        return self._loop(src, i, c)

    def _condition(self, s: Structure, i: int, c: OLine) -> int:
        if c.keyword == "elseif" and not self._from_branch(i):
            return self._endif(s, i)                   # the branch before ran to here: skip to endif
        if self.value(c, 0) != 0.0:
            return i + 1
        nxt = s.jump(s.next_branch, i)
        nc = s.controls[nxt]
        if nc.keyword == "elseif":
            self.branch_jump = nxt
            return nxt
        return nxt + 1                                 # else (its body) or endif

    def _from_branch(self, i: int) -> bool:
        """Was this elseif reached by a jump from a failed condition (not by running off a branch)?"""
        jumped = self.branch_jump == i
        self.branch_jump = None
        return jumped

    def _endif(self, s: Structure, i: int) -> int:
        return s.jump(s.partner, s.opener[i]) + 1

    def _loop(self, src: Source, i: int, c: OLine) -> int:
        s = src.structure
        kw = c.keyword
        frame = self.stack[-1]
        if kw == "while" and i in s.opener:             # the end of a do ... while
            return s.opener[i] + 1 if self.value(c, 0) != 0.0 else i + 1
        if kw == "while":
            return i + 1 if self.value(c, 0) != 0.0 else s.jump(s.partner, i) + 1
        if kw == "endwhile":
            return s.opener[i]
        if kw == "do":
            return i + 1
        if kw == "repeat":
            count = round(self.value(c, 0))         # half to even, as LinuxCNC's rs274 counts 2.5 as 2
            frame.repeats[i] = max(count, 0)
            return i + 1 if frame.repeats[i] > 0 else s.jump(s.partner, i) + 1
        if kw == "endrepeat":
            start = s.opener[i]
            frame.repeats[start] = frame.repeats.get(start, 1) - 1
            return start + 1 if frame.repeats[start] > 0 else i + 1
        loop = s.opener[i]
        end = s.jump(s.partner, loop)
        if kw == "break":
            return end + 1
        return loop if s.controls[loop].keyword == "while" else end      # continue

    # --- calls ---
    def _call(self, src: Source, i: int, c: OLine) -> int:
        args = [self.value(c, k) for k in range(len(c.exprs))]
        if len(args) > 30:
            raise BlockError("E013", c.col, f"{c.shown()} passes {len(args)} arguments: at most 30 (#1..#30)")
        target, start = self._find_sub(src, c)
        self._push(c.col)
        params = self.interp.params
        params.globals["_value_returned"] = 0.0
        saved = params.enter_call(args)
        report = (i + 1) if src is self.main else self.stack[-1].report_line
        frame = Frame(target, start, i + 1, saved, report_line=report)
        self.stack.append(frame)
        if target is src:
            return start + 1
        self._run_file(frame)                          # a file subroutine runs to its end here
        return i + 1

    def _find_sub(self, src: Source, c: OLine) -> tuple[Source, int]:
        for source in (src, self.main):
            if c.label in source.structure.subs:
                return source, source.structure.subs[c.label]
        if c.label.isdigit():
            raise BlockError("E081", c.col, f"O{c.label} sub is not defined in this file")
        path, lines = self.files.find(c.label, c.col)
        structure = scan(lines)
        if c.label not in structure.subs:
            raise BlockError("E081", c.col, f"{path} does not define O<{c.label}> sub ... endsub")
        return Source(lines, structure, path), structure.subs[c.label]

    def _push(self, col: int) -> None:
        if len(self.stack) > MAX_CALL_DEPTH:
            raise BlockError("E080", col, f"calls nested more than {MAX_CALL_DEPTH} deep: runaway recursion")

    def _run_file(self, frame: Frame) -> None:
        i = frame.start + 1
        while frame in self.stack and not self.interp.state.ended:
            if i >= len(frame.source.lines):
                self._fail(frame.source, len(frame.source.lines) - 1, 1, "E013", "file ends inside its sub")
            _, i = self._step(frame.source, i)

    def _return(self, src: Source, i: int, c: OLine) -> int:
        frame = self.stack[-1]
        if len(self.stack) == 1 or frame.saved is None:
            raise BlockError("E013", c.col, f"{c.shown()} with no O-sub call to return from")
        params = self.interp.params
        returned = bool(c.exprs)                       # no value: #<_value> is 0 again (as rs274)
        params.globals["_value"] = self.value(c, 0) if returned else 0.0
        params.globals["_value_returned"] = float(returned)
        modes = params.leave_call(frame.saved)
        if modes is not None and modes.auto:           # M73: the caller's modes come back on return / endsub
            records: list[tuple] = []
            modal_save.restore(self.interp.state, modes, i + 1 if src is self.main else frame.report_line,
                               records, c.col)
            self.interp.out.extend(records)
        self.stack.pop()
        return frame.return_to

    # --- Fanuc M98 / M99 ---
    def _fanuc(self, src: Source, i: int, c: FanucCall) -> int:
        if c.m == 98:
            start = src.structure.programs.get(c.program)
            if start is None:
                raise BlockError("E081", c.col, f"M98 P{c.program}: no O{c.program} ... M99 subprogram in this file")
            if c.repeat == 0:
                return i + 1
            self._push(c.col)
            report = (i + 1) if src is self.main else self.stack[-1].report_line
            self.stack.append(Frame(src, start, i + 1, None, c.repeat, report))
            return start + 1
        frame = self.stack[-1]
        if len(self.stack) == 1:
            return self._main_m99(src, i, c)
        if frame.saved is not None:
            raise BlockError("E013", c.col, "M99 inside an O-sub: end it with endsub")
        frame.repeat_left -= 1
        if frame.repeat_left > 0:
            return frame.start + 1
        self.stack.pop()
        return frame.return_to

    def _main_m99(self, src: Source, i: int, c: FanucCall) -> int:
        """M99 in the main program ends it, as LinuxCNC's rs274 does (Fanuc and Mach3 would start it again)."""
        interp = self.interp
        interp.warnings.append(GcodeError(i + 1, c.col, "W080", "M99 outside a subprogram ends the program "
                                          "here (as LinuxCNC); Fanuc and Mach3 would run it again from the top"))
        interp.out.extend([rec(Kind.END, interp.state, i + 1)])
        interp.state.ended = True
        return i + 1

"""Hypothesis: text built from the LinuxCNC language (parameters, expressions, O-words, M98/M99) never raises
and never runs past the loop limit: every problem comes back as a GcodeError naming a line."""

import dataclasses

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from console.gcode import decode_text
from console.gcode.flow import Flow
from console.gcode.interp import Interp
from console.profile import load_profile

LOOP_LIMIT = 300
PROFILE = dataclasses.replace(load_profile("bench-mill-mm"), loop_limit=LOOP_LIMIT)

_names = st.sampled_from(["a", "b", "depth", "_g", "_x", "_z", "_metric", "_value", "_imperial", "1x", ""])
_numbers = st.sampled_from(["0", "1", "2", "3", "30", "31", "-1", "0.5", "5220", "5420", "5602", "5603", "1e3"])
_labels = st.sampled_from(["100", "101", "<sub>", "<s2>", "1000", "2000", "<>"])
_keywords = st.sampled_from(["sub", "endsub", "call", "return", "if", "elseif", "else", "endif", "while",
                             "endwhile", "do", "repeat", "endrepeat", "break", "continue", "", "foo"])
_ops = st.sampled_from(["+", "-", "*", "/", "**", "MOD", "EQ", "NE", "GT", "GE", "LT", "LE", "AND", "OR", "XOR"])
_funcs = st.sampled_from(["ABS", "ACOS", "ASIN", "COS", "EXP", "FIX", "FUP", "ROUND", "LN", "SIN", "SQRT", "TAN"])


def _param(draw) -> str:
    kind = draw(st.integers(0, 3))
    if kind == 0:
        return "#" + draw(_numbers)
    if kind == 1:
        return f"#<{draw(_names)}>"
    if kind == 2:
        return "##" + draw(_numbers)
    return f"#[{draw(_numbers)} + 1]"


@st.composite
def expression(draw, depth=0) -> str:
    kind = draw(st.integers(0, 5 if depth < 3 else 1))
    if kind == 0:
        return draw(_numbers)
    if kind == 1:
        return _param(draw)
    if kind == 2:
        return f"[{draw(expression(depth + 1))} {draw(_ops)} {draw(expression(depth + 1))}]"
    if kind == 3:
        return f"{draw(_funcs)}[{draw(expression(depth + 1))}]"
    if kind == 4:
        return f"ATAN[{draw(expression(depth + 1))}]/[{draw(expression(depth + 1))}]"
    return f"EXISTS[#<{draw(_names)}>]" if draw(st.booleans()) else f"-{draw(expression(depth + 1))}"


_modal = st.sampled_from(["G7", "G8", "G93", "G94", "G95", "G17", "G18", "G90", "G91", "G90.1", "G91.1", "M70",
                          "M71", "M72", "M73", "M3 S1000", "M5", "G40", "G49", "T1 M6 G43", "T4 M6", "G41 D2",
                          "G92.1", "G92.3", "G54", "G55", "G59.3", "S0"])
_templates = st.sampled_from(["G10 L2 P{p} R{e}", "G10 L2 P{p} X{e} Y{e} R{e}", "G10 L20 P{p} X{e}",
                              "G10 L11 P{p} Z{e}", "G10 L1 P{p} Z{e} R{e}", "G1 @{e} ^{e} F{e}", "G91 G0 ^{e}",
                              "G0 @{e}", "G1 X{e} A{e} B{e} F{e}", "G92 A{e}", "G92 X{e} C{e}", "G0 A{e}",
                              "G2 X{e} Y{e} I{e} F{e}", "G3 X{e} Z{e} K{e} F{e}", "G81 X{e} R{e} Z{e} F{e}",
                              "G1 X{e} F{e}", "G0 X{e} Y{e}", "G10 L2 P{p} X{e} A{e}",
                              "G5 X{e} Y{e} I{e} J{e} P{e} Q{e} F{e}", "G5 X{e} Y{e} P{e} Q{e}",
                              "G5.1 X{e} Y{e} I{e} J{e} F{e}", "G5.2 P{e} L{p}", "G5.2 X{e} Y{e} P{e}",
                              "X{e} Y{e} P{e}", "G5.3"])


@st.composite
def machine_line(draw) -> str:
    """The newer grammar: G10 L2 R, G7/G8, G93/G95, polar @ ^, A B C, M70-M73, G10 L11, G5/G5.1/G5.2, any values."""
    if draw(st.booleans()):
        return draw(_modal)
    text = draw(_templates)
    while "{" in text:
        value = draw(expression()) if "{e}" in text else draw(st.sampled_from(["0", "1", "2", "9", "-1", "0.5"]))
        text = text.replace("{e}" if "{e}" in text else "{p}", value, 1)
    return text


@st.composite
def line(draw) -> str:
    kind = draw(st.integers(0, 8))
    if kind == 8:
        return draw(machine_line())
    if kind == 0:
        return f"{_param(draw)} = {draw(expression())}"
    if kind == 1:
        letter = draw(st.sampled_from("XYZF"))
        return f"G{draw(st.sampled_from(['0', '1']))} {letter}{draw(expression())}"
    if kind <= 4:
        args = " ".join(f"[{draw(expression())}]" for _ in range(draw(st.integers(0, 2))))
        return f"o{draw(_labels)} {draw(_keywords)} {args}"
    if kind == 5:
        return draw(st.sampled_from(["M98 P1000", "M98 P2000 L3", "M99", "M98", "M98 P1000 X1", "O1000", "M2"]))
    if kind == 6:
        return draw(st.text(alphabet="o#<>[]=+-*/ 0123456789GXMPL()", max_size=20))
    return "G21 G90 G1 F100"


@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(line(), max_size=30))
def test_language_never_raises_and_stops_at_the_loop_limit(lines):
    text = "\n".join(lines) + "\n"
    program = decode_text(text, PROFILE, "ngc")
    for e in program.errors + program.warnings:
        assert e.code != "E098", e                  # internal error: our bug
        assert e.line >= 1 and e.col >= 1 and e.message, e
    interp = Interp(PROFILE, "ngc")
    flow = Flow.of(interp, text.split("\n")[:-1])
    if flow is not None:                            # the same program, step by step: bounded by the limit
        i, steps = 0, 0
        while 0 <= i < len(lines) and not interp.state.ended:
            _, i = flow.step(i)
            steps += 1
        assert flow.executed <= LOOP_LIMIT + len(lines) + 1


@settings(max_examples=100, deadline=None)
@given(st.lists(line(), max_size=10))
def test_language_lines_in_mdi_never_raise(lines):
    from console.gcode import MdiSession
    session = MdiSession(PROFILE, "ngc")
    for text in lines:
        program = session.execute(text, (0.0, 0.0, 0.0))
        assert all(e.code != "E098" for e in program.errors), program.errors

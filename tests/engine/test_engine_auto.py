"""AUTO and MDI on the virtual clock: run, single block, hold/resume, abort, M0, overrides, run from a line."""

import pytest

from console.engine import AutoState as A, TaskState as S
from console.gcode.canon import Block, Kind, blocks_to_array


def _program():
    """As the decoder writes it: the SPINDLE block, and every block after it, carry the spindle state."""
    on = dict(spindle_rpm=1500.0, spindle_dir=1)
    return blocks_to_array([
        Block(Kind.RAPID, 1, end=(0.5, 0.5, -0.1), feed=24.0),
        Block(Kind.SPINDLE, 2, p=1500.0, direction=1, **on),
        Block(Kind.LINE, 3, end=(1.0, 0.5, -0.1), feed=12.0, **on),
        Block(Kind.LINE, 4, end=(1.0, 1.0, -0.1), feed=12.0, **on),
        Block(Kind.STOP, 5, **on),
        Block(Kind.LINE, 6, end=(0.5, 1.0, -0.1), feed=12.0, **on),
        Block(Kind.END, 7, **on),
    ])


def _run_to(client, predicate, timeout_s=120.0):
    assert client.wait_until(predicate, timeout_s, 0.02), client.status()


def test_program_runs_to_m0_then_resume_to_end(homed):
    assert homed.load_program(_program(), "square").ok
    st = homed.status()
    assert st.blocks_total == 7 and st.program_name == "square"
    assert homed.run().ok
    assert homed.status().state == S.AUTO and homed.status().auto_state == A.RUNNING
    assert homed.run().reason == "program is running"
    assert homed.jog("x", 1).reason == "program is running"
    _run_to(homed, lambda s: s.auto_state == A.STOPPED)
    st = homed.status()
    assert st.line == 5 and st.spindle_rpm == 1500 and st.spindle_dir == 1
    assert st.commanded_pos == pytest.approx((1.0, 1.0, -0.1))
    assert homed.resume().ok
    _run_to(homed, lambda s: s.state == S.IDLE)
    events = homed.events()
    assert [e.kind for e in events].count("program_end") == 1
    assert {e.data["line"] for e in events if e.kind == "block"} >= {1, 3, 4, 6}
    homed.sleep(0.5)
    assert homed.status().machine_pos[:2] == pytest.approx((0.5, 1.0), abs=homed.profile.axes["x"].backlash + 2e-4)


def test_hold_stops_on_the_path_and_resume_continues(homed):
    assert homed.load_program(_program(), "square").ok
    assert homed.run().ok
    _run_to(homed, lambda s: s.line == 3)
    homed.sleep(0.5)
    assert homed.hold().ok
    _run_to(homed, lambda s: s.auto_state == A.HELD, 5.0)
    held = homed.status().commanded_pos
    homed.sleep(1.0)
    assert homed.status().commanded_pos == held
    assert held[1] == pytest.approx(0.5) and 0.5 < held[0] < 1.0        # on the line X0.5 -> X1.0
    assert homed.hold().reason == "program is not running (held)"
    assert homed.resume().ok
    _run_to(homed, lambda s: s.auto_state == A.STOPPED)
    assert homed.abort().ok
    _run_to(homed, lambda s: s.state == S.IDLE, 5.0)
    assert any("aborted" in e.text for e in homed.events())


def test_single_block_waits_after_each_block(homed):
    assert homed.load_program(_program(), "square").ok
    assert homed.step().ok
    assert homed.status().single_block
    _run_to(homed, lambda s: s.auto_state == A.STEP_WAIT)
    first = homed.status().commanded_pos
    assert first == pytest.approx((0.5, 0.5, -0.1))
    homed.sleep(1.0)
    assert homed.status().commanded_pos == first                  # waits for the next step
    assert homed.step().ok
    _run_to(homed, lambda s: s.auto_state == A.STEP_WAIT and s.line >= 3, 30.0)
    assert homed.abort().ok
    _run_to(homed, lambda s: s.state == S.IDLE, 5.0)


def test_abort_mid_move_decelerates_to_idle(homed):
    assert homed.load_program(_program(), "square").ok
    assert homed.run().ok
    homed.sleep(1.0)
    assert homed.abort().ok
    _run_to(homed, lambda s: s.state == S.IDLE, 5.0)
    assert homed.status().fault == "" and homed.status().auto_state == A.NONE
    assert homed.machine_off().ok


def test_feed_override_slows_the_program(homed):
    prog = blocks_to_array([Block(Kind.LINE, 1, end=(1.0, 0.0, 0.0), feed=12.0), Block(Kind.END, 2)])
    times = []
    for fo in (1.0, 0.5):
        assert homed.set_feed_override(fo).ok
        assert homed.load_program(prog, "line").ok
        start_s = homed.status().time_s
        assert homed.run().ok
        _run_to(homed, lambda s: s.state == S.IDLE)
        times.append(homed.status().time_s - start_s)
        assert homed.jog_increment("x", -(homed.engine.ref[0])).ok
        _run_to(homed, lambda s: s.state == S.IDLE)
    assert times[1] > 1.7 * times[0]


def test_run_from_line_starts_there(homed):
    assert homed.load_program(_program(), "square").ok
    assert homed.run(from_line=6).ok
    assert any(e.kind == "warning" and "line 6" in e.text for e in homed.events())
    _run_to(homed, lambda s: s.state == S.IDLE)
    assert homed.status().commanded_pos == pytest.approx((0.5, 1.0, -0.1))
    assert homed.load_program(_program(), "square").ok
    assert homed.run(from_line=99).reason == "no block at or after line 99"


def test_mdi_moves_and_returns_to_idle(homed):
    line = blocks_to_array([Block(Kind.LINE, 1, end=(0.3, 0.2, -0.2), feed=20.0)])
    assert homed.mdi(line).ok
    assert homed.status().state == S.MDI
    assert homed.mdi(line).reason == "MDI command is running"
    _run_to(homed, lambda s: s.state == S.IDLE)
    assert homed.status().commanded_pos == pytest.approx((0.3, 0.2, -0.2))


def test_program_load_refused_while_running(homed):
    assert homed.load_program(_program(), "a").ok
    assert homed.run().ok
    assert homed.load_program(_program(), "b").reason == "program is running"
    assert homed.abort().ok


def test_chunked_load_of_a_long_program(homed):
    blocks = [Block(Kind.LINE, i + 1, end=(0.001 * (i % 50), 0.0, 0.0), feed=24.0) for i in range(1000)]
    assert homed.load_program(blocks_to_array(blocks), "long").ok
    assert homed.status().blocks_total == 1000
    assert homed.engine.program.blocks["line"][-1] == 1000


def test_backlash_state_left_by_a_jog_is_known_to_the_next_program(homed, profile):
    # After a jog in - the x nut bears on the - side: the table is one backlash above the motor
    # (machine coordinates are the + contact). The planner starts as if taken up in +, so the engine
    # first moves the motor across the gap; the program's path then starts where the table is.
    assert homed.jog_increment("x", 0.6).ok
    _run_to(homed, lambda s: s.state == S.IDLE)
    homed.sleep(0.5)
    table_minus_machine = homed.card.dial_gauge(0) - homed.status().machine_pos[0]   # in + contact
    assert homed.jog_increment("x", -0.2).ok
    _run_to(homed, lambda s: s.state == S.IDLE)
    homed.sleep(0.5)
    assert homed.engine.mech_dir[0] == -1
    table = homed.card.dial_gauge(0) - table_minus_machine
    true_gap, known_gap = profile.sim.axes["x"].backlash, profile.axes["x"].backlash   # the sim's is not the profile's
    assert table == pytest.approx(0.4 + true_gap, abs=3e-4)
    prog = blocks_to_array([Block(Kind.LINE, 1, end=(1.0, 0.3, -0.1), feed=12.0), Block(Kind.END, 2)])
    assert homed.load_program(prog, "p").ok and homed.run().ok
    while homed.engine.source.release is not None:        # the motor crosses the gap, the table stays
        homed.cycles(1)
        assert homed.card.dial_gauge(0) - table_minus_machine == pytest.approx(table, abs=2e-4)
    homed.cycles(1)                                       # the planner's first sample
    # the path starts where the table is as far as the profile's backlash tells the engine
    assert homed.engine.path_ref[0] == pytest.approx(table - (true_gap - known_gap), abs=3e-4)
    _run_to(homed, lambda s: s.state == S.IDLE)


def test_dro_does_not_jump_between_two_programs(homed):
    down = blocks_to_array([Block(Kind.LINE, 1, end=(0.5, 0.3, -0.3), feed=12.0), Block(Kind.END, 2)])
    assert homed.load_program(down, "down").ok and homed.run().ok
    _run_to(homed, lambda s: s.state == S.IDLE)
    homed.sleep(0.3)
    before = homed.status().commanded_pos
    assert before == pytest.approx((0.5, 0.3, -0.3))
    assert homed.load_program(down, "again").ok and homed.run().ok
    for _ in range(50):
        homed.sleep(0.02)
        assert homed.status().commanded_pos == pytest.approx(before, abs=1e-9)   # release: the path stands
    _run_to(homed, lambda s: s.state == S.IDLE)

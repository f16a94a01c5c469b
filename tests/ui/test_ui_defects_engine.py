"""Pilot tests of issue 14's defects against the real engine on its virtual clock (real verifier, SimCard)."""

from __future__ import annotations

import numpy as np
import pytest
from test_ui_virtual_engine import FIG_3_10, power_up_and_home, until
from ui_helpers import advance, load, log_text, make_app, widget_text

from console.engine import connect
from console.engine.api import AutoState, TaskState
from console.gcode.canon import BLOCK_DTYPE, Kind


@pytest.fixture
def engine(lc30a):
    client = connect(lc30a, "sim", virtual=True)
    yield client, make_app(client, lc30a, verify_in_process=False)
    client.close()


async def touch_off_z_below(pilot, app, client, depth_in: float = 1.0) -> None:
    """Z down by `depth_in` (0.1 in steps), then touch off Z = 0 there: room for fig3_10's Z+0.5."""
    await pilot.press("i", "i", "i", "i")             # 0.1 in
    for _ in range(int(round(depth_in / 0.1))):
        await pilot.press("pagedown")
        await until(pilot, app, client, lambda s: s.state == TaskState.IDLE, 10)
    await pilot.press("c", "z", "end", "enter")       # back to continuous; touch off Z = 0 here
    await advance(pilot, app, client, 0.1)


def dro_row(app, axis: str) -> list[str]:
    for row in widget_text(app, "#dro").splitlines():
        if row.strip().startswith(axis.upper()):
            return row.split()
    raise AssertionError(f"no {axis} row in the DRO")


async def run_fig3_10_to_line(pilot, app, client, line: int) -> None:
    await pilot.press("r")
    for _ in range(400):
        await advance(pilot, app, client, 0.1)
        s = client.status()
        if s.auto_state == AutoState.STOPPED:
            await pilot.press("s")                    # the M0 on line 2
        if s.line >= line:
            return
    raise AssertionError(f"never reached line {line}: {client.status()}")


async def test_estop_mid_run_keeps_the_y_dro_where_the_table_is(engine, lc30a):
    """Defect 3: line 9 moves X at constant Y with Y's backlash taken up; E-stop must not shift Y by it."""
    client, app = engine
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up_and_home(pilot, app, client)
        await touch_off_z_below(pilot, app, client)
        await load(pilot, app, FIG_3_10)
        await advance(pilot, app, client)
        await run_fig3_10_to_line(pilot, app, client, 9)
        y_before = client.status().machine_pos[1]
        work_y_before = dro_row(app, "y")[1]
        await pilot.press("f1")
        await advance(pilot, app, client, 0.5)
        status = client.status()
        assert status.state == TaskState.ESTOP
        assert abs(status.machine_pos[1] - y_before) < lc30a.axes["y"].backlash / 4
        assert dro_row(app, "y")[1] == work_y_before
        await pilot.press("f1", "f2")                 # recover: the DRO still reads the same Y
        await advance(pilot, app, client, 0.2)
        assert abs(client.status().machine_pos[1] - y_before) < lc30a.axes["y"].backlash / 4


async def test_the_programs_m03_turns_the_spindle_display_on(engine):
    """Defect 4: fig3_10's N001 says M03 (no S word): the display reads CW, not off."""
    client, app = engine
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up_and_home(pilot, app, client)
        await touch_off_z_below(pilot, app, client)
        await load(pilot, app, FIG_3_10)
        await advance(pilot, app, client)
        await run_fig3_10_to_line(pilot, app, client, 3)
        assert client.status().spindle_dir == 1
        assert "rpm CW" in widget_text(app, "#dro")


def wizard_program(lc30a) -> np.ndarray:
    """What the backlash wizard loads: X +0.123 and back, 12 blocks of it."""
    blocks = np.zeros(12, BLOCK_DTYPE)
    for i in range(12):
        blocks[i]["kind"], blocks[i]["line"], blocks[i]["plane"] = Kind.LINE, i + 1, 17
        blocks[i]["feed"] = 6.0
    return blocks


async def test_after_a_wizard_r_runs_the_part_program_at_the_operators_jog_speed(engine, lc30a):
    """Defects 1 and 2: a wizard loads its own program and sets its own jog speed through the shared client."""
    client, app = engine
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up_and_home(pilot, app, client)
        await touch_off_z_below(pilot, app, client)
        await load(pilot, app, FIG_3_10)
        await advance(pilot, app, client)
        jog_before = app.main.jog.speed_per_min
        await pilot.press("f9")                       # the Calibrate screen
        await pilot.pause()
        shared = app.screen.client
        start = client.status().commanded_pos
        blocks = wizard_program(lc30a)
        blocks["end"] = [start[0] + 0.123, start[1], start[2]]
        assert shared.load_program(blocks, "backlash x").ok
        assert shared.command("set_jog_feed", feed=1.2).ok
        app.pop_screen()                              # Esc out of the wizard list
        await advance(pilot, app, client)
        await advance(pilot, app, client)
        assert client.status().program_name == "fig3_10_logo.nc"
        assert client.status().blocks_total == len(app.main.program.report.program.blocks)
        await pilot.press("r")
        await advance(pilot, app, client, 0.2)
        assert client.status().state == TaskState.AUTO and client.status().line <= 2   # N001, not the wizard's
        assert f"@{jog_before:g} in/min" in widget_text(app, "#dro")
        await pilot.press("escape")
        await until(pilot, app, client, lambda s: s.state == TaskState.IDLE, 20)
        for _ in range(5):                            # a held key, repeating every 0.1 s
            await pilot.press("right")
            await advance(pilot, app, client, 0.1)
        assert client.status().feed_actual > 0.5 * jog_before > 1.2   # the wizard's 1.2/min is gone


async def test_r_after_m0_in_single_block_runs_on(engine):
    """Friction: T steps to the M0 on line 2; R must run on, not one more block."""
    client, app = engine
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up_and_home(pilot, app, client)
        await touch_off_z_below(pilot, app, client)
        await load(pilot, app, FIG_3_10)
        await advance(pilot, app, client)
        for _ in range(3):
            await pilot.press("t")
            await advance(pilot, app, client, 0.05)
            await until(pilot, app, client, lambda s: s.auto_state in (AutoState.STEP_WAIT, AutoState.STOPPED),
                        60)
            if client.status().auto_state == AutoState.STOPPED:
                break
        assert client.status().auto_state == AutoState.STOPPED       # at the M0
        await pilot.press("r")
        await advance(pilot, app, client, 3.0)
        status = client.status()
        assert not status.single_block
        assert status.auto_state == AutoState.RUNNING, status
        assert status.block_index >= 4


async def test_touch_off_re_verifies_and_the_refusal_names_the_axis(engine):
    """Friction: fig3_10 leaves Z's soft limit before the touch-off; after it, it verifies without Ctrl-R."""
    client, app = engine
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up_and_home(pilot, app, client)
        await load(pilot, app, FIG_3_10)
        assert "REFUSED" in widget_text(app, "#report-summary")
        assert "Z goes to" in app.main.program.problem and "above the soft limit" in app.main.program.problem
        await touch_off_z_below(pilot, app, client)
        await app.workers.wait_for_complete()
        await advance(pilot, app, client)
        await app.workers.wait_for_complete()
        await pilot.pause()
        assert "VERIFIED" in widget_text(app, "#report-summary"), widget_text(app, "#report-summary")
        assert "verifying the program again" in log_text(app)
        await advance(pilot, app, client)
        assert app.main.program.runnable




async def test_a_held_arrow_stops_soon_after_the_last_key_repeat(engine, lc30a):
    """Friction: jog run-on. Repeats at 30 Hz renew the jog; after the last one the engine stops the axis
    within the keep-alive (jog_ttl_s) plus the deceleration, far less than the 0.4 s seen in the trial."""
    client, app = engine
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up_and_home(pilot, app, client)
        for _ in range(30):                           # held for 1 s
            await pilot.press("right")
            await advance(pilot, app, client, 1 / 30)
        released_x, released_t = client.status().commanded_pos[0], client.status().time_s
        await until(pilot, app, client, lambda s: s.state == TaskState.IDLE, 5, poll_s=0.01)
        status = client.status()
        speed_per_s = app.main.jog.speed_per_min / 60.0
        run_on = status.commanded_pos[0] - released_x
        braking = speed_per_s ** 2 / (2 * lc30a.decel)      # what any stop at this speed costs
        print(f"run-on {run_on:.4f} in in {status.time_s - released_t:.3f} s (braking alone {braking:.4f})")
        assert run_on < braking + 0.2 * speed_per_s         # less than 0.2 s at speed before braking


async def test_prediction_colours_the_preview_and_lists_lines_over_the_tolerance(lc30a, tmp_path):
    """After verify the program runs on the simulated mill in a child process; the UI thread only draws."""
    program = tmp_path / "corner.ngc"
    program.write_text("G90 G20 F20\nG1 X1.0 Y0.5 Z-0.5\nG1 X1.0 Y1.5\nG1 X0.2 Y1.5\nG1 X0.2 Y0.5\nM2\n")
    client = connect(lc30a, "sim", virtual=True)
    app = make_app(client, lc30a, verify_in_process=False, predict=True)
    try:
        async with app.run_test(size=(160, 48)) as pilot:
            await power_up_and_home(pilot, app, client)
            app.main.dialect = "ngc"
            await load(pilot, app, program)
            await app.workers.wait_for_complete()
            await pilot.pause()
            await pilot.pause()
            pred = app.main.query_one("#preview").prediction
            assert pred is not None and not pred.failure and len(pred.points), log_text(app)
            assert pred.max_error > 0 and set(pred.line_errors) <= {2, 3, 4, 5}
            assert "PREDICTED" in widget_text(app, "#report-predict")
            assert "prediction: max contour error" in log_text(app)
            assert str(app.main.query_one("#preview").build()[0]).count(">tol") == 1   # the legend
    finally:
        client.close()

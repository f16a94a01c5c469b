"""Pilot tests against the real engine on its virtual clock (VirtualClient + SimCard, real verifier)."""

from __future__ import annotations

from pathlib import Path

import pytest
from ui_helpers import advance, load, log_text, make_app, widget_text

from console.engine import connect
from console.engine.api import AutoState, TaskState

FIG_3_10 = Path(__file__).resolve().parents[1] / "data" / "fig3_10_logo.nc"


@pytest.fixture
def engine(lc30a):
    client = connect(lc30a, "sim", virtual=True)
    yield client, make_app(client, lc30a, verify_in_process=True)   # as `mill-console ui` verifies
    client.close()


async def until(pilot, app, client, predicate, timeout_s: float, poll_s: float = 0.02) -> None:
    assert client.wait_until(predicate, timeout_s, poll_s), f"engine never reached it: {client.status()}"
    await advance(pilot, app, client)


async def power_up_and_home(pilot, app, client) -> None:
    await pilot.press("f1", "f2")
    await advance(pilot, app, client)
    assert client.status().state == TaskState.IDLE
    await pilot.press("ctrl+home")
    await until(pilot, app, client, lambda s: all(s.homed) and s.state == TaskState.IDLE, 300, poll_s=0.25)


async def test_homing_sets_the_flags_and_reports_switch_to_index(engine):
    client, app = engine
    async with app.run_test(size=(80, 24)) as pilot:
        await advance(pilot, app, client)
        assert "E-STOP" in widget_text(app, "#status") and "homed X-Y-Z-" in widget_text(app, "#status")
        await power_up_and_home(pilot, app, client)
        assert "homed X*Y*Z*" in widget_text(app, "#status")
        assert "from the switch release" in log_text(app)


async def test_jog_moves_the_dro_and_one_increment_is_one_step(engine):
    client, app = engine
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("f1", "f2")
        await advance(pilot, app, client)
        await pilot.press("right")                        # continuous (the default)
        await advance(pilot, app, client, 0.2)
        x = client.status().machine_pos[0]
        assert x > 0 and f"{x:.4f}" in widget_text(app, "#dro")
        await advance(pilot, app, client, 2.0)            # keep-alive expired: stopped
        assert client.status().state == TaskState.IDLE
        before = client.status().commanded_pos[1]
        await pilot.press("i", "up")                      # 0.0001 in
        await until(pilot, app, client, lambda s: s.state == TaskState.IDLE, 5)
        await advance(pilot, app, client, 0.5)
        assert client.status().commanded_pos[1] - before == pytest.approx(0.0001, abs=1e-9)
        assert abs(client.status().machine_pos[1] - before - 0.0001) <= 0.0001  # within one BLU


async def test_fig3_10_verify_step_five_blocks_and_run_to_the_end(engine, lc30a):
    client, app = engine
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up_and_home(pilot, app, client)
        await pilot.press("i", "i", "i", "i")             # 0.1 in
        for _ in range(10):                               # Z down 1 in: room for the Z+0.5 clearance moves
            await pilot.press("pagedown")
            await until(pilot, app, client, lambda s: s.state == TaskState.IDLE, 10)
        await pilot.press("z", "end")
        await pilot.press("enter")                        # touch off Z = 0 here
        await advance(pilot, app, client, 0.1)
        await load(pilot, app, FIG_3_10)
        await advance(pilot, app, client)
        assert "VERIFIED" in widget_text(app, "#report-summary"), widget_text(app, "#report-summary")
        assert app.main.program.runnable
        lines = []
        for _ in range(5):
            await pilot.press("t")
            await advance(pilot, app, client, 0.05)
            await until(pilot, app, client, lambda s: s.auto_state in (AutoState.STEP_WAIT, AutoState.STOPPED),
                        60)
            lines.append(client.status().line)
        assert lines == sorted(lines) and len(set(lines)) == 5
        assert app.main.query_one("#listing").exec_line == lines[-1]
        await pilot.press(*["equals_sign"] * 5)           # feed override 150 %: less virtual time to run
        await advance(pilot, app, client)
        assert "FO 150%" in widget_text(app, "#status")
        await pilot.press("r")
        await until(pilot, app, client, lambda s: s.state != TaskState.AUTO, 600, poll_s=0.5)
        assert "program_end" in log_text(app)
        assert client.status().fault == ""


async def test_bad_program_shows_errors_and_r_refuses(engine, tmp_path):
    client, app = engine
    bad = tmp_path / "bad.ngc"
    bad.write_text("G0 X1 Y1\nG1 X2 Q\nG1 X2 Y2 F10\nG7.5 X1\n")
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("f1", "f2")                     # no homing: the program's errors refuse R first
        await advance(pilot, app, client)
        app.main.dialect = "ngc"
        await load(pilot, app, bad)
        assert "REFUSED" in widget_text(app, "#report-summary")
        assert app.main.query_one("#report-errors").row_count >= 1
        await pilot.press("r")
        await advance(pilot, app, client, 0.5)
        assert client.status().state == TaskState.IDLE
        assert "Run: program not verified" in log_text(app)


async def test_f1_zeroes_motion_and_a_fault_shows_its_reason(engine):
    client, app = engine
    async with app.run_test(size=(80, 24)) as pilot:
        await pilot.press("f1", "f2")
        await advance(pilot, app, client)
        await pilot.press("right")
        await advance(pilot, app, client, 0.1)
        await pilot.press("f1")
        await advance(pilot, app, client, 0.05)
        status = client.status()
        assert status.state == TaskState.ESTOP and status.dac == (0, 0, 0) and not status.enabled
        assert "E-STOP" in widget_text(app, "#status")
        await pilot.press("f1", "f2")                     # back on, then make X stall while jogging
        await advance(pilot, app, client)
        client.card.inject("stall", axis=0)
        for _ in range(40):
            await pilot.press("right")
            await advance(pilot, app, client, 0.1)
            if client.status().state == TaskState.FAULT:
                break
        status = client.status()
        assert status.state == TaskState.FAULT and status.fault
        assert status.fault[:30] in widget_text(app, "#status")


async def test_mdi_moves_and_keeps_history(engine):
    client, app = engine
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up_and_home(pilot, app, client)
        await pilot.press("f5")
        for line in ("G1 X0.2 F12", "G1 Y0.1"):
            await pilot.press(*line, "enter")
            await app.workers.wait_for_complete()
            await pilot.pause()
            await until(pilot, app, client, lambda s: s.state == TaskState.IDLE and s.motion == "", 60)
        pos = client.status().commanded_pos
        assert pos[0] == pytest.approx(0.2, abs=1e-9) and pos[1] == pytest.approx(0.1, abs=1e-9)
        assert app.main.mdi_history == ["G1 X0.2 F12", "G1 Y0.1"]
        await pilot.press("up")                       # recall the last line
        assert app.screen.query_one("Input").value == "G1 Y0.1"
        assert "G1 G17 G90 G20 G54 F12" in widget_text(app, "#dro")   # the session's modal codes
        await pilot.press("ctrl+u", "G", "1", " ", "Q", "enter")       # a bad line: the reason, no motion
        await app.workers.wait_for_complete()
        await pilot.pause()
        assert str(app.screen.query_one("#problem").render()).strip() != ""

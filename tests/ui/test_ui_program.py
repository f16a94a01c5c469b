"""Pilot tests: load + verify shows a bad program's errors and R refuses; T steps; P holds, S resumes."""

from __future__ import annotations

import pytest
from ui_helpers import advance, load, log_text, make_app, power_up, widget_text
from ui_fakes import FakeEngineClient, fake_verifier

from console.engine.api import AutoState, TaskState
from console.ui.widgets.listing import ProgramListing

GOOD = "G0 X1 Y1\nG1 X2 Y1 F10\nG1 X2 Y2\nG1 X1 Y2\nG1 X1 Y1\nG0 Z0\n"
BAD = "G0 X1 Y1\nG1 X2 BAD\nG1 X2 Y2\nG1 BAD Y2\n"



async def run_good_program(pilot, app, client, tmp) -> None:
    """Power up and home, load the good program, press R and let it run half a second."""
    await power_up(pilot, app, client)
    await load(pilot, app, tmp / "good.nc")
    await advance(pilot, app, client)
    await pilot.press("r")
    await advance(pilot, app, client, 0.5)

@pytest.fixture
def setup(lc30a, tmp_path):
    client = FakeEngineClient(lc30a)
    (tmp_path / "good.nc").write_text(GOOD)
    (tmp_path / "bad.nc").write_text(BAD)
    return client, make_app(client, lc30a, verifier=fake_verifier), tmp_path


async def test_bad_program_shows_its_errors_and_r_refuses(setup):
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client)
        await load(pilot, app, tmp / "bad.nc")
        summary = widget_text(app, "#report-summary")
        assert "REFUSED" in summary and "2 error(s): line 2" in summary
        table = app.main.query_one("#report-errors")
        assert table.display and table.row_count == 2
        assert app.main.check_action("run", ()) is None      # shown disabled in the footer
        await pilot.press("r")
        assert not any(n == "run" for n, _a in client.commands)
        assert "Run: program not verified: 2 error(s): line 2" in log_text(app)
        assert not any(n == "program" for n, _a in client.commands)


async def test_selecting_an_error_jumps_to_its_line(setup):
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await load(pilot, app, tmp / "bad.nc")
        listing = app.main.query_one(ProgramListing)
        assert listing.selected_line == 2           # the first error is selected on load
        table = app.main.query_one("#report-errors")
        table.focus()
        await pilot.press("down", "enter")
        await pilot.pause()
        assert listing.selected_line == 4
        assert app.screen.focused is None           # arrows jog again


async def test_r_refuses_before_homing_and_runs_after(setup):
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client, home=False)
        await load(pilot, app, tmp / "good.nc")
        assert "VERIFIED" in widget_text(app, "#report-summary")
        await advance(pilot, app, client)
        await pilot.press("r")
        assert "not homed: X, Y, Z" in log_text(app)
        await pilot.press("H")
        await advance(pilot, app, client, 2.0)
        await pilot.press("r")
        await advance(pilot, app, client, 0.5)
        assert client.state == TaskState.AUTO
        await advance(pilot, app, client, 60.0)
        assert client.state == TaskState.IDLE
        assert "program_end" in log_text(app)


async def test_t_steps_one_block_per_press(setup):
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client)
        await load(pilot, app, tmp / "good.nc")
        await advance(pilot, app, client)
        listing = app.main.query_one(ProgramListing)
        for expected in (1, 2, 3):
            await pilot.press("t")
            await advance(pilot, app, client, 20.0)
            assert client.auto == AutoState.STEP_WAIT
            assert client.index == expected
            assert listing.exec_line == expected + 1     # the next block's line is shown


async def test_p_holds_and_s_resumes(setup):
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await run_good_program(pilot, app, client, tmp)
        assert app.main.check_action("resume", ()) is False   # not applicable: hidden
        await pilot.press("p")
        await advance(pilot, app, client, 0.1)
        held = client.pos.copy()
        await advance(pilot, app, client, 1.0)
        assert client.auto == AutoState.HELD and (client.pos == held).all()
        assert "AUTO:HELD" in widget_text(app, "#status")
        await pilot.press("s")
        await advance(pilot, app, client, 0.5)
        assert client.auto == AutoState.RUNNING and (client.pos != held).any()


async def test_esc_stops_the_program(setup):
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await run_good_program(pilot, app, client, tmp)
        await pilot.press("escape")
        await advance(pilot, app, client)
        assert client.state == TaskState.IDLE


async def test_missing_file_is_reported_not_raised(setup):
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await load(pilot, app, tmp / "nope.nc")
        assert "cannot read" in log_text(app)
        await pilot.press("r")
        assert "program not verified: cannot read" in log_text(app)


async def test_command_palette_lists_actions_with_reasons(setup):
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await advance(pilot, app, client)
        commands = {c.title: c.help for c in app.get_system_commands(app.main)}
        assert "Run" in commands and "disabled: no program loaded" in commands["Run"]
        assert "Jog X+" in commands and "E-stop" in commands


async def test_the_footer_is_rebuilt_only_when_a_key_changes_state(setup):
    """A running program changes line every block; the footer's keys stay as they are (a rebuild costs
    tens of ms of the UI thread: at a new line a second it starved the DRO on a loaded PC)."""
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await run_good_program(pilot, app, client, tmp)
        await pilot.pause(1.1)                          # a rebuild the run's start deferred has happened
        calls = []
        original = app.main.refresh_bindings
        app.main.refresh_bindings = lambda: (calls.append(client.status().line), original())[1]
        lines = set()
        while len(lines) < 3 and client.status().state == TaskState.AUTO and client.t < 120:
            await advance(pilot, app, client, 0.1)
            lines.add(client.status().line)
        assert client.status().state == TaskState.AUTO and len(lines) >= 3, lines
        assert calls == []
        await pilot.press("p")                          # hold: Pause goes, Resume comes
        await advance(pilot, app, client, 0.5)
        await pilot.pause(1.1)                          # rebuilt at most every FOOTER_MIN_S (1 s)
        assert client.status().auto_state == AutoState.HELD and len(calls) >= 1
        assert app.main.check_action("resume", ()) and not app.main.check_action("pause", ())

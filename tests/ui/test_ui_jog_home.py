"""Pilot tests: jog moves the DRO, one increment is exactly one step, homing sets the flags, F1, faults."""

from __future__ import annotations

import pytest
from ui_helpers import advance, log_text, make_app, power_up, widget_text
from ui_fakes import FakeEngineClient

from console.engine.api import TaskState


@pytest.fixture
def setup(lc30a):
    client = FakeEngineClient(lc30a)
    return client, make_app(client, lc30a)


async def test_continuous_jog_moves_the_dro(setup):
    client, app = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client, home=False)
        assert "   0.0000" in widget_text(app, "#dro")
        await pilot.press("right")
        await advance(pilot, app, client, 0.2)
        x = client.pos[0]
        assert x > 0
        assert f"{x:.4f}" in widget_text(app, "#dro")


async def test_key_repeats_renew_the_jog_and_it_stops_when_they_stop(setup, lc30a):
    client, app = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client, home=False)
        for _ in range(5):  # a held key: repeats every 0.1 s, inside the 0.25 s keep-alive
            await pilot.press("up")
            await advance(pilot, app, client, 0.1)
        assert [n for n, _a in client.commands].count("jog") == 5
        assert client.state == TaskState.JOG
        await advance(pilot, app, client, lc30a.jog_ttl_s + 0.05)
        stopped_at = client.pos[1]
        await advance(pilot, app, client, 0.5)
        assert client.pos[1] == stopped_at > 0
        assert client.state == TaskState.IDLE


async def test_incremental_jog_moves_exactly_one_step(setup):
    client, app = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client, home=False)
        await pilot.press("i")            # continuous -> 0.0001
        assert "jog 0.0001 in" in widget_text(app, "#dro")
        await pilot.press("pageup")
        await advance(pilot, app, client, 1.0)
        assert client.pos[2] == pytest.approx(0.0001, abs=1e-12)
        assert ("jog_increment", {"axis": "z", "step": 0.0001}) in client.commands
        await pilot.press("i", "i", "left")   # 0.01 in the minus direction
        await advance(pilot, app, client, 1.0)
        assert client.pos[0] == pytest.approx(-0.01, abs=1e-12)


async def test_jog_speed_keys_change_the_engine_jog_feed(setup):
    client, app = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client, home=False)
        await pilot.press("right_square_bracket")
        assert client.jog_feed == 18.0
        await pilot.press("left_square_bracket", "left_square_bracket")
        assert client.jog_feed == 6.0


async def test_homing_sets_the_homed_flags(setup):
    client, app = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client, home=False)
        assert "homed X-Y-Z-" in widget_text(app, "#status")
        await pilot.press("ctrl+home")
        await advance(pilot, app, client, 2.0)
        assert "homed X*Y*Z*" in widget_text(app, "#status")
        assert "switch to index" in log_text(app)


async def test_home_key_homes_the_selected_axis(setup):
    client, app = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client, home=False)
        await pilot.press("y", "home")
        await advance(pilot, app, client, 1.0)
        assert client.homed == [False, True, False]
        assert "homed X-Y*Z-" in widget_text(app, "#status")


async def test_jog_refused_with_reason_when_machine_off(setup):
    client, app = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await advance(pilot, app, client)
        await pilot.press("right")
        assert "E-stop is active" in log_text(app)
        assert not any(n == "jog" for n, _a in client.commands)


async def test_f1_zeroes_motion_and_shows_estop(setup):
    client, app = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client, home=False)
        await pilot.press("right")
        await advance(pilot, app, client, 0.1)
        await pilot.press("f1")
        await advance(pilot, app, client)
        held = client.pos.copy()
        await advance(pilot, app, client, 0.5)
        assert (client.pos == held).all()
        assert client.state == TaskState.ESTOP
        assert "E-STOP" in widget_text(app, "#status")


async def test_f1_and_f2_work_from_a_dialog(setup):
    client, app = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client, home=False)
        await pilot.press("f5")           # MDI dialog open, its Input focused
        await pilot.press("f2")
        assert client.state == TaskState.OFF
        await pilot.press("f1")
        assert client.state == TaskState.ESTOP


async def test_a_fault_shows_its_reason(setup):
    client, app = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client, home=False)
        client.inject_fault("following error X 0.0512 > 0.0500")
        await advance(pilot, app, client)
        status = widget_text(app, "#status")
        assert "FAULT" in status and "following error X 0.0512" in status
        await pilot.press("f3")
        await advance(pilot, app, client)
        assert client.state == TaskState.OFF


async def test_feed_override_keys(setup):
    client, app = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client, home=False)
        await pilot.press("5")
        assert client.feed_override == 0.5
        await advance(pilot, app, client)
        await pilot.press("grave_accent")
        assert client.feed_override == 0.0
        await pilot.press("0")
        await advance(pilot, app, client)
        await pilot.press("equals_sign")
        await advance(pilot, app, client)
        await pilot.press("equals_sign")
        assert client.feed_override == 1.2
        assert "FO 110%" in widget_text(app, "#status")


async def test_dro_toggles_and_preview_views(setup):
    client, app = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client, home=False)
        client.offset[:] = (1.0, 0.0, 0.0)
        client.pos[:] = (3.0, 0.0, 0.0)
        await advance(pilot, app, client)
        dro = widget_text(app, "#dro")
        assert "WORK ACT" in dro and dro.index("2.0000") < dro.index("3.0000")   # work leads
        await pilot.press("number_sign")
        dro = widget_text(app, "#dro")
        assert "MACH ACT" in dro and dro.index("3.0000") < dro.index("2.0000")
        await pilot.press("at")
        assert "MACH CMD" in widget_text(app, "#dro")
        assert app.main.query_one("#preview").view == "XY"
        await pilot.press("v")
        assert app.main.query_one("#preview").view == "XZ"
        await pilot.press("v", "v")
        assert app.main.query_one("#preview").view == "XY"


async def test_f9_opens_calibration(setup):
    client, app = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client, home=False)
        await pilot.press("f9")
        await pilot.pause()
        # the screen itself, not a log line saying it could not open (that passed before whatever F9 did)
        assert type(app.screen).__name__ == "CalibrateScreen"
        assert "calibration not available" not in log_text(app)
        assert app.screen.query_one("#cal-list").option_count >= 5          # the wizards are listed
        await pilot.press("f1")                      # E-stop works on that screen too
        assert client.state == TaskState.ESTOP


async def test_touch_off_sets_the_selected_axis(setup):
    client, app = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client, home=False)
        client.pos[:] = (0.0, 2.0, 0.0)
        await pilot.press("y", "end")
        await pilot.press("backspace", "1", ".", "5", "enter")
        await advance(pilot, app, client)
        assert ("touch_off", {"axis": "y", "value": 1.5}) in client.commands
        assert "1.5000" in widget_text(app, "#dro")


async def test_a_held_refused_key_says_why_once_not_thirty_times_a_second(setup):
    client, app = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await advance(pilot, app, client)
        for _ in range(15):                               # an arrow held for half a second: key repeats
            await pilot.press("right")
        assert log_text(app).count("E-stop is active") == 1
        await pilot.press("left")                         # another key: its own reason
        assert "Jog X-: E-stop is active" in log_text(app)
        await pilot.pause(1.1)
        await pilot.press("right")                        # pressed again later: said again
        assert log_text(app).count("Jog X+: E-stop is active") == 2

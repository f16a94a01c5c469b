"""Pilot tests of issue 14's defects and friction points on the fake engine (deterministic, no clocks)."""

from __future__ import annotations

import json

import pytest
from test_ui_program import BAD, GOOD, run_good_program
from ui_helpers import advance, load, log_text, make_app, power_up, widget_text
from ui_fakes import FakeEngineClient, fake_verifier

from console.engine.api import Event, TaskState
from console.profile.user_dir import user_file


def rendered_text(renderable) -> str:
    from rich.console import Console
    console = Console(width=160, record=True, file=open("/dev/null", "w"))
    console.print(renderable)
    return console.export_text()


@pytest.fixture
def setup(lc30a, tmp_path):
    client = FakeEngineClient(lc30a)
    (tmp_path / "good.nc").write_text(GOOD)
    (tmp_path / "bad.nc").write_text(BAD)
    return client, make_app(client, lc30a, verifier=fake_verifier, start_dir=str(tmp_path)), tmp_path


async def test_ctrl_q_asks_while_a_program_runs(setup):
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await run_good_program(pilot, app, client, tmp)
        await pilot.press("ctrl+q")
        await pilot.pause()
        assert type(app.screen).__name__ == "ConfirmScreen" and app.is_running
        await pilot.press("n")                        # stay: the program goes on
        await pilot.pause()
        assert app.screen is app.main and client.state == TaskState.AUTO
        await pilot.press("ctrl+q", "y")
        await pilot.pause()
        assert ("abort", {}) in client.commands


async def test_ctrl_q_quits_at_once_when_idle(setup):
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client, home=False)
        await pilot.press("ctrl+q")
        await pilot.pause()
        assert app.return_code == 0                   # exited, no question asked


async def test_tab_shows_the_focus_and_esc_gives_the_arrows_back(setup):
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client, home=False)
        await load(pilot, app, tmp / "bad.nc")
        await pilot.press("tab")
        await pilot.pause()
        assert app.screen.focused is not None and app.screen.focused.id == "report-errors"
        assert "error table has the keys" in log_text(app)
        await pilot.press("escape")
        await pilot.pause()
        assert app.screen.focused is None and "arrows jog" in log_text(app)
        await pilot.press("right")
        await advance(pilot, app, client, 0.1)
        assert client.commands[-1][0] == "jog" and client.pos[0] > 0


async def test_mdi_reads_decimal_points_and_shows_its_dialect(setup, lc30a):
    """Defect 5: programs may be rs274d (implied decimals); the MDI placeholder line moves X 1 in, not 0.001."""
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client)
        await pilot.press("f5")
        await pilot.pause()
        assert "ngc dialect" in str(app.screen.query_one("Label").render())
        await pilot.press(*"G1 X1 F10", "enter")
        await app.workers.wait_for_complete()
        await pilot.pause()
        mdi = [a for n, a in client.commands if n == "mdi_blocks"]
        assert mdi and mdi[-1]["blocks"][-1]["end"][0] == pytest.approx(1.0)


async def test_a_refused_program_does_not_show_the_previous_block_count(setup):
    """Defect 6: the status line's blk n/N is the loaded program's, never the one before it."""
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client)
        await load(pilot, app, tmp / "good.nc")
        await advance(pilot, app, client)
        assert "blk 0/6" in widget_text(app, "#status")
        await load(pilot, app, tmp / "bad.nc")
        await advance(pilot, app, client, 0.02)
        status = widget_text(app, "#status")
        assert "bad.nc" in status and "blk 0/6" not in status


async def test_80x24_shows_the_error_table_whole_prompts_and_a_clean_footer(setup):
    """Defect 7."""
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client, home=False)
        await load(pilot, app, tmp / "bad.nc")
        table = app.main.query_one("#report-errors")
        assert table.row_count == 2
        screen = app.screen.region
        assert table.region.height >= 3 and screen.contains_region(table.region)   # header + both rows
        footer = app.main.query_one("Footer")
        assert "palette" not in "".join(str(w.render()) for w in footer.query("*"))
        await pilot.press("end")
        await pilot.pause()
        for label in app.screen.query("Label"):
            text = str(label.render()).rstrip()
            assert label.region.width >= len(text), text      # nothing cut at the dialog's edge


async def test_help_lists_every_key_by_its_printed_name_grouped(setup):
    client, app, tmp = setup
    async with app.run_test(size=(160, 48)) as pilot:
        await pilot.press("question_mark")
        await pilot.pause()
        assert type(app.screen).__name__ == "HelpScreen"
        text = rendered_text(app.screen.table)
        for name in ("Ctrl-Home", "= or +", "`", "PgUp", "Shift-\u2190", "Esc", "[", "#", "@", "F9"):
            assert name in text, name
        for raw in ("equals_sign", "grave_accent", "left_square_bracket", "ctrl+home"):
            assert raw not in text
        for group in ("Machine", "Homing and jog", "Program", "Feed override", "Dialogs", "View"):
            assert group in text
        now = str(app.screen.query_one("#help-loop-now").render())      # the overrun counter with its figures
        assert "no late sample in" in now and "within the following-error limit" in now
        await pilot.press("escape")
        await pilot.pause()
        assert app.screen is app.main


async def test_palette_names_keys_as_printed_and_lists_quit_once(setup):
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        commands = list(app.get_system_commands(app.main))
        titles = [c.title for c in commands]
        assert titles.count("Quit") == 1
        helps = {c.title: c.help for c in commands}
        assert helps["Feed +10%"].startswith("key = or +") and helps["Feed 0%"].startswith("key `")


async def test_messages_on_machine_on_and_f3_during_estop(setup):
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await advance(pilot, app, client)
        await pilot.press("f3")
        assert "E-stop is latched: F1 resets it" in log_text(app)
        await power_up(pilot, app, client, home=False)
        assert "machine on" in log_text(app).splitlines()[-1]


async def test_a_jog_into_the_soft_limit_says_so_once(setup, lc30a):
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client)            # homed: Y and Z sit at their soft max (not news)
        client.pos[0] = lc30a.axes["x"].soft_max - 0.01
        await advance(pilot, app, client)
        for _ in range(10):
            await pilot.press("right")
            client.pos[0] = min(client.pos[0], lc30a.axes["x"].soft_max)
            await advance(pilot, app, client, 0.1)
        log = log_text(app)
        assert log.count("X jog stopped at the soft limit") == 1
        assert "Y jog stopped" not in log and "Z jog stopped" not in log


async def test_homing_reports_end_in_one_line(setup):
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client)
        await advance(pilot, app, client, 0.1)
        last = log_text(app).splitlines()[-1]
        assert last.startswith("homing done (X Y Z homed)") and last.count("switch to index") == 3


async def test_m6_shows_the_tool_and_comment_and_cycle_start_goes_on(setup):
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await run_good_program(pilot, app, client, tmp)
        await pilot.press("p")
        client._events.append(Event("message", client.t, "tool change to T3 (line 4)",
                                    {"line": 4, "tool": 3, "comment": "1/4 in end mill"}))
        await advance(pilot, app, client)
        assert type(app.screen).__name__ == "ToolChangeScreen"
        text = " ".join(str(label.render()) for label in app.screen.query("Label"))
        assert "T3" in text and "1/4 in end mill" in text
        await pilot.press("r")
        await pilot.pause()
        assert app.screen is app.main and client.commands[-1][0] == "resume"


async def test_work_offsets_and_the_last_program_survive_a_restart_homed_does_not(setup, lc30a):
    client, app, tmp = setup
    async with app.run_test(size=(80, 24)) as pilot:
        await power_up(pilot, app, client)
        await pilot.press("i", "i", "i", "i", "right")     # X +0.1
        await advance(pilot, app, client, 1.0)
        await pilot.press("end", "enter")               # touch off X = 0
        await advance(pilot, app, client)
        await load(pilot, app, tmp / "good.nc")
        await advance(pilot, app, client)
    offset_x = client.offset[0]
    stored = json.loads(user_file(lc30a.name, "state.json").read_text())
    assert stored["work_offset"][0] == pytest.approx(offset_x) and "homed" not in stored
    assert stored["last_program"] == str(tmp / "good.nc")
    again = FakeEngineClient(lc30a)
    app2 = make_app(again, lc30a, verifier=fake_verifier)
    async with app2.run_test(size=(80, 24)) as pilot:
        await pilot.pause()
        await app2.workers.wait_for_complete()            # on_mount reopened the last program
        await pilot.pause()
        await power_up(pilot, app2, again, home=False)
        await advance(pilot, app2, again)
        assert again.offset[0] == pytest.approx(offset_x)
        assert again.homed == [False, False, False]
        assert app2.main.program.path == str(tmp / "good.nc")


async def test_a_binary_file_is_refused_in_one_line(setup, tmp_path):
    client, app, tmp = setup
    binary = tmp_path / "tool.bin"
    binary.write_bytes(b"\x7fELF\x00\x01\x02" * 100)
    async with app.run_test(size=(80, 24)) as pilot:
        await load(pilot, app, binary)
        assert log_text(app).splitlines()[-1] == f"not a program: {binary} is a binary file"
        assert app.main.program.phase == "failed"


async def test_open_browses_into_a_directory_and_lists_recent_files(setup):
    client, app, tmp = setup
    sub = tmp / "parts"
    sub.mkdir()
    (sub / "bracket.nc").write_text(GOOD)
    async with app.run_test(size=(80, 24)) as pilot:
        await load(pilot, app, tmp / "good.nc")
        await pilot.press("o")
        await pilot.pause()
        assert str(tmp / "good.nc") in [str(o.id) for o in app.screen.query_one("#recent").options]
        assert app.screen.focused is app.screen.query_one("#path")   # typing goes to the path field
        await pilot.press("ctrl+u", *str(sub), "enter")
        await pilot.pause()
        assert type(app.screen).__name__ == "OpenFileScreen"       # not "not a file"
        assert str(app.screen.query_one("#tree").path) == str(sub)
        assert str(app.screen.query_one("#problem").render()).strip() == ""

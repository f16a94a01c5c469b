"""Snapshot tests of the main screens, fed from a frozen fake status (update: --snapshot-update)."""

from __future__ import annotations

from pathlib import Path

from ui_helpers import make_app
from ui_fakes import fake_verifier, frozen_client

DATA = Path(__file__).parent / "data"


def frozen_app(lc30a, program: str | None):
    client = frozen_client(lc30a)
    app = make_app(client, lc30a, verifier=fake_verifier, start_dir=str(DATA))
    return client, app, (str(DATA / program) if program else None)


def before(app, client, path, index=2):
    async def run(pilot):
        if path:
            app.main.load_program(path)
            await app.workers.wait_for_complete()
            await pilot.pause()
            client.index = index
        app.main.poll_engine()
        app.main.poll_engine()
        await pilot.pause()
    return run


def test_main_screen_running_80x24(snap_compare, lc30a):
    client, app, path = frozen_app(lc30a, "square.nc")
    assert snap_compare(app, terminal_size=(80, 24), run_before=before(app, client, path))


def test_main_screen_running_160x48(snap_compare, lc30a):
    client, app, path = frozen_app(lc30a, "square.nc")
    assert snap_compare(app, terminal_size=(160, 48), run_before=before(app, client, path))


def test_verify_report_with_errors_80x24(snap_compare, lc30a):
    client, app, path = frozen_app(lc30a, "bad.nc")
    assert snap_compare(app, terminal_size=(80, 24), run_before=before(app, client, path))


def test_mdi_dialog_80x24(snap_compare, lc30a):
    client, app, _ = frozen_app(lc30a, None)
    client.state = client.state.IDLE

    async def run(pilot):
        app.main.poll_engine()
        await pilot.press("f5")
        await pilot.pause()
        app.screen.query_one("Input").cursor_blink = False   # a blinking cursor is not a picture
        await pilot.press("g", "0")
        await pilot.pause()
    assert snap_compare(app, terminal_size=(80, 24), run_before=run)

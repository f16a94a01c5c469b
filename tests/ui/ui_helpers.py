"""UI test helpers: the app on a SyncLink (time passes only when a test says so), keys and screen text."""

from __future__ import annotations

from console.ui.app import MillApp
from console.ui.link import SyncLink


def make_app(client, profile, **kwargs) -> MillApp:
    kwargs.setdefault("verify_in_process", False)
    kwargs.setdefault("predict", False)        # a test that wants the prediction asks for it
    return MillApp(SyncLink(client), profile, poll=False, **kwargs)


async def advance(pilot, app: MillApp, client, seconds: float = 0.0) -> None:
    """Let engine time pass, then let the screen read the new status."""
    if seconds:
        client.sleep(seconds)
    app.main.poll_engine()
    await pilot.pause()


def log_text(app: MillApp) -> str:
    from textual.widgets import RichLog
    log = app.main.query_one(RichLog)
    return "\n".join(strip.text for strip in log.lines)


def widget_text(app: MillApp, selector: str) -> str:
    return str(app.main.query_one(selector).render())


async def power_up(pilot, app: MillApp, client, home: bool = True) -> None:
    """F1 (E-stop reset), F2 (machine on), and home all with H."""
    await pilot.press("f1")
    await advance(pilot, app, client)
    await pilot.press("f2")
    await advance(pilot, app, client)
    if home:
        await pilot.press("H")
        await advance(pilot, app, client, 2.0)


async def load(pilot, app: MillApp, path) -> None:
    app.main.load_program(str(path))
    await app.workers.wait_for_complete()
    await pilot.pause()
    await pilot.pause()

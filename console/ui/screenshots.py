"""Refresh the README's console screenshots: `python -m console.ui.screenshots [OUT_DIR]`.

Runs the real console headless on the in-process engine (virtual clock, the
simulated mill): homes, touches off Z, verifies fig3_10_logo.nc, lets the
prediction finish, runs into the program and saves Textual's SVG screenshots
at 80x24 and 160x48, plus the help screen.
"""

from __future__ import annotations

import asyncio
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PROGRAM = ROOT / "tests" / "data" / "fig3_10_logo.nc"
OUT = ROOT / "docs" / "screenshots"


async def _settle(app, client, seconds: float = 0.0) -> None:
    if seconds:
        client.sleep(seconds)
    app.main.poll_engine()
    await asyncio.sleep(0.05)


async def _shoot(size: tuple[int, int], out: Path, help_too: bool) -> list[Path]:
    from console.engine import connect
    from console.engine.api import AutoState, TaskState
    from console.profile import load_profile
    from console.ui.app import MillApp
    from console.ui.link import SyncLink

    profile = load_profile("lc30a")
    client = connect(profile, "sim", virtual=True)
    app = MillApp(SyncLink(client), profile, poll=False, persist=False, verify_in_process=True)
    written = []
    try:
        async with app.run_test(size=size) as pilot:
            await pilot.press("f1", "f2", "H")
            client.wait_until(lambda s: all(s.homed) and s.state == TaskState.IDLE, 300, 0.25)
            await _settle(app, client)
            await pilot.press("z", "i", "i", "i", "i")
            for _ in range(10):
                await pilot.press("pagedown")
                client.wait_until(lambda s: s.state == TaskState.IDLE, 10, 0.05)
            await pilot.press("c", "end", "enter")
            await _settle(app, client, 0.1)
            app.main.load_program(str(PROGRAM))
            await app.workers.wait_for_complete()
            await _settle(app, client)
            await app.workers.wait_for_complete()           # the prediction
            await pilot.pause()
            await pilot.press("r")
            for _ in range(300):
                await _settle(app, client, 0.1)
                status = client.status()
                if status.auto_state == AutoState.STOPPED:
                    await pilot.press("s")
                if status.line >= 9:
                    break
            await pilot.pause()
            name = f"console_{size[0]}x{size[1]}.svg"
            app.save_screenshot(name, str(out))
            written.append(out / name)
            if help_too:
                await pilot.press("question_mark")
                await pilot.pause()
                app.save_screenshot(f"help_{size[0]}x{size[1]}.svg", str(out))
                written.append(out / f"help_{size[0]}x{size[1]}.svg")
    finally:
        client.close()
    return written


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else OUT
    out.mkdir(parents=True, exist_ok=True)
    for size, help_too in (((160, 48), False), ((80, 24), True)):
        for path in asyncio.run(_shoot(size, out, help_too)):
            print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

"""The dialogs the main screen opens and what their answers do: open, MDI, touch off, calibrate, help, M6."""

from __future__ import annotations


def open_program(screen) -> None:
    from console.ui.screens.open_file import OpenFileScreen

    def chosen(path: str | None) -> None:
        if path:
            screen.load_program(path)
    start = screen.program.path or screen.app.start_dir
    screen.app.push_screen(OpenFileScreen(start, screen.session.state.recent), chosen)


def mdi(screen) -> None:
    from console.ui.screens.mdi import MdiScreen
    screen.app.push_screen(MdiScreen(screen))


def touch_off(screen) -> None:
    from console.ui.screens.touch_off import TouchOffScreen

    def chosen(value: float | None) -> None:
        if value is not None:
            screen.machine.touch_off(value)
            screen.mdi_session = None  # MDI restarts from the new offset
    screen.app.push_screen(TouchOffScreen(screen.jog.axis, screen.profile.unit_name), chosen)


def calibrate(screen) -> bool:
    """True when the Calibrate screen opened (the main screen puts its own settings back on return)."""
    try:
        from console.ui.calibrate import CalibrateScreen
    except Exception as exc:  # broken: say so, never crash
        screen.say(f"calibration not available: {type(exc).__name__}: {exc}", "warning")
        return False
    screen.app.push_screen(CalibrateScreen(screen.link.shared_client(), screen.profile))
    return True


def latency_test(screen) -> None:
    from console.ui.screens.latency import LatencyScreen
    screen.app.push_screen(LatencyScreen(screen))


def help_keys(screen) -> None:
    from console.ui.screens.help import HelpScreen
    screen.app.push_screen(HelpScreen(screen.app.all_bindings(), screen.notes.meaning(screen.status)))


def tool_change(screen, event) -> None:
    """M6: the program waits; the dialog names the tool and its comment, cycle start goes on."""
    from console.ui.screens.tool_change import ToolChangeScreen
    tool, comment = event.data.get("tool"), event.data.get("comment", "")
    screen.say(f"tool change: T{tool} {comment}".rstrip() + " - R or S continues", "warning")

    def done(go: bool | None) -> None:
        if go:
            screen.link.send("resume")
    screen.app.push_screen(ToolChangeScreen(tool, comment, event.data.get("line", 0)), done)

"""Key bindings of the main screen, LinuxCNC AXIS style; ids allow a keymap to override them."""

from __future__ import annotations

from textual.binding import Binding

from console.ui.jog_settings import OVERRIDE_KEYS

_JOG = [("left", "x", -1), ("right", "x", 1), ("up", "y", 1), ("down", "y", -1),
        ("pageup", "z", 1), ("pagedown", "z", -1)]


def main_bindings() -> list[Binding]:
    keys = [
        # F1/F2 are priority bindings on the app (every screen); listed here first so the footer leads with them
        Binding("f1", "app.estop_toggle", "E-stop", id="estop_footer"),
        Binding("f2", "app.machine_toggle", "On/Off", id="machine_footer"),
        Binding("f3", "reset_fault", "Reset", id="reset"),
        Binding("question_mark", "help", "Help", key_display="?", id="help"),
        Binding("H", "home_all", "Home", key_display="H", id="home_all_alt"),
        Binding("o", "open_program", "Open", id="open"),
        Binding("ctrl+r", "reload_program", "Reload", key_display="^R", id="reload"),
        Binding("r", "run", "Run", id="run"),
        Binding("t", "step", "Step", id="step"),
        Binding("p", "pause", "Pause", id="pause"),
        Binding("s", "resume", "Resume", id="resume"),
        Binding("escape", "stop", "Stop", id="stop"),
        Binding("f5", "mdi", "MDI", id="mdi"),
        Binding("ctrl+home", "home_all", "Home all", show=False, id="home_all"),
        Binding("home", "home_selected", "Home axis", show=False, id="home_axis"),
        Binding("end", "touch_off", "Touch off", show=False, id="touch_off"),
        Binding("e", "predict", "Predict", show=False, id="predict"),
        Binding("i", "cycle_increment", "Incr", show=False, id="increment"),
        Binding("c", "continuous", "Continuous", show=False, id="continuous"),
        Binding("left_square_bracket", "jog_slower", "Jog slower", show=False, id="jog_slower"),
        Binding("right_square_bracket", "jog_faster", "Jog faster", show=False, id="jog_faster"),
        Binding("v", "cycle_view", "View", show=False, id="view"),
        Binding("number_sign", "toggle_coords", "Work/mach", show=False, id="coords"),
        Binding("at", "toggle_commanded", "Act/cmd", show=False, id="commanded"),
        Binding("equals_sign,plus", "override_up", "Feed +10%", show=False, id="override_up"),
        Binding("minus", "override_down", "Feed -10%", show=False, id="override_down"),
        Binding("f9", "calibrate", "Calibrate", show=False, id="calibrate"),
        Binding("l", "latency", "Latency: loop figures, latency test", show=False, id="latency"),
    ]
    for axis in "xyz":
        keys.append(Binding(axis, f"select_axis('{axis}')", f"Select {axis.upper()}", show=False,
                            id=f"select_{axis}"))
    for key, axis, direction in _JOG:
        keys.append(Binding(key, f"jog('{axis}', {direction})", f"Jog {axis.upper()}{'+' if direction > 0 else '-'}",
                            show=False, id=f"jog_{key}"))
        keys.append(Binding(f"shift+{key}", f"jog_rapid('{axis}', {direction})",
                            f"Rapid jog {axis.upper()}{'+' if direction > 0 else '-'}", show=False,
                            id=f"rapid_{key}"))
    for key, value in OVERRIDE_KEYS.items():
        keys.append(Binding(key, f"feed_override({value})", f"Feed {value * 100:.0f}%", show=False,
                            id=f"override_{key}"))
    return keys


def by_key(bindings) -> dict[str, list[Binding]]:
    """Each key (a binding's comma list split) -> the bindings on it: what a refused key says."""
    out: dict[str, list[Binding]] = {}
    for binding in bindings:
        for key in binding.key.split(","):
            out.setdefault(key.strip(), []).append(binding)
    return out

"""Keys as printed on the keyboard (Textual's names -> `Ctrl-Home`, `=`, `` ` ``) and the help groups."""

from __future__ import annotations

_NAMES = {
    "escape": "Esc", "pageup": "PgUp", "pagedown": "PgDn", "home": "Home", "end": "End", "enter": "Enter",
    "left": "\u2190", "right": "\u2192", "up": "\u2191", "down": "\u2193", "tab": "Tab",
    "equals_sign": "=", "plus": "+", "minus": "-", "grave_accent": "`", "question_mark": "?",
    "left_square_bracket": "[", "right_square_bracket": "]", "number_sign": "#", "at": "@",
}
_MODIFIERS = {"ctrl": "Ctrl", "shift": "Shift", "alt": "Alt"}

# Help groups, in the order shown; an action not listed falls in "Other".
GROUPS = (
    ("Machine", ("estop_toggle", "machine_toggle", "reset_fault", "request_quit", "remote_toggle")),
    ("Homing and jog", ("home_all", "home_selected", "select_axis", "jog", "jog_rapid", "cycle_increment",
                        "continuous", "jog_slower", "jog_faster", "touch_off")),
    ("Program", ("open_program", "reload_program", "predict", "run", "step", "pause", "resume", "stop")),
    ("Feed override", ("override_up", "override_down", "feed_override")),
    ("Dialogs", ("mdi", "calibrate", "latency", "help", "command_palette")),
    ("View", ("cycle_view", "toggle_coords", "toggle_commanded")),
)


def printed_key(key: str) -> str:
    """One Textual key (or a comma list of alternatives) as the machinist reads it on the keycap."""
    return " or ".join(_one(k.strip()) for k in key.split(","))


def _one(key: str) -> str:
    parts = key.split("+")
    *mods, base = parts
    if len(base) == 1 and base.isalpha():
        name = base.upper()
        if base.isupper():
            mods = mods + ["shift"]
    elif base.startswith("f") and base[1:].isdigit():
        name = base.upper()
    else:
        name = _NAMES.get(base, base)
    return "-".join([_MODIFIERS.get(m, m.title()) for m in mods] + [name])


def group_of(action: str) -> str:
    name = action.split("(")[0].removeprefix("app.")
    for group, actions in GROUPS:
        if name in actions:
            return group
    return "Other"


def help_rows(bindings) -> list[tuple[str, list[tuple[str, str]]]]:
    """[(group, [(printed keys, description)])]: keys doing the same thing share one row."""
    rows: dict[str, dict[str, list[str]]] = {}
    for binding in bindings:
        group = group_of(binding.action)
        keys = rows.setdefault(group, {}).setdefault(binding.description, [])
        printed = printed_key(binding.key)
        if printed not in keys:
            keys.append(printed)
    order = [g for g, _a in GROUPS] + ["Other"]
    return [(g, [(", ".join(k), d) for d, k in rows[g].items()]) for g in order if g in rows]

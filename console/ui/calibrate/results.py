"""Wizard results for the screen: nested dicts flattened to table rows, and the plots each wizard has."""

from __future__ import annotations

from typing import Any

import numpy as np

from console.calibration.textplot import plot_lines


def rows(result: dict[str, Any], prefix: str = "") -> list[tuple[str, str]]:
    """[(dotted key, value text)], lists of numbers shortened."""
    out: list[tuple[str, str]] = []
    for key, value in result.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.extend(rows(value, name + "."))
        elif isinstance(value, list):
            if value and isinstance(value[0], dict):
                for i, item in enumerate(value):
                    out.append((f"{name}[{i}]", ", ".join(f"{k} {_fmt(v)}" for k, v in item.items())))
            else:
                out.append((name, f"{len(value)} rows" if len(value) > 6 else ", ".join(_fmt(v) for v in value)))
        else:
            out.append((name, _fmt(value)))
    return out


def _fmt(value) -> str:
    if isinstance(value, (float, np.floating)):
        return f"{float(value):.6g}"
    if isinstance(value, list):
        return "[" + ", ".join(_fmt(v) for v in value) + "]"
    return str(value)


def plots(wizard, width: int = 60) -> list[str]:
    """The text plots that go with a wizard's results ([] when it has none yet)."""
    name = wizard.name
    lines: list[str] = []
    if name == "pid":
        for axis in wizard.designs:
            lines += [f"{axis.upper()} Bode"] + wizard.bode_text(axis, width) + wizard.step_text(axis, width)
    elif name == "pitch" and wizard.err_before is not None:
        lines += wizard.error_plots(width, height=10)
    elif name == "tau":
        for axis, traces in wizard.traces.items():
            if traces:
                t, pos = traces[len(traces) // 2]
                speed = np.gradient(pos, t)
                lines += [f"{axis.upper()} step response (speed, counts/s)"]
                lines += plot_lines(t - t[0], {"speed": speed}, width=width, height=8, x_label="s", y_label="speed")
    elif name == "backlash" and wizard.samples:
        lines += plot_lines(list(range(1, len(wizard.samples) + 1)), {"backlash": wizard.samples}, width=width,
                            height=6, x_label="reversal", y_label=wizard.profile.unit_name)
    return lines

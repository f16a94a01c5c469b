"""Wizard results for the screen: named rows with units (no raw keys), and the plots each wizard has."""

from __future__ import annotations

from typing import Any

import numpy as np

from console.calibration.textplot import plot_lines

# last key -> (name, unit); "{u}" is the profile's length unit. A key not listed keeps its words.
FIELDS = {
    "backlash": ("backlash", "{u}"), "spread": ("spread of the readings", "{u}"), "samples": ("readings", ""),
    "residual": ("residual with compensation", "{u}"), "mean": ("mean reading", "{u}"),
    "found_gap": ("gap found by reversing", "{u}"), "search_limit": ("search limit", "{u}"),
    "values": ("readings", "{u}"), "counted": ("raw counts to first motion", "{u}"),
    "residuals": ("residual per pair", "{u}"),
    "tau_s": ("time constant tau_m", "s"), "tau_spread_s": ("tau spread over the steps", "s"),
    "km_rad_per_s_per_v": ("drive gain Km", "rad/s/V"), "kt_per_s": ("open-loop gain Kt", "1/s"),
    "friction_v": ("friction deadband", "V"), "linear_steps": ("first-order steps", ""),
    "sim_tau_s": ("simulated tau (true)", "s"), "tau_error_pct": ("tau error", "%"),
    "sim_kt_per_s": ("simulated Kt (true)", "1/s"), "kt_error_pct": ("Kt error", "%"),
    "sim_friction_v": ("simulated friction (true)", "V"),
    "kp": ("Kp", ""), "ki": ("Ki", ""), "kd_s": ("Kd", "s"), "ff1_dac_per_count_per_s": ("FF1", "DAC/(count/s)"),
    "crossover_rad_s": ("crossover (asymptotic)", "rad/s"), "crossover_exact_rad_s": ("crossover (exact)", "rad/s"),
    "bandwidth_hz": ("bandwidth", "Hz"), "recommended_sample_hz": ("recommended sample rate", "Hz"),
    "compensated_crossover_rad_s": ("crossover with PD", "rad/s"), "phase_margin_deg": ("phase margin", "deg"),
    "closed_loop_bandwidth_hz": ("closed-loop bandwidth", "Hz"), "current_sample_hz": ("sample rate now", "Hz"),
    "model": ("designed from", ""), "step_rms_diff": ("step: measured vs predicted rms", "{u}"),
    "step_overshoot_measured": ("step overshoot measured", "{u}"),
    "step_overshoot_predicted": ("step overshoot predicted", "{u}"),
    "feed_per_min": ("feed", "{u}/min"), "target_gain_per_s": ("target velocity gain", "1/s"),
    "gain_before_per_s": ("velocity gain before", "1/s"), "gain_after_per_s": ("velocity gain after", "1/s"),
    "mismatch_before_pct": ("gain mismatch before", "%"), "mismatch_after_pct": ("gain mismatch after", "%"),
    "gain_factor": ("gain factor", ""), "line45_max": ("45-degree line, worst", "{u}"),
    "circle_max": ("circle, worst", "{u}"),
    "points": ("map points", ""), "spacing": ("spacing", "{u}"), "peak_error_before": ("peak error without map", "{u}"),
    "peak_error_after": ("peak error with map", "{u}"), "reduction": ("reduction", "x"), "pitch_map": ("map", ""),
    "direction_ok": ("direction right", ""), "counts_per_unit": ("counts per unit measured", "1/{u}"),
    "profile_counts_per_unit": ("counts per unit (profile)", "1/{u}"), "error_pct": ("error", "%"),
    "release_to_index": ("index after switch release", "{u}"), "rev": ("motor revolution", "{u}"),
    "margin_rev": ("margin", "rev"), "repeat_spread": ("repeatability", "{u}"), "ok": ("margin good", ""),
    "advice": ("advice", ""), "sim_release_to_index": ("simulated (true)", "{u}"),
    "plane": ("plane", ""), "radius": ("radius", "{u}"), "circularity": ("circularity", "{u}"),
    "reversal_spike": ("reversal spike", "{u}"), "servo_mismatch_ms": ("servo mismatch", "ms"),
    "squareness": ("squareness", "um/m"), "scale_mismatch": ("scale mismatch", "ppm"), "source": ("recorded from", ""),
    "axis": ("axis", ""),
}
AXIS_KEYS = ("x", "y", "z")
SKIP = {"steps", "contour_error", "profile", "stages", "sim_check"}   # shown as plots or elsewhere


def rows(result: dict[str, Any], unit: str = "in", prefix: str = "") -> list[tuple[str, str]]:
    """[(name, value with unit)]: an axis key prefixes its entries ("X time constant tau_m (s)")."""
    out: list[tuple[str, str]] = []
    for key, value in result.items():
        if key in SKIP:
            continue
        if isinstance(value, dict):
            out.extend(_nested(key, value, unit, prefix))
            continue
        out.append((f"{prefix}{_name(key, unit)}", _value(value)))
    return out


def _nested(key: str, value: dict, unit: str, prefix: str) -> list[tuple[str, str]]:
    if key in AXIS_KEYS:                                       # {"x": {...}}: the axis names its rows
        return rows(value, unit, f"{prefix}{key.upper()} ")
    if value and all(k in AXIS_KEYS and not isinstance(v, dict) for k, v in value.items()):
        name = _name(key, unit)                                # {"backlash": {"x": 0.004, ...}}
        return [(f"{prefix}{a.upper()} {name}", _value(v)) for a, v in value.items()]
    return rows(value, unit, f"{prefix}{_name(key, unit)}: ")


def _name(key: str, unit: str) -> str:
    name, u = FIELDS.get(key, (key.replace("_", " "), ""))
    u = u.format(u=unit)
    return f"{name} ({u})" if u else name


def _value(value) -> str:
    if value is None:
        return "not measured"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (float, np.floating)):
        return f"{float(value):.6g}"
    if isinstance(value, list):
        if len(value) > 6:
            return f"{len(value)} rows"
        return ", ".join(_value(v) for v in value)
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
    elif name == "ballbar" and wizard.runs:
        lines += [f"{f}: {v}   fix: {fix}" for f, v, fix in wizard.findings()] + wizard.polar_text(width + 1, 25)
    return lines

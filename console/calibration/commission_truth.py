"""On the simulated card only: what commissioning found beside the plant's true values, and the error of each."""

from __future__ import annotations

from typing import Any


def truth_table(commission) -> dict[str, Any]:
    """{quantity: {"true", "measured", "error", "unit"}}; empty on a real card (no truth to compare with)."""
    profile = commission.profile
    if profile.sim is None or commission.client.status().card != "sim":
        return {}
    out: dict[str, Any] = {}
    w = commission.wizards
    if "tau" in w:
        for axis, entry in w["tau"].result().items():
            if "sim_tau_s" in entry:
                out[f"tau_s.{axis}"] = _row(entry["sim_tau_s"], entry["tau_s"], "s", pct=True)
                out[f"kt_per_s.{axis}"] = _row(entry["sim_kt_per_s"], entry["kt_per_s"], "1/s", pct=True)
    for axis in "xyz":
        bw = w.get(f"backlash {axis}")
        if bw is not None and bw.stats is not None:
            blu = profile.axes[axis].units_per_count
            row = _row(profile.sim.axes[axis].backlash, bw.stats.proposal, profile.unit_name)
            row["error_blu"] = round(row["error"] / blu, 2)
            out[f"backlash.{axis}"] = row
    if "gains" in w:
        g = w["gains"].result()
        out["gain_mismatch_pct"] = {"before": g["mismatch_before_pct"], "after": g["mismatch_after_pct"]}
    for axis in "xyz":
        pw = w.get(f"pitch {axis}")
        if pw is not None and pw.peak_after:
            out[f"pitch_peak.{axis}"] = {"before": round(pw.peak_before, 7), "after": round(pw.peak_after, 7),
                                         "reduction": round(pw.peak_before / pw.peak_after, 1),
                                         "unit": profile.unit_name}
    if "homing" in w:
        for axis, entry in w["homing"].result().items():
            if "sim_release_to_index" in entry:
                out[f"homing_release_to_index.{axis}"] = _row(entry["sim_release_to_index"],
                                                              entry["release_to_index"], profile.unit_name)
    return out


def _row(true: float, measured: float, unit: str, pct: bool = False) -> dict[str, Any]:
    row = {"true": true, "measured": measured, "error": round(measured - true, 7), "unit": unit}
    if pct and true:
        row["error_pct"] = round(100.0 * (measured - true) / true, 3)
    return row

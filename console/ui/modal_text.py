"""Active modal G-codes as a short line (from the MDI session's interpreter state)."""

from __future__ import annotations


def modal_codes(state, profile) -> str:
    """E.g. 'G1 G17 G90 G20 G54 F18'; tolerant of a state without some fields."""
    if state is None:
        return ("G20" if profile.units == "inch" else "G21") + " G17 G90 G54 G94"
    motion = getattr(state, "motion", 800)
    codes = [f"G{motion / 10:g}", f"G{getattr(state, 'plane', 170) // 10}",
             "G90" if getattr(state, "absolute", True) else "G91",
             "G21" if getattr(state, "metric", profile.units == "mm") else "G20",
             f"G{54 + getattr(state, 'coord_index', 0)}"]
    feed = getattr(state, "feed_per_min", 0.0)
    if feed:
        codes.append(f"F{feed:g}")
    return " ".join(codes)

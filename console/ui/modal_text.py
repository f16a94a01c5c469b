"""Active modal G-codes as a short line: the MDI session's, or the running program's at its line."""

from __future__ import annotations

import bisect

TIMELINE_MAX_LINES = 200_000     # longer programs show no per-line codes (building it would cost seconds)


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


class ModalTimeline:
    """The modal codes in effect after each source line, stored only where they change."""

    def __init__(self, lines: list[int], texts: list[str]):
        self.lines = lines
        self.texts = texts

    def at(self, line: int) -> str:
        i = bisect.bisect_right(self.lines, line) - 1
        return self.texts[i] if i >= 0 else ""


def modal_timeline(lines: list[str], profile, dialect, work_offsets=None, start=(0.0, 0.0, 0.0)):
    """Replays the program through the decoder line by line (worker thread); None if it cannot."""
    if len(lines) > TIMELINE_MAX_LINES:
        return None
    try:
        from console.gcode.interp import Interp
        interp = Interp(profile, dialect or profile.dialect, tuple(start), work_offsets)
        at, texts = [], []
        for number, line in enumerate(lines, start=1):
            if interp.execute_line(line, number) == "error":
                break
            text = modal_codes(interp.state, profile)
            if not texts or texts[-1] != text:
                at.append(number)
                texts.append(text)
    except Exception:   # advisory display only: the verify report is the authority on errors
        return None
    return ModalTimeline(at, texts)

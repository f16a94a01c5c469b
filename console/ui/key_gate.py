"""When the main screen rebuilds its footer and when a refused key speaks: both held back (no Textual).

A rebuild of the footer costs the UI thread tens of ms and a log line a relayout;
on a loaded PC either, thirty times a second, starves the DRO.
"""

from __future__ import annotations

import time

FOOTER_MIN_S = 1.0        # the footer's keys are rebuilt at most this often (a rebuild: ~20 ms at 160x48)
REFUSAL_REPEAT_S = 1.0    # the same refusal again only after its key was left alone this long


class FooterGate:
    """Rebuild only when a key's state (allowed, dimmed, hidden) changed, and at most every FOOTER_MIN_S.

    A running program changes line every block and a jog starts and stops; a key
    pressed while the footer lags is still checked when pressed (MainScreen.on_key).
    """

    def __init__(self, clock=time.monotonic):
        self.clock = clock
        self.gates: tuple = ()
        self.rebuilt_at = -FOOTER_MIN_S
        self.due = False             # a later look is already asked for

    def decide(self, gates: tuple) -> float | None:
        """0.0: rebuild now; a wait in s: look again then (asked once); None: nothing to do."""
        if gates == self.gates:
            return None
        wait = self.rebuilt_at + FOOTER_MIN_S - self.clock()
        if wait > 0:
            if self.due:
                return None
            self.due = True
            return wait
        self.gates, self.rebuilt_at = gates, self.clock()
        return 0.0

    def looked_again(self) -> None:
        self.due = False


class RefusalVoice:
    """A held key repeats 30 times a second: its refusal is said once, again only after a pause."""

    def __init__(self, clock=time.monotonic):
        self.clock = clock
        self.last = ("", 0.0)        # the last refusal, and when its key last came

    def should_say(self, text: str) -> bool:
        now = self.clock()
        said, at = self.last
        self.last = (text, now)
        return text != said or now - at > REFUSAL_REPEAT_S

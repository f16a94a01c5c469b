"""The footer's rebuilds and a held key's refusals, held back on a clock the test turns."""

from __future__ import annotations

import pytest

from console.ui.key_gate import FOOTER_MIN_S, REFUSAL_REPEAT_S, FooterGate, RefusalVoice


class Clock:
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


def test_the_footer_is_rebuilt_on_a_change_at_most_once_a_period():
    clock = Clock()
    gate = FooterGate(clock)
    assert gate.decide((True, None)) == 0.0                  # the first picture: now
    assert gate.decide((True, None)) is None                 # nothing changed
    clock.t += 0.2
    wait = gate.decide((None, None))                          # changed too soon: later, asked once
    assert wait == pytest.approx(FOOTER_MIN_S - 0.2)
    assert gate.decide((True, True)) is None                  # already asked
    clock.t += wait
    gate.looked_again()
    assert gate.decide((True, True)) == 0.0                   # the latest state, once due
    assert gate.gates == (True, True)


def test_a_held_refusal_is_said_once_then_again_after_a_pause():
    clock = Clock()
    voice = RefusalVoice(clock)
    assert voice.should_say("Jog X+: E-stop")
    for _ in range(30):                                       # key repeats, 1/30 s apart
        clock.t += 1 / 30
        assert not voice.should_say("Jog X+: E-stop")
    assert voice.should_say("Jog X-: E-stop")                 # another key speaks at once
    clock.t += REFUSAL_REPEAT_S + 0.01
    assert voice.should_say("Jog X-: E-stop")                 # left alone, then pressed again

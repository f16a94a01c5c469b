"""The link error counter: +8 per bad or missing frame, -1 per good one, latched at 128."""

from __future__ import annotations

from console.cards.serial.errors import ErrorCounter


def test_rises_on_bad_falls_on_good():
    e = ErrorCounter()
    e.bad()
    assert e.value == 8
    for _ in range(5):
        e.good()
    assert e.value == 3
    for _ in range(10):
        e.good()
    assert e.value == 0 and not e.tripped


def test_sporadic_errors_never_trip():
    e = ErrorCounter()
    for i in range(10_000):            # one bad frame in ten: just under the 1-in-9 break-even
        e.bad() if i % 10 == 0 else e.good()
    assert not e.tripped and e.value <= 16


def test_latches_at_the_limit_until_reset():
    e = ErrorCounter()
    for _ in range(16):
        e.bad()
    assert e.tripped and e.value == 128
    for _ in range(1000):
        e.good()
    assert e.tripped
    e.reset()
    assert not e.tripped and e.value == 0

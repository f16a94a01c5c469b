"""Counter unwrapping (seed §3.4.1) for the 12-bit HCTL-2000 and any other width."""

from hypothesis import given, strategies as st

from console.servo import CounterUnwrapper


def test_rollover_up_and_down_12_bit():
    u = CounterUnwrapper(12, initial_raw=4090)
    u.reset(4090, 100)
    assert u.update(5) == 100 + 11            # 4090 -> 4095 -> 0 -> 5
    assert u.update(4000) == 100 + 11 - 101   # back down through 0
    assert u.update(4000) == 10


def test_reset_seats_the_count():
    u = CounterUnwrapper(16)
    u.update(300)
    u.reset(12345, -7)
    assert u.update(12350) == -2


@given(bits=st.integers(4, 40), steps=st.lists(st.integers(-1000, 1000), min_size=1, max_size=200),
       start=st.integers(-10**9, 10**9))
def test_any_width_tracks_a_walk_slower_than_half_range(bits, steps, start):
    half = 1 << (bits - 1)
    mask = (1 << bits) - 1
    true = start
    u = CounterUnwrapper(bits, initial_raw=true & mask)
    u.reset(true & mask, true)
    for s in steps:
        true += max(-half + 1, min(half - 1, s))
        assert u.update(true & mask) == true

"""The card side never raises on any input either: random bytes and random good frames only get counted or answered."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from serial_helpers import FakePlant

from console.cards.serial import frames as fr
from console.cards.serial.emulator import CardEmulator

HOST_SIZES = {t: n for t, n in fr.payload_sizes(None).items() if not t & fr.REPLY}


class MemoryLink:
    """A link that keeps what the card sends."""

    closed = False

    def __init__(self):
        self.sent = []

    def fileno(self):
        return None

    def poll(self):
        pass

    def recv(self):
        return b""

    def send(self, data):
        self.sent.append(data)
        return True

    def close(self):
        self.closed = True


good_frame = st.sampled_from(sorted(HOST_SIZES)).flatmap(
    lambda t: st.tuples(st.just(t), st.integers(0, 0xFFFF), st.binary(min_size=HOST_SIZES[t], max_size=HOST_SIZES[t])))


@settings(max_examples=150, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.one_of(st.binary(max_size=300), good_frame), max_size=25))
def test_any_input_is_answered_or_counted(profile, pieces):
    emu = CardEmulator(FakePlant(profile), profile, MemoryLink())
    emu._on_start(b"")                   # cyclic frames are acted on too
    try:
        for piece in pieces:
            if isinstance(piece, tuple):
                frame_type, seq, payload = piece
                emu._receive(fr.pack(frame_type, seq, 0, payload))
            else:
                emu._receive(piece)
    finally:
        emu.close()
    lim = profile.dac_max_counts
    assert all(-lim <= d <= lim for d in emu.dac)
    assert emu.counts()["rx_bad"] == emu.decoder.counts.bad

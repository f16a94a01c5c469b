"""The card side never raises on any input either: random bytes and random good frames only get counted or answered."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from serial_helpers import FakePlant

from console.cards.serial import cobs
from console.cards.serial import frames as fr
from console.cards.serial.decoder import StreamDecoder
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


def _segments(stream: bytes) -> tuple[list[bytes], bytes]:
    """The wire split at 0x00: the terminated frames (non-empty) and what is still open at the end."""
    *done, tail = stream.split(b"\0")
    return [d for d in done if d], tail


def _good_requests(segments: list[bytes]) -> int:
    """Good request frames among them, decoded independently of the StreamDecoder (COBS, CRC, size)."""
    n = 0
    for seg in segments:
        if len(seg) > fr.MAX_FRAME_BYTES:
            continue
        try:
            body = cobs.decode(seg)
        except cobs.CobsError:
            continue
        if not fr.crc_ok(body):
            continue
        frame_type = body[0]
        if frame_type in fr.REQUESTS and len(body) - fr.HEADER.size - fr.CRC.size == HOST_SIZES[frame_type]:
            n += 1
    return n


@settings(max_examples=150, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.one_of(st.binary(max_size=300), good_frame), max_size=25))
def test_any_input_is_answered_or_counted(profile, pieces):
    """Every frame that ends on the wire is either decoded or counted bad (once); every good request
    is answered with one reply; nothing raises and the DAC stays in range."""
    link = MemoryLink()
    emu = CardEmulator(FakePlant(profile), profile, link)
    emu._on_start(b"")                   # cyclic frames are acted on too
    wire = b""
    try:
        for piece in pieces:
            data = fr.pack(*piece[:2], 0, piece[2]) if isinstance(piece, tuple) else piece
            wire += data
            emu._receive(data)
    finally:
        emu.close()
    lim = profile.dac_max_counts
    assert all(-lim <= d <= lim for d in emu.dac)
    segments, tail = _segments(wire)
    overlong_tail = 1 if len(tail) > fr.MAX_FRAME_BYTES else 0
    c = emu.decoder.counts
    assert c.good + c.bad == len(segments) + overlong_tail
    host = StreamDecoder(fr.card_frame_sizes(emu.codec))
    replies = [f for f in host.feed(b"".join(link.sent)) if f.type & fr.REPLY and f.type != fr.CARD_CYCLIC]
    assert host.counts.bad == 0                           # what the card says is always well formed
    assert len(replies) == _good_requests(segments)

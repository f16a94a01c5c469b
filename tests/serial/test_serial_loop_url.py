"""Framing through pyserial URLs: loop:// echoes frames back intact; a port with no card is a clean error."""

from __future__ import annotations

import time

import pytest

from console.cards.serial import SerialCard, SerialCardError
from console.cards.serial import frames as fr
from console.cards.serial.decoder import StreamDecoder
from console.cards.serial.port import LinkLost, Port


def test_frames_cross_loop_url_intact():
    port = Port("loop://")
    port.open()
    try:
        codec = fr.CardCyclicCodec(12, table_pos=False)
        sent = [fr.Frame(fr.CARD_CYCLIC, k, 1000 * k, codec.pack(fr.CardCyclic(echo=k, counters=[k, 2 * k, 4095])))
                for k in range(50)]
        for f in sent:
            port.write(fr.pack(f.type, f.seq, f.clock_us, f.payload))
        port.write(b"\x13\x37garbage\x00")          # line noise between frames
        dec = StreamDecoder(fr.payload_sizes(codec))
        got = []
        deadline = time.monotonic() + 2.0
        while len(got) < len(sent) and time.monotonic() < deadline:
            got += dec.feed(port.read_until(time.monotonic() + 0.05))
        dec.feed(port.read_until(time.monotonic() + 0.05))
        assert got == sent
        assert [codec.unpack(g.payload).echo for g in got] == list(range(50))
        assert dec.counts.bad == 1
    finally:
        port.close()


def test_a_port_without_a_card_fails_open_cleanly(profile):
    card = SerialCard("loop://", profile)         # hears only its own requests
    with pytest.raises(SerialCardError, match="no card answers on loop://"):
        card.open()


def test_a_closed_port_is_link_lost():
    port = Port("loop://")
    port.open()
    port.close()
    with pytest.raises(LinkLost):
        port.write(b"x\x00")


def test_a_bad_url_is_a_clean_error(profile):
    with pytest.raises(SerialCardError, match="cannot open"):
        SerialCard("nosuchscheme://x", profile).open()

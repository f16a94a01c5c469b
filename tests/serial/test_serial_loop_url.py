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


def test_a_socket_port_sends_at_once_and_closes_without_sleeping(monkeypatch):
    """pyserial's socket close() sleeps 0.3 s "in case of quick reconnects": inside the engine loop a
    reconnect sent no frame for 322 ms (issue 20). And Nagle would hold a frame for the last one's ack."""
    import socket
    import types

    import serial.urlhandler.protocol_socket as pyserial_socket

    from console.cards.serial.links import TcpLink
    slept = []
    monkeypatch.setattr(pyserial_socket, "time", types.SimpleNamespace(sleep=slept.append))
    link = TcpLink(0)
    port = Port(link.path)
    try:
        port.open()
        sock = port._serial._socket
        assert sock.getsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY) != 0
        port.close()
        assert slept == [] and not port.is_open and sock.fileno() == -1
        port.open()                                  # and it opens again (the reconnect)
        assert port.is_open
    finally:
        port.close()
        link.close()

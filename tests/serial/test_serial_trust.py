"""The host trusts only the card frame answering the tick it waits for; one console per device; TCP is loopback only."""

from __future__ import annotations

import subprocess
import sys
import time

import pytest

from console.cards.serial import frames as fr
from console.cards.serial.driver import SerialCard, SerialCardError
from console.cards.serial.links import TcpLink
from console.cards.serial.port import Port, PortBusy

PERIODS = 40
AGE = 30          # the replayed frame is this many periods old (the proxy used 30)


def _record_sent(emu):
    """Keep every frame the emulator sends; returns the list and a hook to append extra bytes to one send."""
    sent, extra = [], {}
    original = emu.link.send

    def send(data):
        sent.append(data)
        tail = extra.pop(len(sent), b"")
        return original(data + tail)      # one write: the host reads both in the same chunk
    emu.link.send = send
    return sent, extra


def _cyclic(wire: bytes, codec) -> fr.CardCyclic:
    from console.cards.serial import cobs
    body = cobs.decode(wire[:-1])
    return codec.unpack(body[fr.HEADER.size:-fr.CRC.size])


def test_a_replayed_old_frame_behind_the_real_one_is_discarded_and_counted(emulator_factory, profile, cards):
    emu, path = emulator_factory()
    sent, extra = _record_sent(emu)
    card = SerialCard(path, profile)
    card.open()
    cards.append(card)
    for _ in range(PERIODS):                     # the plant moves: every frame's counters differ
        card.read()
        card.write([40, -40, 20], True)
    card.read()
    old = sent[-1 - AGE]
    assert old[0:1] and _cyclic(old, card._codec).echo != fr.NO_ECHO
    stale_before = card.stats()["stale"]
    extra[len(sent) + 1] = old                  # the next answer arrives with the old frame glued behind it
    card.write([40, -40, 20], True)
    reading = card.read()
    answer = _cyclic(sent[-1], card._codec)
    assert reading.counters == answer.counters, "the stale frame's counters were taken"
    assert reading.counters != _cyclic(old, card._codec).counters
    assert card.stats()["stale"] == stale_before + 1
    assert reading.status.ok and reading.status.link_errors >= 1


def test_a_duplicated_answer_is_counted_once_as_stale(emulator_factory, profile, cards):
    emu, path = emulator_factory()
    sent, extra = _record_sent(emu)
    card = SerialCard(path, profile)
    card.open()
    cards.append(card)
    card.read()
    card.write([0, 0, 0], False)
    card.read()
    stale_before = card.stats()["stale"]
    original = emu.link.send

    def twice(data):
        return original(data + data)
    emu.link.send = twice
    card.write([0, 0, 0], False)
    assert card.read().status.ok
    emu.link.send = original
    card.write([0, 0, 0], False)
    assert card.read().status.ok
    assert card.stats()["stale"] == stale_before + 1


def test_a_second_host_on_the_same_device_is_refused_port_busy(emulator_factory, profile, cards):
    _, path = emulator_factory()
    holder = subprocess.Popen([sys.executable, "-c", (
        "import sys, time; from console.cards.serial.port import Port; p = Port(sys.argv[1]); p.open(); "
        "print('open', flush=True); time.sleep(60)"), path], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "open"
        second = SerialCard(path, profile)
        with pytest.raises(SerialCardError) as info:
            second.open()
        assert "port busy" in str(info.value) and f"pid {holder.pid}" in str(info.value), info.value
        with pytest.raises(PortBusy):
            Port(path).open()
    finally:
        holder.kill()
        holder.wait()
    time.sleep(0.05)
    card = SerialCard(path, profile)           # free again once the holder is gone
    card.open()
    cards.append(card)


def test_the_tcp_emulator_listens_on_loopback_only():
    with pytest.raises(ValueError, match="loopback only"):
        TcpLink(0, host="0.0.0.0")
    link = TcpLink(0)
    try:
        assert link.path.startswith("socket://127.0.0.1:")
    finally:
        link.close()

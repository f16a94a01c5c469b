"""COBS, CRC frames and the streaming decoder: round trips, and any byte stream never raises."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from console.cards.serial import cobs
from console.cards.serial import frames as fr
from console.cards.serial.decoder import StreamDecoder
from console.cards.serial.inject import FrameSplitter, flip_one_bit

CODEC = fr.CardCyclicCodec(12, table_pos=True)
SIZES = fr.payload_sizes(CODEC)


def chunked(data: bytes, cuts: list[int]) -> list[bytes]:
    points = sorted({c % (len(data) + 1) for c in cuts})
    out, last = [], 0
    for p in points + [len(data)]:
        out.append(data[last:p])
        last = p
    return out


@given(st.binary(max_size=1200))
def test_cobs_round_trip_and_no_zero(data):
    enc = cobs.encode(data)
    assert 0 not in enc
    assert cobs.decode(enc) == data
    assert len(enc) <= len(data) + len(data) // 254 + 2


@given(st.binary(max_size=600))
def test_cobs_decode_raises_only_cobs_error(data):
    try:
        cobs.decode(data)
    except cobs.CobsError:
        pass


frame_st = st.tuples(st.sampled_from(sorted(SIZES)), st.integers(0, 0xFFFF), st.integers(0, 2**32 - 1)).flatmap(
    lambda t: st.binary(min_size=SIZES[t[0]], max_size=SIZES[t[0]]).map(lambda p: fr.Frame(t[0], t[1], t[2], p)))


@given(st.lists(frame_st, max_size=20), st.lists(st.integers(0, 10_000), max_size=30))
def test_frames_round_trip_in_any_chunking(frames, cuts):
    stream = b"".join(fr.pack(f.type, f.seq, f.clock_us, f.payload) for f in frames)
    dec = StreamDecoder(SIZES)
    got = [g for chunk in chunked(stream, cuts) for g in dec.feed(chunk)]
    assert got == frames
    assert dec.counts.bad == 0 and dec.counts.good == len(frames)


@settings(max_examples=300)
@given(st.binary(max_size=3000), st.lists(st.integers(0, 10_000), max_size=20))
def test_any_byte_stream_gives_valid_frames_or_counted_errors(noise, cuts):
    dec = StreamDecoder(SIZES)
    got = [g for chunk in chunked(noise, cuts) for g in dec.feed(chunk)]
    for g in got:                      # a frame out is one that re-encodes to itself and has the right size
        assert len(g.payload) == SIZES[g.type]
        assert dec_one(fr.pack(g.type, g.seq, g.clock_us, g.payload)) == g
    segments = [s for s in noise.split(b"\0")[:-1] if s]   # complete, non-empty frames in the stream
    overlong = sum(1 for s in segments if len(s) > fr.MAX_FRAME_BYTES)
    assert dec.counts.good + dec.counts.bad - dec.counts.overlong == len(segments) - overlong
    assert dec.counts.overlong >= overlong


@given(st.lists(frame_st, min_size=1, max_size=8), st.lists(st.binary(max_size=80), min_size=1, max_size=8))
def test_good_frames_survive_between_garbage(frames, garbage):
    stream = b""
    for i, f in enumerate(frames):
        stream += garbage[i % len(garbage)] + b"\0" + fr.pack(f.type, f.seq, f.clock_us, f.payload)
    dec = StreamDecoder(SIZES)
    got = dec.feed(stream)
    for f in frames:
        assert f in got


@given(frame_st, st.integers(0, 2**31))
def test_one_flipped_bit_is_always_detected(frame, seed):
    import random
    wire = fr.pack(frame.type, frame.seq, frame.clock_us, frame.payload)
    bad = flip_one_bit(wire, random.Random(seed))
    assert bad != wire and bad.count(0) == 1 and bad.endswith(b"\0")
    dec = StreamDecoder(SIZES)
    assert dec.feed(bad) == [] and dec.counts.bad == 1


@given(st.lists(st.integers(-127, 127), min_size=3, max_size=3), st.booleans(),
       st.lists(st.integers(0, 255), min_size=3, max_size=3))
def test_host_cyclic_round_trip(dac, enable, gens):
    host = fr.HostCyclic(dac, enable, gens)
    assert fr.HostCyclic.from_payload(host.to_payload()) == host


@pytest.mark.parametrize("bits", [8, 12, 16, 24, 32, 48])
def test_card_cyclic_round_trip_every_counter_width(bits):
    codec = fr.CardCyclicCodec(bits, table_pos=True)
    top = (1 << bits) - 1
    c = fr.CardCyclic(echo=7, counters=[0, top, top // 3], index_counts=[top, 1, 0],
                      index_latched=[True, False, True], home_switch=[False, True, False],
                      limit_min=[True, True, False], limit_max=[False, False, True], estop_input=True,
                      enable_applied=True, fault=fr.FAULT_WATCHDOG, rx_errors=99, dac_applied=[-127, 0, 127],
                      table_pos=[1.5, None, -0.25])
    assert codec.unpack(codec.pack(c)) == c


@given(st.lists(st.integers(0, 4095), min_size=3, max_size=3),
       st.lists(st.one_of(st.none(), st.floats(-100, 100, width=32)), min_size=3, max_size=3))
def test_card_cyclic_round_trip(counters, table):
    c = fr.CardCyclic(counters=counters, table_pos=table)
    back = CODEC.unpack(CODEC.pack(c))
    assert back.counters == counters
    assert all((a is None and b is None) or (a is not None and math.isclose(a, b)) for a, b in
               zip(table, back.table_pos))


def test_wire_sizes_match_the_spec():
    """docs/card-protocol.md states these byte counts; keep the two in step."""
    host = fr.pack(fr.HOST_CYCLIC, 1, 2, fr.HostCyclic([1, 2, 3], True).to_payload())
    card = fr.pack(fr.CARD_CYCLIC, 1, 2, CODEC.pack(fr.CardCyclic(counters=[1, 2, 3])))
    plain = fr.pack(fr.CARD_CYCLIC, 1, 2, fr.CardCyclicCodec(12, False).pack(fr.CardCyclic(counters=[1, 2, 3])))
    assert (len(host), len(card), len(plain)) == (21, 47, 35)


def test_splitter_cuts_whole_frames():
    s = FrameSplitter()
    assert s.feed(b"ab") == []
    assert s.feed(b"c\0d\0e") == [b"abc\0", b"d\0"]
    assert s.feed(b"\0") == [b"e\0"]


def dec_one(wire: bytes):
    got = StreamDecoder(SIZES).feed(wire)
    assert len(got) == 1
    return got[0]

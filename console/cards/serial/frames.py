"""Frame codec of docs/card-protocol.md: header, CRC-16, COBS, and the payload of every frame type."""

from __future__ import annotations

import binascii
import math
import struct
from dataclasses import dataclass, field

from console.cards.serial import cobs

PROTOCOL_VERSION = 1
AXES = 3
MAX_FRAME_BYTES = 256          # longest encoded frame a receiver accepts before the delimiter
NO_ECHO = 0xFFFF               # CARD_CYCLIC.echo before any host frame was applied

HEADER = struct.Struct("<BHI")  # type, seq, clock_us
CRC = struct.Struct("<H")

# Frame types (bit 7: sent by the card).
HOST_CYCLIC, CARD_CYCLIC = 0x01, 0x81
HELLO, CONFIG, START, RESET, STATS = 0x10, 0x11, 0x12, 0x13, 0x14
REPLY = 0x80
REQUESTS = (HELLO, CONFIG, START, RESET, STATS)

# Reply result codes.
OK, BAD_VALUE, BAD_VERSION, BUSY = 0, 1, 2, 3

# Capabilities.
CAP_TABLE_POS, CAP_INDEX, CAP_ESTOP = 1, 2, 4

# Card fault codes.
FAULT_NONE, FAULT_WATCHDOG, FAULT_LINK, FAULT_INTERNAL = 0, 1, 2, 3
FAULT_TEXT = {FAULT_NONE: "", FAULT_WATCHDOG: "card watchdog tripped (host frames stopped)",
              FAULT_LINK: "card link error limit reached", FAULT_INTERNAL: "card internal fault"}

HOST_CYCLIC_PAYLOAD = struct.Struct("<B3B3h")                  # flags, arm generations, dac
HELLO_REQ = struct.Struct("<B")
HELLO_REPLY = struct.Struct("<BBBBBHH16s")                     # result, version, axes, cbits, dbits, caps, max_hz, name
CONFIG_REQ = struct.Struct("<II")                              # period_us, watchdog_us
CONFIG_REPLY = struct.Struct("<BII")
RESULT_ONLY = struct.Struct("<B")
STATS_REPLY = struct.Struct("<BIIII")                          # result, rx_good, rx_bad, rx_missing, tx
EMPTY = struct.Struct("<")

CLOCK_MASK = 0xFFFFFFFF
SEQ_MASK = 0xFFFF


@dataclass
class Frame:
    """One good decoded frame: header fields and the raw payload (checked for length by the decoder)."""

    type: int
    seq: int
    clock_us: int
    payload: bytes


def pack(frame_type: int, seq: int, clock_us: int, payload: bytes = b"") -> bytes:
    """Encode one frame for the wire: COBS(header | payload | crc) followed by the 0x00 delimiter."""
    body = HEADER.pack(frame_type, seq & SEQ_MASK, clock_us & CLOCK_MASK) + payload
    body += CRC.pack(binascii.crc_hqx(body, 0xFFFF))
    return cobs.encode(body) + b"\x00"


def seq_after(seq: int, last: int | None) -> bool:
    """True when 16-bit frame number `seq` comes after `last` (None: nothing seen yet), within half the range."""
    return last is None or 0 < ((seq - last) & SEQ_MASK) < 0x8000


def crc_ok(body: bytes) -> bool:
    """True when the last two bytes of a decoded body are the CRC-16 of the rest."""
    if len(body) < HEADER.size + CRC.size:
        return False
    return binascii.crc_hqx(body[:-CRC.size], 0xFFFF) == CRC.unpack_from(body, len(body) - CRC.size)[0]


def counter_format(counter_bits: int) -> str:
    """struct code of the counter width negotiated from counter_bits (u16, u32 or u64)."""
    return "H" if counter_bits <= 16 else ("I" if counter_bits <= 32 else "Q")


@dataclass
class HostCyclic:
    """Host -> card every period: absolute DAC setpoints, amp enable, arm-index generations."""

    dac_counts: list[int]
    enable: bool
    arm_gen: list[int] = field(default_factory=lambda: [0] * AXES)

    def to_payload(self) -> bytes:
        return HOST_CYCLIC_PAYLOAD.pack(1 if self.enable else 0, *(g & 0xFF for g in self.arm_gen),
                                        *self.dac_counts)

    @classmethod
    def from_payload(cls, payload: bytes) -> "HostCyclic":
        flags, g0, g1, g2, d0, d1, d2 = HOST_CYCLIC_PAYLOAD.unpack(payload)
        return cls([d0, d1, d2], bool(flags & 1), [g0, g1, g2])


@dataclass
class CardCyclic:
    """Card -> host every period: raw counters, index latches, switches, fault, applied DAC."""

    echo: int = NO_ECHO
    counters: list[int] = field(default_factory=lambda: [0] * AXES)
    index_counts: list[int] = field(default_factory=lambda: [0] * AXES)
    index_latched: list[bool] = field(default_factory=lambda: [False] * AXES)
    home_switch: list[bool] = field(default_factory=lambda: [False] * AXES)
    limit_min: list[bool] = field(default_factory=lambda: [False] * AXES)
    limit_max: list[bool] = field(default_factory=lambda: [False] * AXES)
    estop_input: bool = False
    enable_applied: bool = False
    fault: int = FAULT_NONE
    rx_errors: int = 0
    dac_applied: list[int] = field(default_factory=lambda: [0] * AXES)
    table_pos: list[float | None] = field(default_factory=lambda: [None] * AXES)


class CardCyclicCodec:
    """Packs and unpacks CARD_CYCLIC for one negotiated counter width and table-position capability."""

    def __init__(self, counter_bits: int, table_pos: bool):
        c = counter_format(counter_bits)
        self.counter_mask = (1 << counter_bits) - 1
        self.table_pos = table_pos
        self.struct = struct.Struct(f"<H3{c}3{c}HBB3h" + ("3f" if table_pos else ""))

    @property
    def size(self) -> int:
        return self.struct.size

    def pack(self, c: CardCyclic) -> bytes:
        bits = 0
        for a in range(AXES):
            bits |= (_bit(c.index_latched[a]) << a) | (_bit(c.home_switch[a]) << (3 + a))
            bits |= (_bit(c.limit_min[a]) << (6 + a)) | (_bit(c.limit_max[a]) << (9 + a))
        bits |= (_bit(c.estop_input) << 12) | (_bit(c.enable_applied) << 13)
        values = [c.echo & SEQ_MASK, *(v & self.counter_mask for v in c.counters),
                  *(v & self.counter_mask for v in c.index_counts), bits, c.fault,
                  min(255, max(0, c.rx_errors)), *c.dac_applied]
        if self.table_pos:
            values += [math.nan if p is None else p for p in c.table_pos]
        return self.struct.pack(*values)

    def unpack(self, payload: bytes) -> CardCyclic:
        v = self.struct.unpack(payload)
        bits = v[7]
        table = [None if math.isnan(p) else p for p in v[13:16]] if self.table_pos else [None] * AXES
        return CardCyclic(
            echo=v[0], counters=list(v[1:4]), index_counts=list(v[4:7]),
            index_latched=[bool(bits >> a & 1) for a in range(AXES)],
            home_switch=[bool(bits >> (3 + a) & 1) for a in range(AXES)],
            limit_min=[bool(bits >> (6 + a) & 1) for a in range(AXES)],
            limit_max=[bool(bits >> (9 + a) & 1) for a in range(AXES)],
            estop_input=bool(bits >> 12 & 1), enable_applied=bool(bits >> 13 & 1),
            fault=v[8], rx_errors=v[9], dac_applied=list(v[10:13]), table_pos=table)


def _bit(value) -> int:
    return 1 if value else 0


def payload_sizes(card_codec: CardCyclicCodec | None) -> dict[int, int]:
    """Exact payload length of every frame type (a frame of another length is bad)."""
    sizes = {HOST_CYCLIC: HOST_CYCLIC_PAYLOAD.size, HELLO: HELLO_REQ.size, CONFIG: CONFIG_REQ.size,
             START: 0, RESET: 0, STATS: 0,
             HELLO | REPLY: HELLO_REPLY.size, CONFIG | REPLY: CONFIG_REPLY.size,
             START | REPLY: RESULT_ONLY.size, RESET | REPLY: RESULT_ONLY.size,
             STATS | REPLY: STATS_REPLY.size}
    if card_codec is not None:
        sizes[CARD_CYCLIC] = card_codec.size
    return sizes


def card_frame_sizes(card_codec: CardCyclicCodec | None) -> dict[int, int]:
    """Payload lengths of the frames the card sends (what the host decodes)."""
    return {t: n for t, n in payload_sizes(card_codec).items() if t & REPLY}


def host_frame_sizes() -> dict[int, int]:
    """Payload lengths of the frames the host sends (what the card decodes)."""
    return {t: n for t, n in payload_sizes(None).items() if not t & REPLY}

"""The card's configuration exchanges (HELLO, CONFIG, RESET, START) as steps that never wait (issue 20).

Each exchange is a generator over a SerialCard: it sends a request, then yields the monotonic deadline
of the reply it waits for, and is resumed to look again. `Stepper` resumes one once per engine sample,
after the sample's read, so a reconnect or a card reset proceeds across samples while the loop
keeps its period (a blocking handshake inside the loop held the frames back for 322 ms), or runs
one to its end, waiting on the port between looks (open(), tools and tests).
"""

from __future__ import annotations

import time

from console.cards.base import AXIS_COUNT
from console.cards.serial import frames as fr
from console.cards.serial.port import LinkLost

REQUEST_TRIES = 5
REQUEST_TIMEOUT_S = 0.05


class SessionError(ConnectionError):
    """The card did not complete the exchange: the reason names the port and the step."""


def ask(card, frame_type: int, payload: bytes):
    """Send a request and wait for its reply (yielding), retried on its timeout; returns the reply or None."""
    card._req_id = (card._req_id + 1) & fr.SEQ_MASK
    req = card._req_id
    data = fr.pack(frame_type, req, card._clock_us(), payload)
    for _ in range(REQUEST_TRIES):
        card.port.write(data)
        deadline = time.monotonic() + REQUEST_TIMEOUT_S
        while True:
            reply = card._replies.pop(req, None)
            if reply is not None and reply.type == frame_type | fr.REPLY:
                return reply
            if time.monotonic() >= deadline:
                break
            yield deadline
    return None


def handshake(card):
    """HELLO, CONFIG, RESET, START, then the card's first cyclic frame (docs/card-protocol.md §4)."""
    p = card.profile
    reply = yield from ask(card, fr.HELLO, fr.HELLO_REQ.pack(fr.PROTOCOL_VERSION))
    if reply is None:
        raise SessionError(f"no card answers on {card.path}")
    result, version, axes, cbits, dbits, caps, max_hz, name = fr.HELLO_REPLY.unpack(reply.payload)
    card.hello = {"version": version, "axes": axes, "counter_bits": cbits, "dac_bits": dbits,
                  "caps": caps, "max_rate_hz": max_hz, "name": name.rstrip(b"\0").decode("ascii", "replace")}
    wrong = [f"{k} {got} (profile {want})" for k, got, want in
             (("protocol version", version, fr.PROTOCOL_VERSION), ("axes", axes, AXIS_COUNT),
              ("counter bits", cbits, p.counter_bits), ("DAC bits", dbits, p.dac_bits)) if got != want]
    if p.dac_bits > 16:
        wrong.append(f"profile DAC bits {p.dac_bits} (protocol {fr.PROTOCOL_VERSION} carries at most 16)")
    if result != fr.OK or wrong:
        raise SessionError(f"card on {card.path} does not match: {', '.join(wrong) or f'result {result}'}")
    card._codec = fr.CardCyclicCodec(cbits, bool(caps & fr.CAP_TABLE_POS))
    card.decoder.sizes = fr.card_frame_sizes(card._codec)
    period_us, watchdog_us = round(card.period_s * 1e6), round(card.watchdog_s * 1e6)
    reply = yield from ask(card, fr.CONFIG, fr.CONFIG_REQ.pack(period_us, watchdog_us))
    if reply is None or reply.payload[0] != fr.OK:
        why = "no answer" if reply is None else f"refused (result {reply.payload[0]})"
        raise SessionError(f"card config (period {period_us} us, watchdog {watchdog_us} us): {why}")
    # A new session clears what an earlier one left latched (its watchdog trip): the engine
    # starts in ESTOP (or stays in FAULT) with the amps off, so nothing moves until the operator says so.
    reply = yield from ask(card, fr.RESET, b"")
    if reply is None or reply.payload[0] != fr.OK:
        raise SessionError(f"card on {card.path} did not accept a reset")
    card._latest_seen = False
    card._last_card_seq = None          # a new session: the card's frame numbering starts again
    for _ in range(REQUEST_TRIES):      # the card answers START with one cyclic frame: asked again if lost
        reply = yield from ask(card, fr.START, b"")
        deadline = time.monotonic() + REQUEST_TIMEOUT_S
        while reply is not None and not card._latest_seen and time.monotonic() < deadline:
            yield deadline
        if reply is None or card._latest_seen:
            break
    if reply is None or not card._latest_seen:
        raise SessionError(f"card on {card.path} did not start its cyclic data")
    card._bad_seen = card.decoder.counts.bad    # noise before the start is not a link error


def reconnect(card):
    """Close and reopen the port, then the whole handshake (after a lost link)."""
    card.port.close()
    card.port.open(name_holder=False)   # inside the loop: not the /proc scan for who holds a busy port
    card._awaiting, card._replies = None, {}
    yield from handshake(card)


def clear_card_fault(card):
    """RESET on a live link: the card's latched fault (a watchdog trip) and both error counters."""
    reply = yield from ask(card, fr.RESET, b"")
    if reply is None or reply.payload[0] != fr.OK:
        raise SessionError("the card did not acknowledge the reset (no reply)" if reply is None
                           else f"the card refused the reset (result {reply.payload[0]})")
    card.errors.reset()
    card._latest.fault = fr.FAULT_NONE   # the card acknowledged: frames still queued predate it


class Stepper:
    """Drives one exchange: step() resumes it once, looking at the port without waiting (the engine:
    once per sample, after the sample's read) or, with wait=True, waiting for bytes until the
    deadline the exchange yielded (open(), tools, tests: nothing cycles meanwhile).

    result: None while it runs, then (True, "") or (False, reason); broken: the port failed under it.
    """

    def __init__(self, exchange):
        self._exchange = exchange
        self._deadline = 0.0            # 0.0: not started
        self.result: tuple[bool, str] | None = None
        self.broken = False

    def step(self, card, wait: bool = False) -> None:
        if self.result is not None:
            return
        try:
            if self._deadline and card.port.is_open:    # not before the first step: a reconnect's port is dead
                card._pump(self._deadline if wait else 0.0)
            self._deadline = next(self._exchange)
        except StopIteration:
            self.result = (True, "")
        except LinkLost as exc:
            self.result, self.broken = (False, str(exc)), True
        except SessionError as exc:
            self.result = (False, str(exc))

    def run(self, card) -> tuple[bool, str]:
        """To the end, waiting on the port between looks."""
        while self.result is None:
            self.step(card, wait=True)
        return self.result

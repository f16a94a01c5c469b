"""A man in the middle of the serial link: replays, drops, delays and duplicates whole frames, seeded, and counts."""

from __future__ import annotations

import os
import random
import select
import threading
import tty
from dataclasses import dataclass, field


@dataclass
class Faults:
    """Per-frame probabilities for one direction; a delayed frame goes out behind the next `delay_frames`."""

    drop: float = 0.0
    duplicate: float = 0.0
    replay: float = 0.0          # an old frame (replay_age frames back) is sent after this one
    delay: float = 0.0
    replay_age: int = 30
    delay_frames: int = 2
    delay_gap: int = 4           # frames between two delays (a chain of delays is a lost link, not a delay)


@dataclass
class Counts:
    frames: int = 0
    dropped: int = 0
    duplicated: int = 0
    replayed: int = 0
    delayed: int = 0

    def as_dict(self) -> dict:
        return dict(self.__dict__)


@dataclass
class _Direction:
    faults: Faults
    rng: random.Random
    counts: Counts = field(default_factory=Counts)
    buf: bytearray = field(default_factory=bytearray)
    history: list = field(default_factory=list)
    held: list = field(default_factory=list)       # [frames still to pass, frame]
    since_delay: int = 1 << 30

    def frames(self, data: bytes) -> bytes:
        """Bytes in; the bytes to send on after the faults."""
        self.buf += data
        out = bytearray()
        while True:
            end = self.buf.find(0)
            if end < 0:
                return bytes(out)
            frame = bytes(self.buf[:end + 1])
            del self.buf[:end + 1]
            out += self._one(frame)

    def _one(self, frame: bytes) -> bytes:
        f, c, rng = self.faults, self.counts, self.rng
        c.frames += 1
        out = bytearray()
        for item in self.held:
            item[0] -= 1
        out += b"".join(fr for n, fr in self.held if n <= 0)
        self.held = [item for item in self.held if item[0] > 0]
        self.history.append(frame)
        del self.history[:-(f.replay_age + 1)]
        r = rng.random()
        self.since_delay += 1
        if r < f.drop:
            c.dropped += 1
            return bytes(out)
        if r < f.drop + f.delay and self.since_delay > f.delay_gap:
            c.delayed += 1
            self.since_delay = 0
            self.held.append([f.delay_frames, frame])
            return bytes(out)
        out += frame
        if r < f.drop + f.delay + f.duplicate:
            c.duplicated += 1
            out += frame
        elif r < f.drop + f.delay + f.duplicate + f.replay and len(self.history) > f.replay_age:
            c.replayed += 1
            out += self.history[0]
        return bytes(out)


class FrameProxy:
    """Host <-> proxy pty (self.path) <-> the card's device (card_path); one thread moves the bytes."""

    def __init__(self, card_path: str, to_host: Faults | None = None, to_card: Faults | None = None,
                 seed: int = 1):
        self.card_fd = os.open(card_path, os.O_RDWR | os.O_NOCTTY | os.O_NONBLOCK)
        tty.setraw(self.card_fd)
        self.master, self._slave = os.openpty()
        tty.setraw(self._slave)
        os.set_blocking(self.master, False)
        self.path = os.ttyname(self._slave)
        self.to_host = _Direction(to_host or Faults(), random.Random(seed))
        self.to_card = _Direction(to_card or Faults(), random.Random(seed + 1))
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def counts(self) -> dict:
        return {"to_host": self.to_host.counts.as_dict(), "to_card": self.to_card.counts.as_dict()}

    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                ready, _, _ = select.select([self.card_fd, self.master], [], [], 0.05)
            except (OSError, ValueError):
                return
            for fd in ready:
                src, dst, direction = ((self.card_fd, self.master, self.to_host) if fd == self.card_fd
                                       else (self.master, self.card_fd, self.to_card))
                try:
                    data = os.read(src, 4096)
                except (BlockingIOError, OSError):
                    continue
                out = direction.frames(data)
                if out:
                    try:
                        os.write(dst, out)
                    except OSError:
                        pass

    def close(self) -> None:
        self._stop.set()
        self._thread.join(2.0)
        for fd in (self.card_fd, self.master, self._slave):
            try:
                os.close(fd)
            except OSError:
                pass

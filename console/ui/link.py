"""The UI's only path to the engine: commands queued to one engine thread, snapshots read back.

The UI thread never calls the client. `ThreadLink` owns the client on its own
thread (it also drives a virtual client's clock in step with the wall clock);
`SyncLink` calls the client inline and never advances time, so Pilot tests
decide exactly how much engine time passes (`client.sleep`).
"""

from __future__ import annotations

import collections
import threading
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from console.engine.api import TRACE_DTYPE, Ack, Event, Status

# The following-error plot's refresh: 8 Hz, a little under AXIS's 10 Hz display cycle. At 15 Hz the
# plot was a quarter of the UI's CPU at 160x48 (bench ui: 26-40% of a core; 20-24% at 8 Hz).
TRACE_HZ = 8.0


@dataclass(frozen=True)
class Snapshot:
    status: Status
    trace: np.ndarray
    generation: int                     # increments with every new status read
    trace_generation: int = 0           # increments with every new trace read


@dataclass(frozen=True)
class Reply:
    name: str
    args: dict[str, Any]
    ack: Ack


@dataclass
class _Inbox:
    events: collections.deque = field(default_factory=collections.deque)
    replies: collections.deque = field(default_factory=collections.deque)


class _BaseLink:
    """Shared parts: the latest snapshot, events and replies waiting for the UI."""

    def __init__(self, client, *, trace_s: float = 5.0):
        self.client = client
        self.trace_s = trace_s
        self.lock = threading.RLock()   # every client call holds it (screens share the client)
        self._inbox = _Inbox()
        self._snapshot = Snapshot(Status(), np.zeros(0, TRACE_DTYPE), 0)

    @property
    def snapshot(self) -> Snapshot:
        return self._snapshot

    def drain(self) -> tuple[list[Event], list[Reply]]:
        events, replies = [], []
        while self._inbox.events:
            events.append(self._inbox.events.popleft())
        while self._inbox.replies:
            replies.append(self._inbox.replies.popleft())
        return events, replies

    def _execute(self, name: str, args: dict[str, Any]) -> None:
        try:
            with self.lock:
                ack = _call(self.client, name, args)
        except Exception as exc:  # a broken engine must not take the UI down with it
            ack = Ack(0, False, f"{name}: {type(exc).__name__}: {exc}")
        self._inbox.replies.append(Reply(name, args, ack))

    def _read(self, with_trace: bool) -> None:
        try:
            with self.lock:
                status = self.client.status()
                events = self.client.events()
                trace = self.client.trace(self.trace_s) if with_trace else self._snapshot.trace
        except Exception as exc:
            status = Status(state=self._snapshot.status.state, engine_alive=False,
                            fault=f"engine lost: {type(exc).__name__}: {exc}")
            events, trace = [], self._snapshot.trace
        self._inbox.events.extend(events)
        old = self._snapshot
        self._snapshot = Snapshot(status, trace, old.generation + 1,
                                  old.trace_generation + (1 if with_trace else 0))

    def shared_client(self) -> "LockedClient":
        return LockedClient(self)


class SyncLink(_BaseLink):
    """Inline calls for tests: `send` runs the command now, `poll` reads status now; time stands still."""

    def start(self) -> None:
        self._read(with_trace=True)

    def close(self) -> None:
        pass

    def send(self, command: str, /, **args: Any) -> None:
        self._execute(command, args)
        self._read(with_trace=False)  # the next key sees the state this command left

    def poll(self, with_trace: bool = True) -> None:
        self._read(with_trace)


class ThreadLink(_BaseLink):
    """One engine thread: runs queued commands, drives a virtual clock, reads status at poll_hz."""

    def __init__(self, client, *, virtual: bool, poll_hz: float = 50.0, trace_hz: float = TRACE_HZ,
                 trace_s: float = 5.0):
        super().__init__(client, trace_s=trace_s)
        self.virtual = virtual
        self.period_s = 1.0 / poll_hz
        self.trace_period_s = 1.0 / trace_hz
        self._queue: collections.deque = collections.deque()
        self._wake = threading.Event()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, name="engine-link", daemon=True)

    def start(self) -> None:
        self._read(with_trace=True)
        self._thread.start()

    def close(self) -> None:
        self._stop.set()
        self._wake.set()
        if self._thread.is_alive():
            self._thread.join(timeout=2.0)

    def send(self, command: str, /, **args: Any) -> None:
        self._queue.append((command, args))
        self._wake.set()

    def poll(self, with_trace: bool = True) -> None:
        pass  # the thread keeps the snapshot fresh

    def _loop(self) -> None:
        last = time.monotonic()
        next_trace = last
        while not self._stop.is_set():
            while self._queue:
                self._execute(*self._queue.popleft())
            now = time.monotonic()
            if self.virtual:
                self._advance(min(now - last, 0.1))
            last = now
            self._read(with_trace=now >= next_trace)
            if now >= next_trace:
                next_trace = now + self.trace_period_s
            self._wake.wait(self.period_s)
            self._wake.clear()

    def _advance(self, seconds: float) -> None:
        if seconds <= 0:
            return
        try:
            with self.lock:
                self.client.sleep(seconds)
        except Exception as exc:
            self._inbox.events.append(Event("fault", 0.0, f"engine cycle failed: {exc}"))


# Commands whose arguments the client converts (chunking, bytes) go through its named method.
_NAMED = ("load_program", "mdi")


def _call(client, name: str, args: dict[str, Any]) -> Ack:
    method = getattr(client, name, None) if name in _NAMED else None
    return method(**args) if callable(method) else client.command(name, **args)


class LockedClient:
    """The engine client for other screens (calibration): every call serialised with the link's."""

    def __init__(self, link: _BaseLink):
        self._link = link
        self._client = link.client

    def __getattr__(self, name: str):
        attr = getattr(self._client, name)
        if not callable(attr):
            return attr

        def call(*args, **kwargs):
            if name == "sleep" and not getattr(self._link, "virtual", True):
                return attr(*args, **kwargs)  # a real sleep must not hold up the link
            with self._link.lock:
                return attr(*args, **kwargs)
        return call

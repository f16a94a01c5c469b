"""ProcessClient: spawns the engine process and talks to it (pipe for commands, shared memory for the rest)."""

from __future__ import annotations

import contextlib
import dataclasses
import json
import multiprocessing as mp
import os
import signal
import sys
import threading
import time

from console.engine.api import LATER_LIMIT_S, Ack, Event, LoopStats, Status
from console.engine.client_base import ClientBase, HeartbeatWatch, event_of
from console.engine.ipc import CLIENT_BEAT, CMDS_SENT, OVERRUNS, READY, STOP, EngineShm, jog_key
from console.engine.off_cpu import off_the_cpu_of
from console.engine.rt import loop_stats
from console.engine.status_layout import IDX, unpack
from console.profile import AXES

BEAT_S = 0.025            # the client's heartbeat and its engine check run this often
ENGINE_STALL_S = 0.2      # no engine heartbeat for this long: reported lost (within 250 ms with BEAT_S)
ACK_TIMEOUT_S = 2.0
# commands the engine may finish in a later sample (commands.Later): their ack may take up to the
# engine's own limit, after which the engine refuses them itself (a reconnect can take ~2.25 s)
LATER_COMMANDS = frozenset({"reset"})
LATER_ACK_TIMEOUT_S = LATER_LIMIT_S + 1.0
START_TIMEOUT_S = 30.0
STATS_EVERY_S = 0.5


@contextlib.contextmanager
def _main_module_hidden():
    """Spawn re-imports the parent's __main__ in the child unless it cannot find it. The engine needs
    none of it (and must not load the UI's textual or python-control), so hide it while starting."""
    main = sys.modules.get("__main__")
    saved = {k: getattr(main, k) for k in ("__file__", "__spec__") if main is not None and hasattr(main, k)}
    try:
        if main is not None:
            main.__spec__ = None
            if "__file__" in saved:
                del main.__file__
        yield
    finally:
        for k, v in saved.items():
            setattr(main, k, v)


DEFERRED_SIGNALS = (signal.SIGINT, signal.SIGTERM)


@contextlib.contextmanager
def _signals_deferred():
    """Ctrl-C or SIGTERM in the middle of spawning would leave a child waiting for its start-up data
    (it prints a traceback) and no Process to stop: note them, and act on them once the spawn is done,
    where start() cleans up. Python handlers, not a signal mask: numpy's BLAS threads would take a
    process-directed signal that the main thread blocks."""
    if threading.current_thread() is not threading.main_thread():
        yield                            # only the main thread receives them (the UI starts from a worker)
        return
    pending: list[int] = []
    old = {sig: signal.signal(sig, lambda signum, _frame: pending.append(signum)) for sig in DEFERRED_SIGNALS}
    try:
        yield
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)
        for sig in pending[:1]:
            handler = old[sig]
            if callable(handler):
                handler(sig, None)       # KeyboardInterrupt, or the CLI's Terminated
            elif handler == signal.SIG_DFL:
                signal.raise_signal(sig)


class EngineStartError(RuntimeError):
    """The engine process did not come up."""


class ProcessClient(ClientBase):
    def __init__(self, profile, card_spec: str = "sim", *, realtime: bool = True, cpu: int | None = None,
                 priority: int = 50, keep_awake: bool = True):
        self.profile = profile
        self.card_spec = card_spec
        self.options = {"realtime": realtime, "cpu": cpu, "priority": priority, "keep_awake": keep_awake}
        self.proc = None
        self.shm = None
        self._conn = None
        self._seq = 0
        self._lock = threading.Lock()          # one command at a time (the UI calls from a worker thread)
        self._events: list[Event] = []
        self._events_lock = threading.Lock()
        self._event_read = 0
        self._lost = ""
        self._stop = threading.Event()
        self._watch_thread = None
        self._last_status = None
        self._stats = LoopStats()
        self._stats_at = 0.0
        self._held_jog = None                  # (axis, direction, rapid, jog_key) of the last jog acked ok
        self._held_jog_base = 0                # the renewal count when it was acked
        self._held_jog_at = 0.0                # monotonic time of its last renewal
        self._off_cpu = contextlib.ExitStack()  # our threads kept off the engine's CPU while it runs

    # --- lifecycle ---
    def start(self) -> None:
        if self.proc is not None:
            return
        from console.engine.process_main import engine_main
        ctx = mp.get_context("spawn")
        child = None
        try:
            with _signals_deferred():      # a Ctrl-C or SIGTERM lands after this block, then is cleaned up
                self.shm = EngineShm.create(self.profile.sample_hz)
                self._conn, child = ctx.Pipe(duplex=True)
                self.proc = ctx.Process(target=engine_main, name="mill-engine", daemon=True,
                                        args=(self.profile, self.card_spec, self.shm.name, child, self.options))
                with _main_module_hidden():
                    self.proc.start()
            child.close()
            self._wait_ready()
            # the engine is pinned now: our threads (and those started later, which inherit it) keep off its CPU
            self._off_cpu.enter_context(off_the_cpu_of(self.proc.pid))
            # its first status (published before READY): a later read that finds the seqlock busy (the
            # engine stopped inside a publish) keeps this one until the watch says the engine is lost
            self.status()
        except BaseException:              # nobody will call close() on a client that did not start
            if child is not None:
                child.close()
            self._abandon()
            raise
        self._watch_thread = threading.Thread(target=self._watch, name="engine-watch", daemon=True)
        self._watch_thread.start()

    def _wait_ready(self) -> None:
        deadline = time.monotonic() + START_TIMEOUT_S
        while not self.shm.ctrl[READY]:
            if self._conn.poll(0):
                _, _, reason = self._conn.recv()
                raise EngineStartError(f"engine did not start: {reason}")
            if not self.proc.is_alive():
                raise EngineStartError(f"engine process exited at start (code {self.proc.exitcode})")
            if time.monotonic() > deadline:
                raise EngineStartError("engine process did not start in time")
            time.sleep(0.01)

    def close(self) -> None:
        if self.proc is None:
            return
        self._stop.set()
        if self.proc.is_alive():
            try:
                with self._lock:
                    self._conn.send((0, "shutdown", {}))
                    self.shm.ctrl[CMDS_SENT] += 1
            except (OSError, BrokenPipeError):
                pass
            self.shm.ctrl[STOP] = 1
            self.proc.join(3.0)
        if self.proc.is_alive():
            self._kill()
        if self._watch_thread is not None:
            self._watch_thread.join(1.0)
        self._off_cpu.close()
        self._conn.close()
        self.shm.close()
        self.proc = None
        self._lost = "engine closed"

    def __enter__(self):
        self.start()
        return self

    def __exit__(self, *exc):
        self.close()

    def _abandon(self) -> None:
        """A failed start: nothing left behind (process, pipe, shared memory)."""
        if self.proc is not None and self.proc.pid is not None:   # an interrupted start may not have spawned
            self.proc.join(1.0)
            if self.proc.is_alive():
                self._kill()
        self._off_cpu.close()
        if self._conn is not None:
            self._conn.close()
        if self.shm is not None:
            self.shm.close()
        self.proc = self._conn = self.shm = None

    def _kill(self) -> None:
        self.proc.kill()
        self.proc.join(2.0)

    def kill_engine(self) -> None:
        """Tests: the engine dies as if it crashed."""
        os.kill(self.proc.pid, signal.SIGKILL)

    def stop_heartbeat(self) -> None:
        """Tests: the client's heartbeat stops, as when the UI freezes or dies."""
        self._stop.set()

    # --- the watchdog thread: our heartbeat out, the engine's checked ---
    def _watch(self) -> None:
        engine = HeartbeatWatch(ENGINE_STALL_S, time.monotonic())
        ctrl, vec_hb = self.shm.ctrl, IDX["heartbeat"]
        while not self._stop.wait(BEAT_S):
            ctrl[CLIENT_BEAT] += 1
            now = time.monotonic()
            if not self.proc.is_alive():
                self._report_lost(f"engine lost: process exited (code {self.proc.exitcode})")
                return
            stalled = engine.see(float(self.shm.vec[vec_hb]), now)
            if stalled and not self._lost:
                self._report_lost(f"engine lost: no heartbeat for {1000 * (now - engine.last_change_s):.0f} ms")
            elif not stalled and self._lost.startswith("engine lost: no heartbeat"):
                self._lost = ""
                self._push(Event("warning", 0.0, "engine heartbeat is back after a stall"))

    def _report_lost(self, reason: str) -> None:
        self._lost = reason
        self._push(Event("fault", 0.0, reason))

    def _push(self, event: Event) -> None:
        with self._events_lock:
            self._events.append(event)

    # --- the API ---
    def jog(self, axis, direction, rapid=False):
        """A held key's jog: the first through the pipe; its renewals through shared memory, unacked.

        A renewal costs the engine's sample a few us instead of a pipe read, a command and an ack
        (the cycle's p99 at 1 kHz was its command samples, issue 17). Only while nothing else was
        sent since the jog was acked, the engine refused none of its renewals, and the last one is
        fresh (half the jog's time-to-live): otherwise the pipe, and jog()'s own answer.
        """
        held, now = self._held_jog, time.monotonic()
        if (held is not None and held[:3] == (axis, direction, bool(rapid)) and not self._lost
                and now - self._held_jog_at < 0.5 * self.profile.jog_ttl_s):
            with self._lock:
                if self._held_jog is held and self.shm.jog_refused() <= self._held_jog_base:
                    self.shm.renew_jog(held[3])
                    self._held_jog_at = now
                    return Ack(0, True, "")
        ack = self.command("jog", axis=axis, direction=direction, rapid=rapid)
        if ack.ok and axis in AXES:
            with self._lock:
                self._held_jog = (axis, direction, bool(rapid), jog_key(AXES.index(axis), direction, bool(rapid)))
                self._held_jog_base, self._held_jog_at = self.shm.jog_renewals(), now
        return ack

    def command(self, name: str, /, **args) -> Ack:
        self._held_jog = None                  # any command may change what a renewal would renew
        routed = self._client_side(name, args)
        if routed is not None:
            return routed
        if self._lost:
            return Ack(0, False, self._lost)
        with self._lock:
            self._seq += 1
            seq = self._seq
            try:
                self._conn.send((seq, name, args))
                self.shm.ctrl[CMDS_SENT] += 1          # after the bytes are in the pipe
                deadline = time.monotonic() + (LATER_ACK_TIMEOUT_S if name in LATER_COMMANDS else ACK_TIMEOUT_S)
                while time.monotonic() < deadline:
                    if self._conn.poll(0.05):
                        got, ok, reason = self._conn.recv()
                        if got == seq:
                            return Ack(seq, ok, reason)
                    elif self._lost:
                        break
            except (OSError, EOFError, BrokenPipeError) as exc:
                return Ack(seq, False, f"engine lost: {exc}")
        return Ack(seq, False, self._lost or "engine did not answer in time")

    def status(self) -> Status:
        snap = self.shm.snapshot() if self.shm is not None and self.shm.vec is not None else None
        if snap is None:                      # closed, or the writer kept the seqlock busy
            last = self._last_status
            if last is None:
                return Status(engine_alive=False, fault=self._lost or ("engine status unreadable" if self.proc
                                                                       is not None else "engine not started"))
            if self._lost:
                return dataclasses.replace(last, engine_alive=False, enabled=False, fault=self._lost)
            return last
        seq, vec, text = snap
        txt = json.loads(text) if text else {}
        now = time.monotonic()
        if now - self._stats_at > STATS_EVERY_S:
            self._stats_at = now
            self._stats = loop_stats(self.shm.recent_timing(), self.profile.sample_hz, txt.get("policy", ""),
                                     int(self.shm.ctrl[OVERRUNS]))
        alive = not self._lost
        st = unpack(vec, txt, seq=seq, loop=self._stats, alive=alive, lost_reason=self._lost)
        self._last_status = st
        return st

    def events(self) -> list[Event]:
        if self.shm is not None and self.shm.ctrl is not None:
            self._event_read, raw, lost = self.shm.take_events(self._event_read)
            fresh = [event_of(e) for e in raw]
            if lost:
                fresh.insert(0, Event("warning", 0.0, f"{lost} engine events were lost (client too slow)"))
            with self._events_lock:
                self._events.extend(fresh)
        with self._events_lock:
            out, self._events = self._events, []
        return out

    def trace(self, seconds: float | None = None):
        return self.shm.trace.last(seconds, self.profile.sample_hz)

    def sleep(self, seconds: float) -> None:
        time.sleep(seconds)

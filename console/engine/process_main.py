"""The engine process: real-time setup, then the fixed cycle on the real clock until told to stop."""

from __future__ import annotations

import json
import os
import time

from console.cards.factory import open_card
from console.engine.client_base import CLIENT_TIMEOUT_S, HeartbeatWatch
from console.engine.cycle import Engine
from console.engine.commands import renew_jog
from console.engine.dispatch import Later, handle, poll
from console.engine.frame_gap import ACKS, COLLECTOR, COMMANDS, PUBLISH as PUBLISHED, SLEEP
from console.engine.ipc import CLIENT_BEAT, CMDS_SENT, ENGINE_PID, GC_COLLECTIONS, JOG_RENEWALS, OVERRUNS, \
    READY, STOP, EngineShm, jog_of_key
from console.engine.keep_awake import KeepAwake, keep_cpu_awake
from console.engine.memory_reserve import reserve_memory
from console.engine.phases import PUBLISH
from console.engine.rt import IdleCollector, freeze_collector, leave_realtime, lock_memory, setup_realtime, \
    wait_until
from console.engine.status_layout import LINE, texts

COMMANDS_PER_SAMPLE = 4      # at most this many queued commands are handled in one sample
COMMAND_SHARE = 0.5          # and none is started later than this fraction of the period after its start
LINGER_AFTER_CLIENT_S = 1.0  # the client is gone and the machine is off: exit after this


def preload() -> None:
    """Import now what the loop would otherwise import on first use (the planner, at the first run or
    MDI): an import inside the loop is tens of ms without a frame to the card (issue 20)."""
    from console.motion import Planner  # noqa: F401  (the package imports its modules on first use: PEP 562)


def engine_main(profile, card_spec: str, shm_name: str, conn, options: dict) -> None:
    """Entry point of the spawned process (must stay importable without the UI or python-control)."""
    shm = EngineShm.attach(shm_name, profile.sample_hz)
    try:
        try:
            preload()
            card = open_card(card_spec, profile)
            card.open()
            eng = Engine(profile, card)
        except Exception as exc:             # tell the client why, instead of a bare exit code
            conn.send((0, False, f"{type(exc).__name__}: {exc}"))
            return
        policy, warning, keeper = _realtime(options)
        eng.policy = policy
        if warning:
            eng.emit("warning", f"engine: {warning}")
        shm.ctrl[ENGINE_PID] = os.getpid()
        try:
            _loop(eng, shm, conn)
        finally:
            _shutdown(eng, keeper)      # also when the loop dies of an exception: DAC 0, enable off
    finally:
        try:
            conn.close()
        finally:
            shm.close()


def _handle_commands(eng, conn, acks: list, later: list, pending: int, until_s: float, clock) -> tuple[bool, int]:
    """Up to COMMANDS_PER_SAMPLE of the `pending` commands (seq, name, args); acks wait in `acks`, a
    command that finishes in a later sample (a card's reset) in `later`.

    One at least; no further one once clock() passes until_s: the rest wait in the pipe for the next
    sample, so that this one's frame goes out on time. Returns (False to shut down, commands taken).
    """
    taken = 0
    for k in range(min(pending, COMMANDS_PER_SAMPLE)):
        if k and clock() > until_s:
            break
        try:
            seq, name, args = conn.recv()
        except (EOFError, OSError):
            eng.lose_client()
            return True, taken
        taken += 1
        eng.frame_gaps.command = name
        if name == "shutdown":
            acks.append((seq, True, ""))
            return False, taken
        result = handle(eng, name, args)
        if isinstance(result, Later):
            later.append((seq, name, result))
        else:
            _ack(eng, acks, seq, name, result)
    return True, taken


def _poll_later(eng, acks: list, later: list) -> None:
    """Commands that finish across samples: ack the ones that have their outcome now."""
    for item in list(later):
        seq, name, cmd = item
        result = poll(cmd)
        if result is not None:
            later.remove(item)
            _ack(eng, acks, seq, name, result)


def _ack(eng, acks: list, seq: int, name: str, result: tuple[bool, str]) -> None:
    ok, reason = result
    if not ok:
        eng.emit("ack", f"{name} refused: {reason}", seq=seq, command=name, reason=reason)
    acks.append((seq, ok, reason))


def _send_acks(eng, conn, acks: list) -> None:
    """After publishing, so a client that has its ack also sees the command's effect in the status."""
    try:
        for ack in acks:
            conn.send(ack)
    except (BrokenPipeError, OSError):
        eng.lose_client()
    acks.clear()


def _take_jog_renewal(eng, shm, count: int) -> None:
    """The held jog key's renewal `count` (ipc.JOG_RENEWALS): renewed, or refused into JOG_REFUSED."""
    jog = jog_of_key(shm.jog_renewal_key())
    eng.frame_gaps.command = "jog renewal"
    if jog is None or not renew_jog(eng, *jog):
        shm.refuse_jog_renewal(count)


def _publish(eng, shm, text_gen) -> int:
    text = None
    if eng.text_gen != text_gen:
        text = json.dumps(texts(eng)).encode()
    published = shm.publish_engine(eng, text)
    shm.trace.append(eng.time_s, eng.servo_ref, eng.actual, eng.ferr, eng.dac, published[LINE])
    events = eng.events
    while events:
        kind, t_s, msg, data = events.popleft()
        shm.put_event(kind, t_s, msg, data)
    return eng.text_gen


def _realtime(options: dict) -> tuple[str, str, KeepAwake]:
    """(policy, warning, keeper): memory locked and reserved, SCHED_FIFO and the CPU, that CPU kept awake.

    Only now: the start-up is a CPU burst (locking the memory faults in every page) that, at
    SCHED_FIFO on the shared CPU, would hold off every other engine there for as long (issue 20).
    """
    if not options.get("realtime", True):
        return "normal (real time not requested)", "", KeepAwake(None, "real time not requested")
    locked = lock_memory()
    unreserved = reserve_memory()            # after the lock: the reserve's pages are locked as they are touched
    policy, warning = setup_realtime(options.get("cpu"), options.get("priority", 50))
    policy += ", memory locked" if not locked else f" ({locked})"
    policy += ", memory reserved" if not unreserved else f" ({unreserved})"
    keeper, awake = keep_cpu_awake(options.get("keep_awake", True))
    return policy + awake, "; ".join(w for w in (warning, locked) if w), keeper


def _loop(eng, shm, conn) -> None:
    period_s = eng.period_s
    command_s = COMMAND_SHARE * period_s
    ctrl, words = shm.ctrl, shm.words                    # words: the same control words, indexed without numpy
    clock, clock_ns = time.perf_counter, time.perf_counter_ns
    cpu_clock = time.thread_time
    phases = eng.phase_ns
    gaps = eng.frame_gaps                  # a warned gap says where in the loop its time went
    gaps.read_ns = phases
    collector = IdleCollector(period_s)
    client = HeartbeatWatch(CLIENT_TIMEOUT_S)
    parent = os.getppid()
    text_gen = -1
    overrun = False
    lost_since_s = None
    acks: list = []
    later: list = []                                     # (seq, name, Later): commands finishing across samples
    received = 0
    jog_renewals = words[JOG_RENEWALS]
    text_gen = _publish(eng, shm, text_gen)
    freeze_collector()
    ctrl[READY] = 1
    t0 = clock()
    deadline = t0 + period_s
    while not words[STOP]:
        start = wait_until(deadline, clock)
        gaps.marks[SLEEP], gaps.late_s = start, start - deadline
        cpu0 = gaps.cpu_s = cpu_clock()                  # the frame gaps' CPU clock too (one syscall)
        eng.cycle(start - t0, overrun, start - deadline)  # steps 1-6
        pending = words[CMDS_SENT] - received
        running = True
        if words[JOG_RENEWALS] != jog_renewals:         # step 7: a held jog key's renewal (no pipe, no ack)
            jog_renewals = words[JOG_RENEWALS]
            _take_jog_renewal(eng, shm, jog_renewals)
        if later or pending:                             # then a few commands, then publish
            if later:
                _poll_later(eng, acks, later)
            if pending:
                running, taken = _handle_commands(eng, conn, acks, later, pending, deadline + command_s, clock)
                received += taken
            gaps.mark(COMMANDS)
        p0 = clock_ns()
        text_gen = _publish(eng, shm, text_gen)
        p1 = clock_ns()
        phases[PUBLISH] = p1 - p0
        gaps.marks[PUBLISHED] = p1 * 1e-9
        if acks:
            _send_acks(eng, conn, acks)
            gaps.mark(ACKS)
        if not running:
            break
        now_s = start - t0
        if client.see(words[CLIENT_BEAT], now_s) or (eng.sample % 64 == 0 and os.getppid() != parent):
            eng.lose_client()
        if eng.client_lost and not eng.enabled:
            lost_since_s = now_s if lost_since_s is None else lost_since_s
            if now_s - lost_since_s > LINGER_AFTER_CLIENT_S:
                break
        end = clock()
        shm.put_timing((start - deadline) * 1e6, (cpu_clock() - cpu0) * 1e6, phases)
        deadline += period_s
        if collector.maybe_collect(end, deadline, clock):  # garbage, if any, where the sample has slack
            ctrl[GC_COLLECTIONS] = collector.collections
            end = clock()
        gaps.marks[COLLECTOR] = end
        overrun = end > deadline                         # this sample ran into the next one's slot
        if overrun:
            ctrl[OVERRUNS] += 1
            missed = int((end - deadline) / period_s)
            deadline += missed * period_s               # skip the slots already lost, keep the grid


def _shutdown(eng, keeper: KeepAwake) -> None:
    eng.drop_amps()
    try:
        eng.card.write([0, 0, 0], False)
        eng.card.close()
    except Exception:
        pass
    keeper.stop()
    leave_realtime()        # the interpreter's teardown must not run at SCHED_FIFO (see engine_main)

"""Shared memory between the engine process and its client: seqlock status, heartbeats, events, timing, trace."""

from __future__ import annotations

import json
import os
import secrets
import struct
from multiprocessing import shared_memory

import numpy as np

from console.engine.phases import PHASES
from console.engine.status_layout import VECTOR_LEN, StatusPacker
from console.pids import pid_alive
from console.engine.trace import TraceRing, trace_nbytes, trace_rows

# control words (int64)
(HEAD, TAIL, CLIENT_BEAT, ENGINE_PID, READY, EVENTS_WRITTEN, TIMING_WRITTEN, TEXT_LEN, STOP, OVERRUNS,
 CMDS_SENT, OWNER_PID) = range(12)   # CMDS_SENT: the client counts commands it sent, so the engine polls no pipe
GC_COLLECTIONS = 12     # the engine's idle-point garbage collections so far (rt.IdleCollector)
# A held jog key's renewals, without the pipe: the client writes the jog's key (jog_key), then counts it in
# JOG_RENEWALS; the engine renews the jog if it is still the one that key names, else it writes the
# count it refused into JOG_REFUSED and the client's next jog goes through the pipe (commands.renew_jog).
JOG_RENEWALS, JOG_KEY, JOG_REFUSED = 13, 14, 15
CTRL_WORDS = 16
TEXT_BYTES = 4096
EVENT_SLOTS = 1024
EVENT_SLOT_BYTES = 1024
# per sample: lateness, CPU, and the time of each phase (cycle.py) in ns
TIMING_DTYPE = np.dtype([("lateness_us", np.float32), ("cpu_us", np.float32)]
                        + [(f"{p}_ns", np.int32) for p in PHASES])
TIMING_ROW = struct.Struct(f"=ff{len(PHASES)}i")
assert TIMING_ROW.size == TIMING_DTYPE.itemsize


class EngineShm:
    """One shared-memory segment, laid out as: control | status vector | texts | events | timing | trace."""

    def __init__(self, shm: shared_memory.SharedMemory, sample_hz: float, owner: bool):
        self.shm = shm
        self.owner = owner
        buf = shm.buf
        self.rows = trace_rows(sample_hz)
        off = 0
        self.ctrl = np.ndarray((CTRL_WORDS,), np.int64, buf, off)
        self._words = buf[off:off + CTRL_WORDS * 8].cast("q")    # the engine's per-sample path (no numpy)
        off += CTRL_WORDS * 8
        self._vec_offset = off
        self.vec = np.ndarray((VECTOR_LEN,), np.float64, buf, off)
        off += VECTOR_LEN * 8
        self.text = np.ndarray((TEXT_BYTES,), np.uint8, buf, off)
        off += TEXT_BYTES
        self.events = np.ndarray((EVENT_SLOTS, EVENT_SLOT_BYTES), np.uint8, buf, off)
        self.event_len = np.ndarray((EVENT_SLOTS,), np.int32, buf, off + EVENT_SLOTS * EVENT_SLOT_BYTES)
        off += EVENT_SLOTS * (EVENT_SLOT_BYTES + 4)
        self.timing = np.ndarray((self.rows,), TIMING_DTYPE, buf, off)
        self._timing_offset = off
        off += self.rows * TIMING_DTYPE.itemsize
        self.trace = TraceRing(self.rows, buf[off:off + trace_nbytes(self.rows)])
        self._buf = buf
        self._status = StatusPacker()
        self._timing_into = TIMING_ROW.pack_into

    @staticmethod
    def size(sample_hz: float) -> int:
        rows = trace_rows(sample_hz)
        return (CTRL_WORDS * 8 + VECTOR_LEN * 8 + TEXT_BYTES + EVENT_SLOTS * (EVENT_SLOT_BYTES + 4)
                + rows * TIMING_DTYPE.itemsize + trace_nbytes(rows))

    @classmethod
    def create(cls, sample_hz: float) -> "EngineShm":
        """A new segment named for this instance (mill-console-<pid>-<random>); stale ones go first."""
        remove_stale_segments()
        shm = shared_memory.SharedMemory(name=segment_name(), create=True, size=cls.size(sample_hz))
        shm.buf[:] = b"\0" * len(shm.buf)
        seg = cls(shm, sample_hz, owner=True)
        seg.ctrl[OWNER_PID] = os.getpid()
        return seg

    @classmethod
    def attach(cls, name: str, sample_hz: float) -> "EngineShm":
        return cls(shared_memory.SharedMemory(name=name), sample_hz, owner=False)

    @property
    def name(self) -> str:
        return self.shm.name

    def close(self) -> None:
        """Unmap; the owner (and anyone outliving a dead owner) also removes the segment."""
        # numpy views and memoryviews hold the buffer: drop them before closing the mapping
        if self.trace is not None:
            self.trace.release()
            self._words.release()
        self.ctrl = self.vec = self.text = self.events = self.event_len = self.timing = self.trace = None
        self._buf = self._words = None
        try:
            self.shm.close()
        except BufferError:
            return
        if self.owner or not pid_alive(owner_of(self.shm.name)):
            try:             # the engine removes it too when its owner died without doing so (kill -9)
                self.shm.unlink()
            except FileNotFoundError:
                pass

    # --- seqlock (LinuxCNC's head/tail pair): the writer bumps head, writes, sets tail = head ---
    def publish(self, vec: np.ndarray, text: bytes | None) -> None:
        ctrl = self.ctrl
        n = int(ctrl[HEAD]) + 1
        ctrl[HEAD] = n
        self.vec[:] = vec
        self._status.forget()                  # the packer's frame gaps are overwritten too
        if text is not None:
            k = min(len(text), TEXT_BYTES)
            self.text[:k] = np.frombuffer(text[:k], np.uint8)
            ctrl[TEXT_LEN] = k
        ctrl[TAIL] = n

    def publish_engine(self, eng, text: bytes | None) -> tuple:
        """publish() straight from the engine's numbers: one struct.pack_into under the seqlock.

        Returns the values published up to the frame gaps (status_layout.head_values).
        """
        words = self._words
        n = words[HEAD] + 1
        words[HEAD] = n
        published = self._status.pack_into(eng, self._buf, self._vec_offset)
        if text is not None:
            k = min(len(text), TEXT_BYTES)
            self.text[:k] = np.frombuffer(text[:k], np.uint8)
            words[TEXT_LEN] = k
        words[TAIL] = n
        return published

    @property
    def words(self) -> memoryview:
        """The control words as a memoryview of int64: the engine's loop indexes them directly (no call)."""
        return self._words

    # --- jog renewals (engine side: read the count each sample, the key only when it moved) ---
    def jog_renewals(self) -> int:
        return self._words[JOG_RENEWALS]

    def jog_renewal_key(self) -> int:
        return self._words[JOG_KEY]

    def refuse_jog_renewal(self, count: int) -> None:
        self._words[JOG_REFUSED] = count

    # --- jog renewals (client side) ---
    def renew_jog(self, key: int) -> int:
        """Post a renewal of the jog `key` names; returns its count (refused once jog_refused() reaches it)."""
        words = self._words
        words[JOG_KEY] = key                   # the key first: a count the engine sees has its key in place
        count = words[JOG_RENEWALS] + 1
        words[JOG_RENEWALS] = count
        return count

    def jog_refused(self) -> int:
        return self._words[JOG_REFUSED]

    def snapshot(self, tries: int = 1000) -> tuple[int, np.ndarray, bytes] | None:
        """A consistent copy (seq, vector, text bytes), or None if the writer kept it busy."""
        ctrl = self.ctrl
        for _ in range(tries):
            tail = int(ctrl[TAIL])
            vec = self.vec.copy()
            k = int(ctrl[TEXT_LEN])
            text = self.text[:k].tobytes()
            if int(ctrl[HEAD]) == tail:        # no write began since the last one finished
                return tail, vec, text
        return None

    # --- events ring: the engine appends, the client reads from its own index ---
    def put_event(self, kind: str, t_s: float, text: str, data: dict) -> None:
        raw = json.dumps([kind, t_s, text, data], default=_plain).encode()
        if len(raw) > EVENT_SLOT_BYTES:
            raw = json.dumps([kind, t_s, text[:400], {}]).encode()[:EVENT_SLOT_BYTES]
        n = int(self.ctrl[EVENTS_WRITTEN])
        k = n % EVENT_SLOTS
        self.events[k, :len(raw)] = np.frombuffer(raw, np.uint8)
        self.event_len[k] = len(raw)
        self.ctrl[EVENTS_WRITTEN] = n + 1

    def take_events(self, read: int) -> tuple[int, list, int]:
        """Events from index `read` on: (new read index, [(kind, t, text, data)], how many were lost)."""
        written = int(self.ctrl[EVENTS_WRITTEN])
        lost = max(0, written - read - EVENT_SLOTS)
        out = []
        for n in range(read + lost, written):
            k = n % EVENT_SLOTS
            raw = self.events[k, :int(self.event_len[k])].tobytes()
            try:
                out.append(tuple(json.loads(raw)))
            except ValueError:
                lost += 1                      # overwritten while reading
        return written, out, lost

    # --- loop timing ring: one row per sample ---
    def put_timing(self, lateness_us: float, cpu_us: float, phases_ns=(0,) * len(PHASES)) -> None:
        words = self._words
        n = words[TIMING_WRITTEN]
        self._timing_into(self._buf, self._timing_offset + (n % self.rows) * TIMING_ROW.size, lateness_us,
                          cpu_us, *phases_ns)
        words[TIMING_WRITTEN] = n + 1

    def recent_timing(self) -> np.ndarray:
        n = int(self.ctrl[TIMING_WRITTEN])
        if n <= self.rows:
            return self.timing[:n].copy()
        return self.timing.copy()


def jog_key(axis: int, direction: int, rapid: bool) -> int:
    """One int64 for a continuous jog: axis 0-2, direction +1/-1, rapid or not (never 0: 0 is no key)."""
    return 1 + axis * 4 + (2 if direction > 0 else 0) + (1 if rapid else 0)


def jog_of_key(key: int) -> tuple[int, int, bool] | None:
    """(axis, direction, rapid) of a jog_key, None for anything else."""
    if not 1 <= key <= 12:
        return None
    k = key - 1
    return k // 4, (1 if k & 2 else -1), bool(k & 1)


def _plain(value):
    if hasattr(value, "item"):
        return value.item()
    if hasattr(value, "tolist"):
        return value.tolist()
    return str(value)


SEGMENT_PREFIX = "mill-console-"
SHM_DIR = "/dev/shm"


def segment_name() -> str:
    """mill-console-<owner pid>-<random>: one per instance, and whose it is can be read off the name."""
    return f"{SEGMENT_PREFIX}{os.getpid()}-{secrets.token_hex(4)}"


def owner_of(name: str) -> int | None:
    rest = name.lstrip("/")
    if not rest.startswith(SEGMENT_PREFIX):
        return None
    try:
        return int(rest[len(SEGMENT_PREFIX):].split("-", 1)[0])
    except ValueError:
        return None


def remove_stale_segments() -> list[str]:
    """Remove the segments of instances whose owner process is gone (killed before it could); their names."""
    try:
        names = [n for n in os.listdir(SHM_DIR) if n.startswith(SEGMENT_PREFIX)]
    except OSError:
        return []
    removed = []
    for name in names:
        if not pid_alive(owner_of(name)):
            try:
                os.unlink(os.path.join(SHM_DIR, name))
                removed.append(name)
            except OSError:
                pass
    return removed

"""The engine cycle's golden runs: the seed's programs on the virtual clock, recorded sample for sample.

A golden run homes, jogs, then runs a program of the seed (Fig. 3.10's logo,
Fig. 3.8) through the engine on the SimCard, and records per sample the DAC
counts, the enable, the raw encoder counters, and a digest of the trace row
and of the status vector; plus every event and every text change.

So that the golden tests the cycle and nothing else, the inputs the cycle
does not own are frozen beside it: the profile (golden/lc30a.toml), the
decoded blocks, and the motion planner's output, tick by tick (the replay
planner gives them back in the same order). A change in the decoder, the
planner or a shipped profile does not move the golden; a change in the
cycle, the servo loop, the sources, the status or the trace does.

Record (only from a cycle known to be right): python tests/engine/golden_cycle.py
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

import numpy as np

GOLDEN = Path(__file__).resolve().parent / "golden"
DATA = Path(__file__).resolve().parents[1] / "data"
# name -> (program file, work offset, sample rate override or None)
RUNS = {
    "fig3_10_logo": ("fig3_10_logo.nc", (0.0, 0.0, -1.0), None),
    "fig3_8": ("fig3_8.nc", (0.0, 0.0, -1.0), None),
}
CHECKPOINT_EVERY = 500      # a digest of the run so far, and a full trace row, every this many samples
PLANNER_FIELDS = ("ref", "path_ref", "vel", "acc")
PLANNER_SCALARS = ("line", "block_index", "feed_per_min", "distance_to_go")
CALLS = ("tick", "set_feed_override", "set_rapid_override", "set_single_block", "hold", "resume", "step",
         "abort")


def golden_profile(rate_hz=None):
    import dataclasses

    from console.profile.loader import load_profile
    profile = load_profile(GOLDEN / "lc30a.toml")
    return profile if rate_hz is None else dataclasses.replace(profile, sample_hz=rate_hz)


# ---------------------------------------------------------------------- the planner, recorded and replayed
class PlannerTape:
    """Every call the engine made on one planner, with the planner's outputs after it."""

    def __init__(self):
        self.calls: list[int] = []
        self.more: list[bool] = []
        self.vectors: list[list[float]] = []     # ref, path_ref, vel, acc (12 floats)
        self.scalars: list[list[float]] = []     # line, block_index, feed_per_min, distance_to_go
        self.states: list[str] = []
        self.events: dict[int, list] = {}

    def note(self, call: str, more, planner) -> None:
        self.calls.append(CALLS.index(call))
        self.more.append(bool(more))
        self.vectors.append([float(v) for f in PLANNER_FIELDS for v in getattr(planner, f)])
        self.scalars.append([float(getattr(planner, f)) for f in PLANNER_SCALARS])
        self.states.append(planner.state.name)

    def arrays(self, prefix: str) -> dict:
        return {f"{prefix}calls": np.array(self.calls, np.int8), f"{prefix}more": np.array(self.more, bool),
                f"{prefix}vectors": np.array(self.vectors, np.float64).reshape(-1, 12),
                f"{prefix}scalars": np.array(self.scalars, np.float64).reshape(-1, 4),
                f"{prefix}states": np.array(self.states, dtype="U12")}


class RecordingPlanner:
    """The real planner, each call noted on a tape (the first note: the state before any call)."""

    def __init__(self, inner, tape: PlannerTape):
        self._inner, self._tape = inner, tape
        tape.note("tick", True, inner)

    def __getattr__(self, name):
        attr = getattr(self._inner, name)
        if name in CALLS:
            def call(*args):
                more = attr(*args)
                self._tape.note(name, more, self._inner)
                return more
            return call
        if name == "pop_events":
            def pop():
                events = attr()
                if events:
                    self._tape.events[len(self._tape.calls) - 1] = [list(e) for e in events]
                return events
            return pop
        return attr


class ReplayPlanner:
    """Gives back a tape: each call must be the one recorded at that point (else the run drifted)."""

    def __init__(self, tape: dict, prefix: str):
        from console.motion.controls import PlannerState
        self._states = PlannerState
        self._calls = tape[f"{prefix}calls"]
        self._more = tape[f"{prefix}more"]
        self._vectors = tape[f"{prefix}vectors"]
        self._scalars = tape[f"{prefix}scalars"]
        self._state_names = tape[f"{prefix}states"]
        self._events = {int(k): [tuple(e) for e in v] for k, v in tape[f"{prefix}events"].items()}
        self._k = -1
        self._load(0)

    def _load(self, k: int) -> bool:
        self._k = k
        v = self._vectors[k].tolist()
        self.ref, self.path_ref, self.vel, self.acc = (np.array(v[i:i + 3]) for i in (0, 3, 6, 9))
        self.ref_tuple, self.path_ref_tuple = tuple(v[0:3]), tuple(v[3:6])
        self.vel_tuple, self.acc_tuple = tuple(v[6:9]), tuple(v[9:12])
        line, block, self.feed_per_min, self.distance_to_go = self._scalars[k].tolist()
        self.line, self.block_index = int(line), int(block)
        self.state = self._states[str(self._state_names[k])]
        return bool(self._more[k])

    def _call(self, name: str):
        k = self._k + 1
        if k >= len(self._calls) or CALLS[int(self._calls[k])] != name:
            want = CALLS[int(self._calls[k])] if k < len(self._calls) else "nothing"
            raise AssertionError(f"planner call {k}: the engine called {name}, the golden run called {want}")
        return self._load(k)

    def pop_events(self):
        return list(self._events.get(self._k, ()))

    def __getattr__(self, name):
        if name in CALLS:
            return lambda *args: self._call(name)
        raise AttributeError(name)


# ---------------------------------------------------------------------- the card, watched
class WatchedCard:
    """The SimCard, each reading's counters and each write kept."""

    def __init__(self, inner):
        self.inner, self.name = inner, inner.name
        self.counters: list = []
        self.writes: list = []

    def open(self):
        self.inner.open()

    def close(self):
        self.inner.close()

    def read(self):
        rd = self.inner.read()
        self.counters.append(list(rd.counters))
        return rd

    def write(self, dac_counts, enable):
        self.writes.append((list(dac_counts), bool(enable)))
        self.inner.write(dac_counts, enable)

    def __getattr__(self, name):
        if name == "inner" or name.startswith("__"):
            raise AttributeError(name)
        return getattr(self.inner, name)


# ---------------------------------------------------------------------- the run
def _status_digest_slices():
    """The status vector less the frame-gap fields (wall-clock time, even on the virtual clock)."""
    from console.engine.status_layout import FIELDS, VECTOR_LEN
    skip = set()
    for name in ("frame_gap_ms", "frame_gap_run_ms", "frame_gaps_ms"):
        first, n = FIELDS[name]
        skip.update(range(first, first + n))
    return np.array([i for i in range(VECTOR_LEN) if i not in skip])


def _blocks_for(name: str, profile):
    """The decoded blocks: frozen in the golden (the decoder is not under test here)."""
    from console.gcode.canon import BLOCK_DTYPE
    stored = np.load(GOLDEN / f"{name}.blocks.npy")
    out = np.zeros(len(stored), BLOCK_DTYPE)
    for field in stored.dtype.names:
        if field in BLOCK_DTYPE.names:
            out[field] = stored[field]
    return out


def _decode(path: Path, offset, profile):
    from console.gcode.verify import verify_program
    start = tuple(profile.axes[a].homing.offset for a in "xyz")
    report = verify_program(path, profile, start=start, work_offsets=[offset], estimate=False)
    assert report.ok and report.within_soft_limits, [str(e) for e in report.program.errors]
    return report.program.blocks


def run(name: str, *, tape: dict | None = None) -> dict:
    """One golden run. tape None: the real planner, recorded; else the recorded planner replayed."""
    from console.cards.sim import SimCard
    from console.engine import connect
    from console.engine.status_layout import VECTOR_LEN, pack, texts

    file, offset, rate = RUNS[name]
    profile = golden_profile(rate)
    blocks = _decode(DATA / file, offset, profile) if tape is None else _blocks_for(name, profile)
    card = WatchedCard(SimCard(profile))
    client = connect(profile, virtual=True, card=card)
    eng = client.engine
    tapes: list[PlannerTape] = []

    def factory(prof, blks, start):
        from console.engine.program import make_planner
        if tape is not None:
            tapes.append(None)
            return ReplayPlanner(tape, f"p{len(tapes) - 1}_")
        tapes.append(PlannerTape())
        return RecordingPlanner(make_planner(prof, blks, start), tapes[-1])

    eng.planner_factory = factory
    keep = _status_digest_slices()
    vec = np.zeros(VECTOR_LEN)
    whole = hashlib.sha256()
    row_digest, checkpoints, rows, text_changes = [], [], [], []
    last_text = [-1]

    def each(e):
        row = client.trace_ring.data[(client.trace_ring.written - 1) % client.trace_ring.rows]
        pack(e, vec)
        h = hashlib.blake2b(row.tobytes() + vec[keep].tobytes(), digest_size=8).digest()
        whole.update(h)
        row_digest.append(h)
        if e.sample % CHECKPOINT_EVERY == 0:
            checkpoints.append(whole.hexdigest())
            rows.append(row.copy())
        if e.text_gen != last_text[0]:
            last_text[0] = e.text_gen
            text_changes.append([e.sample, json.dumps(texts(e), sort_keys=True)])

    client.on_cycle = each
    events = []
    try:
        each(eng)                                   # the seating sample ran in connect()
        _drive(client, blocks, events, name)
    finally:
        client.close()
    out = {
        "dac": np.array([w[0] for w in card.writes], np.int16).reshape(-1, 3),
        "enable": np.array([w[1] for w in card.writes], bool),
        "counters": np.array(card.counters, np.int32).reshape(-1, 3),
        "checkpoints": np.array(checkpoints, dtype="U64"),
        "rows": np.array(rows),
        "digest": np.array([whole.hexdigest()], dtype="U64"),
        "events": json.dumps(events),
        "texts": json.dumps(text_changes),
        "blocks": blocks,
    }
    for k, t in enumerate(tapes):
        if t is not None:
            out.update(t.arrays(f"p{k}_"))
            out[f"p{k}_events"] = t.events
    return out


def _drive(client, blocks, events, name) -> None:
    """Power up, home, jog (continuous and a step), load, run (resuming M0s), settle."""
    def poll(seconds: float):
        client.sleep(seconds)
        for e in client.events():
            events.append([e.kind, e.time_s, e.text, e.data])
        return client.status()

    assert client.estop_reset().ok and client.machine_on().ok
    assert client.home().ok
    for _ in range(3000):
        if poll(0.1).state.value != "HOMING":
            break
    assert all(client.status().homed), name
    for _ in range(4):                              # a continuous jog, renewed, then left to time out
        client.jog("y", -1)
        poll(0.1)
    poll(1.0)
    assert client.jog_increment("x", 0.1).ok
    poll(2.0)
    assert client.load_program(blocks, name).ok and client.run().ok
    for _ in range(20000):
        st = poll(0.1)
        if st.auto_state.value == "STOPPED":
            client.resume()
        if st.state.value != "AUTO":
            break
    poll(0.5)
    st = client.status()
    assert st.state.value == "IDLE" and st.fault == "", (name, st.state, st.fault)


# ---------------------------------------------------------------------- the files
def save(name: str, out: dict) -> None:
    np.save(GOLDEN / f"{name}.blocks.npy", out["blocks"])
    arrays = {k: v for k, v in out.items() if k != "blocks" and not k.endswith("_events")}
    arrays["planner_events"] = json.dumps({k: v for k, v in out.items() if k.endswith("_events")})
    np.savez_compressed(GOLDEN / f"{name}.npz", **arrays)


def load(name: str) -> dict:
    with np.load(GOLDEN / f"{name}.npz") as z:
        data = {k: z[k] for k in z.files}
    for k, v in json.loads(str(data.pop("planner_events"))).items():
        data[k] = v
    return data


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
    for run_name in sys.argv[1:] or RUNS:
        result = run(run_name)
        save(run_name, result)
        print(f"{run_name}: {len(result['dac'])} samples, digest {result['digest'][0][:16]}")

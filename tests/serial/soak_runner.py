"""The soak sequence (issue 20): task after task on one engine and one card, each checked at its end.

Used by test_serial_soak.py (short, in the suite) and by `make soak` (long, the figures the issue
quotes). Each leg ends on its end point with no fault; the engine's frame-gap figures come from
its status (the longest gap between two frames sent, per task state it began in).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from console.engine import AutoState as A, TaskState as S
from console.gcode.canon import Block, Kind, blocks_to_array
from console.profile import AXES

DATA = Path(__file__).resolve().parents[1] / "data"
WORK_OFFSET = (0.0, 0.0, -1.0)    # the seed's programs climb to Z+0.5 above work zero (README)
END_TOL = 5e-4                    # units: where a leg ends, against where it was meant to end
POLL_S = 0.05
AFTER_COMMAND_S = 0.1             # the status shows a resume/step from the next samples on


@dataclass
class LegResult:
    name: str
    ok: bool
    end_error: float              # largest axis distance from the leg's end point
    faults: list[str]
    wall_s: float
    max_gap_ms: float             # engine's longest frame gap since start, after this leg
    notes: str = ""


@dataclass
class Soak:
    """Runs legs on a started, homed-or-not client; collects LegResults."""

    client: object
    profile: object
    timeout_s: float = 900.0
    results: list[LegResult] = field(default_factory=list)
    gap_warnings: list[str] = field(default_factory=list)    # the engine's "frame gap" warnings, by leg

    # --- the legs -----------------------------------------------------------
    def machine_on(self):
        c = self.client
        if c.status().state == S.ESTOP:
            assert c.estop_reset().ok, c.status().fault
        if c.status().state == S.OFF:
            assert c.machine_on().ok, c.status().fault

    def homing(self):
        self.machine_on()
        assert self.client.home().ok
        self._wait(lambda s: s.state != S.HOMING)
        target = tuple(self.profile.axes[a].homing.offset for a in AXES)
        return target, "" if all(self.client.status().homed) else "not homed"

    def program(self, name: str, blocks: np.ndarray):
        """Load and run; every M0/M1 is resumed (counted); ends on the last motion block's end."""
        c = self.client
        assert c.load_program(blocks, name).ok
        assert c.run().ok
        stops = self._run_out()
        return _end_of(blocks), f"{stops} M0/M1 stops resumed"

    def feed_hold(self, blocks: np.ndarray):
        c = self.client
        assert c.load_program(blocks, "hold").ok and c.run().ok
        self._wait(lambda s: s.state == S.AUTO and s.feed_actual > 1.0)
        assert c.hold().ok
        self._wait(lambda s: s.auto_state == A.HELD)
        held_at = c.status().machine_pos
        c.sleep(0.3)
        assert c.resume().ok
        self._run_out()
        return _end_of(blocks), f"held at {tuple(round(v, 4) for v in held_at)}"

    def single_block(self, blocks: np.ndarray):
        c = self.client
        assert c.load_program(blocks, "single-block").ok and c.step().ok
        steps = 0
        while True:
            self._wait(lambda s: s.state != S.AUTO or s.auto_state in (A.STEP_WAIT, A.STOPPED))
            if c.status().state != S.AUTO:
                break
            assert c.step().ok
            c.sleep(AFTER_COMMAND_S)
            steps += 1
        assert c.set_single_block(False).ok
        return _end_of(blocks), f"{steps} steps"

    def mdi(self, lines: list[np.ndarray]):
        c = self.client
        for blocks in lines:
            assert c.mdi(blocks).ok
            self._wait(lambda s: s.state == S.IDLE)
        return _end_of(lines[-1]), f"{len(lines)} MDI lines"

    def jog(self, axis: str = "x", step: float = 0.05):
        c = self.client
        i = AXES.index(axis)
        assert c.jog(axis, +1).ok
        c.sleep(0.3)
        assert c.jog_stop(axis).ok
        self._wait(lambda s: s.state == S.IDLE)
        start = c.status().commanded_pos
        assert c.jog_increment(axis, step).ok
        self._wait(lambda s: s.state == S.IDLE)
        target = list(start)
        target[i] += step
        return tuple(target), "continuous, then an increment"

    def estop_and_recovery(self):
        c = self.client
        assert c.jog("y", +1).ok
        c.sleep(0.2)
        assert c.estop().ok
        self._wait(lambda s: s.state == S.ESTOP)
        st = c.status()
        assert not st.enabled and st.dac == (0, 0, 0)
        c.sleep(0.3)                                  # the axis coasts to rest with the amps off
        self.machine_on()
        self._wait(lambda s: s.state == S.IDLE)
        return None, "E-stop while jogging, reset, machine on"

    def card_lost_and_back(self, restart, within_s: float = 20.0):
        """The card dies and another comes up on the same port: the engine faults; reset reconnects
        (the handshake proceeds across samples, the loop keeps its period), machine on."""
        c = self.client
        restart()
        self._wait(lambda s: s.state == S.FAULT)
        refused, until = [], time.monotonic() + within_s
        while not (ack := c.reset()).ok:
            refused.append(ack.reason)
            assert time.monotonic() < until, f"reset still refused after {len(refused)} tries: {ack.reason}"
            c.sleep(0.2)
        self.machine_on()
        self._wait(lambda s: s.state == S.IDLE)
        return None, "reset reconnected" + (f" after {len(refused)} refusals ({refused[0]})" if refused else "")

    # --- running one leg ----------------------------------------------------
    def leg(self, name: str, fn, *args, expect_faults: tuple[str, ...] = ()) -> LegResult:
        """expect_faults: the beginnings of fault texts the leg causes on purpose."""
        c = self.client
        c.events()                                    # earlier legs' events are theirs
        t0 = time.monotonic()
        try:
            target, notes = fn(*args)
        except AssertionError as exc:                 # a refused command, a fault, a timeout
            target, notes = None, f"failed: {exc}"
        c.sleep(0.3)                                  # settle before the end position is read
        st = c.status()
        events = c.events()
        self.gap_warnings += [f"{name}: {e.text}" for e in events if e.kind == "warning" and "frame gap" in e.text]
        faults = [e.text for e in events if e.kind == "fault" and not e.text.startswith(expect_faults)]
        if st.fault and not st.fault.startswith(expect_faults):
            faults.append(st.fault)
        err = 0.0 if target is None else max(abs(a - b) for a, b in zip(st.machine_pos, target))
        ok = not faults and st.state == S.IDLE and st.engine_alive and err <= END_TOL
        if notes == "not homed" or notes.startswith("failed"):
            ok = False
        result = LegResult(name, ok, err, faults, time.monotonic() - t0, st.max_frame_gap_ms, notes)
        self.results.append(result)
        if not ok:
            self.recover()
        return result

    def _wait(self, predicate) -> None:
        """Until predicate(status), or a fault/E-stop/lost engine ends the leg (the leg then reports it)."""
        c = self.client
        if not c.wait_until(lambda s: predicate(s) or _stopped(s), self.timeout_s, POLL_S):
            raise AssertionError(f"timed out after {self.timeout_s:.0f} s in {c.status().state.value}")
        st = c.status()
        if _stopped(st) and not predicate(st):
            raise AssertionError(f"stopped in {st.state.value}: {st.fault}")

    def recover(self) -> None:
        """After a failed leg: reset what latched, machine on, home again (the long soak goes on)."""
        c = self.client
        if c.status().state == S.FAULT:
            c.reset()
        self.machine_on()
        if not all(c.status().homed) and c.status().state == S.IDLE:
            c.home()
            c.wait_until(lambda s: s.state != S.HOMING, self.timeout_s, POLL_S)

    def _run_out(self) -> int:
        """Until the program leaves AUTO; resumes every M0/M1 (nobody presses cycle start here)."""
        c, stops = self.client, 0
        while True:
            self._wait(lambda s: s.state != S.AUTO or s.auto_state == A.STOPPED)
            st = c.status()
            if st.state != S.AUTO:
                return stops
            stops += 1
            assert c.resume().ok
            c.sleep(AFTER_COMMAND_S)

    # --- the report -----------------------------------------------------------
    def report(self) -> str:
        st = self.client.status()
        lines = [f"{'leg':<22} {'ok':<3} {'end err':>9} {'wall s':>7} {'max gap ms':>10}  notes / faults"]
        for r in self.results:
            lines.append(f"{r.name:<22} {'ok' if r.ok else 'NO':<3} {r.end_error:9.5f} {r.wall_s:7.1f} "
                         f"{r.max_gap_ms:10.1f}  {r.notes}{'; ' if r.faults else ''}{'; '.join(r.faults)}")
        lines.append("largest frame gap per task state (ms): "
                     + ", ".join(f"{k} {v:.1f}" for k, v in st.frame_gaps_ms))
        lines += [f"  {w}" for w in self.gap_warnings]
        return "\n".join(lines)


def _stopped(st) -> bool:
    return st.state in (S.FAULT, S.ESTOP) or not st.engine_alive


def _end_of(blocks: np.ndarray) -> tuple[float, float, float]:
    moves = blocks[np.isin(blocks["kind"], (Kind.RAPID, Kind.LINE, Kind.ARC))]
    return tuple(float(v) for v in moves["end"][-1])


# --- the programs ---------------------------------------------------------------
def seed_program(name: str, profile) -> np.ndarray:
    """tests/data/<name>.nc, rs274d, touched off 1 in down (as `run --work-offset 0,0,-1`)."""
    from console.gcode.verify import verify_program
    start = tuple(profile.axes[a].homing.offset for a in AXES)
    report = verify_program(str(DATA / f"{name}.nc"), profile, "rs274d", start=start, work_offsets=[WORK_OFFSET])
    assert report.ok, [e.message for e in report.program.errors]
    return report.program.blocks


def stops_program(x0: float = 0.5, y0: float = 0.5, z: float = -0.3) -> np.ndarray:
    return blocks_to_array([
        Block(Kind.LINE, 1, end=(x0, y0, z), feed=30.0),
        Block(Kind.STOP, 2),
        Block(Kind.LINE, 3, end=(x0 + 0.2, y0, z), feed=30.0),
        Block(Kind.OPTIONAL_STOP, 4),
        Block(Kind.ARC, 5, end=(x0 + 0.3, y0 + 0.1, z), center=(x0 + 0.2, y0 + 0.1, z), direction=1, turns=1,
              feed=20.0),
        Block(Kind.LINE, 6, end=(x0, y0 - 0.1, z), feed=30.0),
        Block(Kind.END, 7),
    ])


def long_line(x0: float = 0.5, y0: float = 0.5, z: float = -0.3) -> np.ndarray:
    return blocks_to_array([Block(Kind.LINE, 1, end=(x0 - 0.4, y0 - 0.3, z), feed=20.0),
                            Block(Kind.LINE, 2, end=(x0, y0, z), feed=20.0), Block(Kind.END, 3)])


def mdi_lines(x0: float = 0.5, y0: float = 0.5, z: float = -0.3) -> list[np.ndarray]:
    return [blocks_to_array([Block(Kind.LINE, 1, end=end, feed=feed)])
            for end, feed in (((x0 + 0.1, y0, z), 30.0), ((x0 + 0.1, y0 + 0.1, z - 0.05), 20.0),
                              ((x0, y0, z), 40.0))]


def run_sequence(soak: Soak, *, seed_programs: tuple[str, ...]) -> list[LegResult]:
    """The issue's list, back to back: homing, the seed's programs, M0/M1, hold, single block, MDI, jog,
    homing again, E-stop and recovery."""
    p = soak.profile
    soak.leg("homing", soak.homing)
    for name in seed_programs:
        soak.leg(name, soak.program, name, seed_program(name, p))
    soak.leg("M0 and M1", soak.program, "stops", stops_program())
    soak.leg("feed hold, resume", soak.feed_hold, long_line())
    soak.leg("single block", soak.single_block, stops_program())
    soak.leg("MDI sequence", soak.mdi, mdi_lines())
    soak.leg("jog", soak.jog)
    soak.leg("homing again", soak.homing)
    soak.leg("E-stop, recovery", soak.estop_and_recovery, expect_faults=("E-stop command",))
    return soak.results

"""The engine's fixed cycle (docs/ARCHITECTURE.md "The engine cycle"), one call per sample, for both clocks."""

from __future__ import annotations

import math
import time
from collections import deque

import numpy as np

from console.engine.api import AutoState, TaskState
from console.engine.faults import FaultMonitor
from console.engine.frame_gap import FrameGaps
from console.engine.phases import CLU, FAULTS, PHASES, PLANNER, PUBLISH, READ, UNWRAP, WRITE
from console.engine.pitch import PitchComp
from console.engine.transitions import ZERO3, ZERO_DAC, Transitions
from console.profile import AXES
from console.servo.counter import CounterUnwrapper

EVENT_BACKLOG = 4096     # events kept for a slow client before the oldest are dropped
NO_PHASES = (0,) * (PUBLISH - UNWRAP)


def _default_clu(profile):
    from console.servo import Clu
    return Clu(profile)


class Engine(Transitions):
    """Everything the cycle needs, preallocated. Commands live in commands.py; sources in jog/homing/program;
    state changes in transitions.py.

    The cycle, in order: read the card, unwrap the counters, check faults (a fault
    zeroes the DAC and drops enable in this same sample), advance the motion
    source, run the CLU, write the card. Publishing (status, trace, events) and
    command handling are the clock's job (virtual_client.py, process_main.py).
    """

    def __init__(self, profile, card, clu=None, clock_ns=time.perf_counter_ns):
        self.profile = profile
        self.card = card
        self.clu = clu if clu is not None else _default_clu(profile)
        self.period_s = profile.period_s
        self.upc = np.array([profile.axes[a].units_per_count for a in AXES])   # units per count
        self.cpu = 1.0 / self.upc                                             # counts per unit
        self._upc = self.upc.tolist()        # plain floats for the per-sample path (cheaper than numpy)
        self._cpu = self.cpu.tolist()
        self.unwrap = [CounterUnwrapper(profile.counter_bits) for _ in AXES]
        self.faults = FaultMonitor(profile)
        self._min_ferror = self.faults.min_ferror  # below it check_ferror passes every axis (faults.py)
        self._switch_made_before = False          # a limit switch was made in the last sample
        self.pitch = PitchComp(profile)      # refuses a bad pitch_map in the profile (ValueError)
        self.seated = False
        # state
        self.state = TaskState.ESTOP
        self.auto_state = AutoState.NONE
        self.enabled = False
        self.fault = ""
        self.homed = [False, False, False]
        self.source = None                   # JogSource | HomingSource | ProgramSource | OpenLoopSource
        self.jog_feed = profile.jog_feed
        self.work_offset = [0.0, 0.0, 0.0]
        self.feed_override = 1.0
        self.rapid_override = 1.0
        self.single_block = False
        self.spindle_rpm = 0.0
        self.spindle_dir = 0
        self.program = None                  # ProgramBuffer once loaded
        self.client_lost = False
        # per-sample numbers (units, units/s, units/s^2): plain-float lists, written in place
        self.ref = [0.0, 0.0, 0.0]           # commanded motor position (backlash included, pitch trim not)
        self.servo_ref = [0.0, 0.0, 0.0]     # what the CLU follows: ref + pitch trim (traced as "ref")
        self.path_ref = [0.0, 0.0, 0.0]
        self.comp = [0.0, 0.0, 0.0]          # backlash offset (motor - path) the last program left in place
        self.mech_dir = [1, 1, 1]            # direction of each axis's last move: which side the nut bears on
        self.vel = [0.0, 0.0, 0.0]
        self.acc = [0.0, 0.0, 0.0]
        self.actual = [0.0, 0.0, 0.0]
        self.actual_prev = [0.0, 0.0, 0.0]
        self.ferr = [0.0, 0.0, 0.0]
        self.counts = [0, 0, 0]              # unwrapped encoder counts
        self.dac = [0, 0, 0]                 # the DAC counts written this sample (the same list every sample)
        self._scratch = [0.0, 0.0, 0.0]
        self.clock_ns = clock_ns
        self.phase_ns = [0] * len(PHASES)    # the last sample's phases (ns)
        self.raw = [0, 0, 0]
        self.reading = None
        self.table_pos = [None, None, None]
        self.limits_active: tuple[str, ...] = ()
        self.estop_input = False
        self.feed_actual = 0.0
        self.sample = 0
        self.time_s = 0.0
        self.events: deque = deque(maxlen=EVENT_BACKLOG)
        self.text_gen = 0                    # bumps when a text field of the status changes
        self.policy = "virtual"
        watchdog_s = getattr(card, "watchdog_s", None)      # the serial card's; the SimCard has none
        self.frame_gaps = FrameGaps(None if watchdog_s is None else 0.5 * watchdog_s)
        self.backlash_mode_configured = profile.backlash_mode
        self.planner_factory = None          # tests may swap the motion planner
        from console.gcode.canon import BLOCK_DTYPE
        self.block_dtype = BLOCK_DTYPE

    # ------------------------------------------------------------------ helpers for the sources
    def make_planner(self, blocks, start=None):
        start = self.ref + self.backlash_release() if start is None else start
        if self.planner_factory is not None:
            return self.planner_factory(self.profile, blocks, tuple(start))
        from console.engine.program import make_planner
        return make_planner(self.profile, blocks, start)

    def backlash_release(self) -> np.ndarray:
        """Motor move that brings every axis to the planner's starting contact (taken up in +).

        The planner assumes each nut starts against the screw as after a + move
        (motion/backlash.py); an axis whose last move was - is first moved + by
        its backlash, the table standing still (see decisions).
        """
        out = np.zeros(3)
        if self.profile.backlash_mode == "none":
            return out
        for i, name in enumerate(AXES):
            if self.mech_dir[i] < 0:
                out[i] = self.profile.axes[name].backlash
        return out

    def apply_overrides(self, src=None) -> None:
        src = src if src is not None else self.source
        planner = getattr(src, "planner", None)
        if planner is not None:
            planner.set_feed_override(self.feed_override)
            planner.set_rapid_override(self.rapid_override)
            planner.set_single_block(self.single_block)

    def program_numbers(self) -> tuple:
        """(line, block_index, blocks_total, feed_cmd, distance_to_go) of the running program or MDI."""
        src = self.source
        if src is not None and hasattr(src, "numbers"):
            return src.numbers()
        total = len(self.program.blocks) if self.program is not None else 0
        return (0, 0, total, 0.0, 0.0)

    def lose_client(self) -> None:
        """The client's heartbeat stopped: stop all motion, then turn the amplifiers off."""
        if not self.client_lost:
            self.client_lost = True
            self.emit("warning", "client lost: stopping motion, then machine off")
            if self.source is not None:
                self.source.stop()

    # ------------------------------------------------------------------ events
    def emit(self, kind: str, text: str, **data) -> None:
        self.events.append((kind, self.time_s, text, data))

    def touch_text(self) -> None:
        self.text_gen += 1

    # ------------------------------------------------------------------ cycle
    def cycle(self, now_s: float, overrun: bool = False, late_s: float = 0.0) -> None:
        """One sample, each phase timed into phase_ns (the clock's own publish phase is the caller's).

        Plain floats in preallocated lists all the way: no numpy scalar, and no
        object that outlives the sample (docs/decisions.md "a cycle of
        predictable cost"). Steps 5 and 6 are written out here rather than in
        helpers: a call costs about 0.1 us, and this runs 1000 times a second.
        """
        clock, ph = self.clock_ns, self.phase_ns
        t0 = clock()
        self.sample += 1
        self.time_s = now_s
        # 1. read the card
        error = ""
        try:
            rd = self.card.read()
        except Exception as exc:  # a broken card must fault, never kill the loop
            rd, error = None, f"{type(exc).__name__}: {exc}"
        t1 = clock()
        ph[READ] = t1 - t0
        if rd is None:
            self._lost_card(error or "no reading")
            ph[UNWRAP:PUBLISH] = NO_PHASES
            return
        self.reading = rd
        raw = self.raw = rd.counters
        # 2. unwrap the counters (seed §3.4.1)
        if not self.seated:
            self._seat(raw)
        act, counts, upc, unwrap = self.actual, self.counts, self._upc, self.unwrap
        self.actual_prev[:] = act
        counts[0] = unwrap[0].update(raw[0])
        counts[1] = unwrap[1].update(raw[1])
        counts[2] = unwrap[2].update(raw[2])
        act[0], act[1], act[2] = counts[0] * upc[0], counts[1] * upc[1], counts[2] * upc[2]
        self.table_pos = rd.table_pos
        t2 = clock()
        ph[UNWRAP] = t2 - t1
        # 3. faults: each zeroes the DAC and drops enable in this same sample
        self._check_faults(rd, error, overrun, late_s)
        t3 = clock()
        ph[FAULTS] = t3 - t2
        # 4. advance the motion source
        ref, trim = self.ref, self.pitch.trim
        if self.enabled:
            self._advance()
            self.pitch.follow(self.path_ref, self.homed)     # step 4 includes the pitch correction
        else:
            self._follow_axis(act, ref)
        sref = self.servo_ref
        sref[0], sref[1], sref[2] = ref[0] + trim[0], ref[1] + trim[1], ref[2] + trim[2]
        t4 = clock()
        ph[PLANNER] = t4 - t3
        # 5. CLU: PID per axis -> DAC counts (zero with the amps off)
        out = self.clu.update_units(counts, sref, self.vel, self.acc, self._cpu)
        dac, enabled = self.dac, self.enabled
        if enabled:
            dac[:] = out
            src = self.source
            if src is not None and src.name == "open_loop":
                dac[src.axis] = src.dac_counts
        else:
            dac[:] = ZERO_DAC
        ferr = self.ferr
        ferr[0], ferr[1], ferr[2] = sref[0] - act[0], sref[1] - act[1], sref[2] - act[2]
        t5 = clock()
        ph[CLU] = t5 - t4
        # 6. write the card
        try:
            self.card.write(dac, enabled)
        except Exception as exc:
            self._lost_card(f"{type(exc).__name__}: {exc}")
        gap_s = self.frame_gaps.sent(self.state, self.auto_state)
        if gap_s:
            self._warn_frame_gap(gap_s)
        # the measured feed, ~5-sample smoothing
        (x, y, z), (px, py, pz) = act, self.actual_prev
        speed_per_min = math.sqrt((x - px) ** 2 + (y - py) ** 2 + (z - pz) ** 2) / self.period_s * 60.0
        self.feed_actual += 0.2 * (speed_per_min - self.feed_actual)
        ph[WRITE] = clock() - t5

    def _follow_axis(self, act, ref) -> None:
        """Amps off: the reference follows the axis (less the pitch trim the axis would get)."""
        comp, scratch = self.comp, self._scratch
        scratch[0], scratch[1], scratch[2] = act[0] - comp[0], act[1] - comp[1], act[2] - comp[2]
        self.pitch.seat(scratch, self.homed)
        trim, path = self.pitch.trim, self.path_ref
        ref[0], ref[1], ref[2] = act[0] - trim[0], act[1] - trim[1], act[2] - trim[2]
        path[0], path[1], path[2] = ref[0] - comp[0], ref[1] - comp[1], ref[2] - comp[2]
        self.vel[:] = ZERO3
        self.acc[:] = ZERO3

    def _warn_frame_gap(self, gap_s: float) -> None:
        """The card's watchdog counts real time between frames: a gap near it is warned about (issue 20)."""
        self.emit("warning", self.frame_gaps.warning_text(gap_s), gap_ms=round(gap_s * 1e3, 2),
                  state=self.frame_gaps.began_in)

    def _seat(self, raw) -> None:
        """First sample: the power-up position reads zero on every axis (nothing homed yet)."""
        for i in range(3):
            self.unwrap[i].reset(raw[i], 0)
        self.clu.reset(raw, (0, 0, 0))
        self.actual[:] = ZERO3
        self.seated = True

    def _check_faults(self, rd, error: str, overrun: bool, late_s: float = 0.0) -> None:
        """The FaultMonitor's checks, each asked only when it could find something (the usual sample: none)."""
        monitor, status = self.faults, rd.status
        reason = ""
        if error or not status.ok:
            reason = monitor.check_card(rd, error)
            if reason:
                self.homed = [False, False, False]   # counts may have been missed: homing is no longer valid
        estop_now = bool(status.estop_input)
        if estop_now != self.estop_input:
            self.estop_input = estop_now
            self.touch_text()
        if estop_now and self.state != TaskState.ESTOP:
            self.enter_estop("E-stop input opened")
        lo, hi = rd.limit_min, rd.limit_max
        made = lo[0] or lo[1] or lo[2] or hi[0] or hi[1] or hi[2]
        # with no switch made, now or the sample before, check_limits has nothing to find or to forget
        limits = made or self._switch_made_before
        self._switch_made_before = made
        if limits or self.limits_active:
            self._note_limits(rd)
        if self.enabled and not reason:
            vel = self.vel
            if limits:
                reason = monitor.check_limits(rd, vel)
            if not reason:
                # LinuxCNC: the previous sample's command against this sample's feedback
                r, act, e = self.servo_ref, self.actual, self._scratch
                e0, e1, e2 = r[0] - act[0], r[1] - act[1], r[2] - act[2]
                e[0], e[1], e[2] = e0, e1, e2
                m = self._min_ferror            # under MIN_FERROR an axis is fine at any speed
                if not (-m <= e0 <= m and -m <= e1 <= m and -m <= e2 <= m):
                    src = self.source
                    skip = src.axis if src is not None and src.name == "open_loop" else -1
                    reason = monitor.check_ferror(e, vel, skip)
        elif limits:
            monitor.check_limits(rd, ZERO3)   # keep the edge memory current
        if overrun or late_s > monitor.max_late_s or monitor.overruns_in_row:   # else check_overrun finds nothing
            reason = monitor.check_overrun(overrun, late_s) or reason
        if reason:
            self.enter_fault(reason)

    def _note_limits(self, rd) -> None:
        lo, hi = rd.limit_min, rd.limit_max
        if not (self.limits_active or lo[0] or lo[1] or lo[2] or hi[0] or hi[1] or hi[2]):
            return                            # the usual case, cheaply
        active = tuple(f"{AXES[i]}{s}" for i in range(3)
                       for s, on in (("-", rd.limit_min[i]), ("+", rd.limit_max[i])) if on)
        if active != self.limits_active:
            self.limits_active = active
            self.touch_text()

    def _advance(self) -> None:
        src = self.source
        if src is None:
            self.vel[:] = ZERO3
            self.acc[:] = ZERO3
            if self.client_lost:
                self.drop_amps()
                self.set_state(TaskState.OFF)
            return
        try:
            still = src.tick(self)
        except Exception as exc:             # a broken source must fault, never kill the loop
            self.enter_fault(f"{src.name} failed: {type(exc).__name__}: {exc}")
            return
        name = src.name
        on_path = name == "program" or name == "mdi"     # the planner writes path_ref itself
        if on_path:
            if not still:                    # the takeup stays in the mechanics after the program
                self.keep_takeup()
        else:
            (v0, v1, v2), mech = self.vel, self.mech_dir
            if v0 != 0.0:
                mech[0] = 1 if v0 > 0.0 else -1
            if v1 != 0.0:
                mech[1] = 1 if v1 > 0.0 else -1
            if v2 != 0.0:
                mech[2] = 1 if v2 > 0.0 else -1
        if not still:
            self.source = None
            self.vel[:] = ZERO3
            self.acc[:] = ZERO3
            src.finished(self)
            if self.state in (TaskState.JOG, TaskState.HOMING, TaskState.AUTO, TaskState.MDI):
                self.set_state(TaskState.IDLE)
        now = self.source
        if now is not src:                   # finished (or replaced): what follows the path now
            on_path = now is not None and now.name in ("program", "mdi")
        if not on_path:
            ref, comp, path = self.ref, self.comp, self.path_ref
            path[0], path[1], path[2] = ref[0] - comp[0], ref[1] - comp[1], ref[2] - comp[2]
        if self.client_lost and self.source is None and self.enabled:
            self.drop_amps()
            self.set_state(TaskState.OFF)

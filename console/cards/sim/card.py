"""SimCard: the Card interface over three simulated axes (counters, index, switches, gauges, faults)."""

from __future__ import annotations

import math
import random

from console.cards.base import AXIS_COUNT, CardReading, CardStatus
from console.cards.sim.plant import AxisPlant, PlantParams
from console.profile import AXES

FAULTS = ("stall", "encoder_loss", "wrong_polarity", "link_lost")


class SimCard:
    """A simulated motion card and mill. write() advances the plant by one period (ZOH).

    The raw counters start at 0 at power-on wherever the axes stand, as the
    HCTL-2000 does when reset (seed §3.4.1): the controller learns absolute
    position by homing, or a caller seats the CLU with `power_on_counts()`.
    `start` (x, y, z) overrides the power-on position from `[sim]` (of the motor: the table is off it
    by the screw's pitch error there).
    """

    name = "sim"

    def __init__(self, profile, *, seed=None, start=None):
        self.profile = profile
        self.period_s = profile.period_s
        self._kdac = profile.kdac_v_per_count
        self._mask = (1 << profile.counter_bits) - 1
        sim = profile.sim
        self._noise = sim.noise_counts if sim is not None else 0.0
        self._rng = random.Random(sim.seed if seed is None and sim is not None else seed)
        self._axes = [profile.axes[a] for a in AXES]
        self._sim_axes = [sim.axes.get(a) if sim is not None else None for a in AXES]
        self._cpu = [ax.counts_per_unit for ax in self._axes]
        self._cpr = [ax.counts_per_motor_rev for ax in self._axes]
        self._search_neg = [ax.homing.search_vel < 0 for ax in self._axes]
        starts = [s.start if s is not None else 0.5 * (ax.soft_min + ax.soft_max)
                  for s, ax in zip(self._sim_axes, self._axes)] if start is None else [float(v) for v in start]
        self.plants = [AxisPlant(PlantParams.of(profile, a), self.period_s, x0) for a, x0 in zip(AXES, starts)]
        self._counts = [self._count_of(i) for i in range(AXIS_COUNT)]
        self._offset = list(self._counts)            # raw counter = 0 at power-on
        self._index_armed = [False] * AXIS_COUNT
        self._index_latched = [False] * AXIS_COUNT
        self._index_raw = [0] * AXIS_COUNT
        self._faults: dict[str, set[int]] = {f: set() for f in FAULTS}
        self._estop = False
        self._switches, self._linear = self._switch_table()
        self._status = CardStatus(ok=True)       # shared by readings until the E-stop input changes
        # read() fills one reading in place (valid until the next read): no object per sample
        self._out = CardReading(table_pos=[0.0] * AXIS_COUNT, status=self._status)
        self._read_once = False
        self._plain = True                       # no fault, no noise, no index armed: write() takes its short path
        self._drive_ok = True                    # no E-stop and no lost link: the drives take the DAC
        self._note_modes()
        self.samples = 0
        self.is_open = False

    # --- Card protocol ---
    def open(self) -> None:
        self.is_open = True

    def close(self) -> None:
        self.is_open = False

    def read(self) -> CardReading:
        """This sample's inputs. The SimCard refills one reading in place: it holds until the next read()."""
        if self._link_lost:
            stale = self._out if self._read_once else self._reading()
            return CardReading(list(stale.counters), list(stale.index_latched), list(stale.index_counts),
                               list(stale.home_switch), list(stale.limit_min), list(stale.limit_max),
                               list(stale.table_pos), CardStatus(ok=False, reason="link lost",
                                                                 estop_input=self._estop))
        return self._reading()

    def write(self, dac_counts, enable: bool) -> None:
        """Hold these DAC counts for one period and advance the mill (amps off: drives coast to rest)."""
        if not (enable and self._drive_ok):
            dac_counts = (0, 0, 0)
        if not self._plain:
            self._write_modes(dac_counts)
            return
        # no fault, no noise and no index armed: the common case, kept cheap
        kdac, (c0, c1, c2), counts, floor = self._kdac, self._cpu, self._counts, math.floor
        p0, p1, p2 = self.plants
        p0.step(dac_counts[0] * kdac)
        p1.step(dac_counts[1] * kdac)
        p2.step(dac_counts[2] * kdac)
        counts[0] = floor(p0.motor_pos * c0 + 0.5)
        counts[1] = floor(p1.motor_pos * c1 + 0.5)
        counts[2] = floor(p2.motor_pos * c2 + 0.5)
        self.samples += 1

    def _write_modes(self, dac_counts) -> None:
        """write() with a fault injected, encoder noise or an index latch armed."""
        stalled, polarity = self._faults["stall"], self._faults["wrong_polarity"]
        for i in range(AXIS_COUNT):
            plant = self.plants[i]
            volts = dac_counts[i] * self._kdac
            if i in polarity:
                volts = -volts
            if i in stalled:
                plant.stall()
            else:
                plant.step(volts)
            self._advance_encoder(i)
        self.samples += 1
        self._note_modes()

    def _note_modes(self) -> None:
        """After anything that changes a fault, the E-stop input, the noise or an index latch."""
        f = self._faults
        self._plain = not (f["stall"] or f["wrong_polarity"] or f["encoder_loss"] or self._noise
                           or any(self._index_armed))
        self._link_lost = bool(f["link_lost"])
        self._drive_ok = not (self._estop or self._link_lost)
        out = self._out
        out.index_latched[:] = self._index_latched
        out.index_counts[:] = self._index_raw

    def arm_index(self, axis: int) -> None:
        self._index_armed[axis] = True
        self._index_latched[axis] = False
        self._note_modes()

    # --- test and calibration hooks ---
    def true_table_pos(self) -> list[float]:
        return [p.table_pos for p in self.plants]

    def dial_gauge(self, axis: int) -> float:
        """True table position, as a dial gauge against the table reads it."""
        return self.plants[axis].table_pos

    def motor_pos(self, axis: int) -> float:
        return self.plants[axis].motor_pos

    def power_on_counts(self) -> list[int]:
        """The absolute motor counts that raw counter value 0 stood for at power-on."""
        return list(self._offset)

    def inject(self, fault: str, axis: int | None = None) -> None:
        """Turn on a fault: stall, encoder_loss, wrong_polarity (per axis, None = all), link_lost."""
        if fault not in self._faults:
            raise ValueError(f"unknown fault {fault!r} (expected one of {', '.join(FAULTS)})")
        self._faults[fault].update(range(AXIS_COUNT) if axis is None else (int(axis),))
        self._note_modes()

    def set_estop_input(self, pressed: bool) -> None:
        """Open (pressed) or close the E-stop chain; pressed also cuts the amplifiers."""
        self._estop = bool(pressed)
        self._note_modes()

    def clear_faults(self) -> None:
        for axes in self._faults.values():
            axes.clear()
        self._note_modes()

    # --- internals ---
    def _count_of(self, i: int) -> int:
        x = self.plants[i].motor_pos * self._cpu[i]
        if self._noise:
            x += self._rng.gauss(0.0, self._noise)
        return math.floor(x + 0.5)

    def _advance_encoder(self, i: int) -> None:
        if i in self._faults["encoder_loss"]:
            return                                   # no pulses reach the counter
        c0, c1 = self._counts[i], self._count_of(i)
        self._counts[i] = c1
        if self._index_armed[i] and c1 != c0:
            cpr = self._cpr[i]
            k0, k1 = c0 // cpr, c1 // cpr
            if k0 != k1:                             # passed a whole motor revolution: the index mark
                mark = max(k0, k1) * cpr
                self._index_raw[i] = (mark - self._offset[i]) & self._mask
                self._index_latched[i] = True
                self._index_armed[i] = False

    def _reading(self) -> CardReading:
        """The plant's state into the one reading, in place (its index lists are kept by _note_modes)."""
        out = self._out
        p0, p1, p2 = self.plants
        t0, t1, t2 = p0.table_pos, p1.table_pos, p2.table_pos
        s0, s1, s2 = self._switches
        home, lmin, lmax, table = out.home_switch, out.limit_min, out.limit_max, out.table_pos
        home[0] = s0[1] and (t0 <= s0[0] if s0[2] else t0 >= s0[0])
        home[1] = s1[1] and (t1 <= s1[0] if s1[2] else t1 >= s1[0])
        home[2] = s2[1] and (t2 <= s2[0] if s2[2] else t2 >= s2[0])
        lmin[0], lmin[1], lmin[2] = t0 <= s0[3], t1 <= s1[3], t2 <= s2[3]
        lmax[0], lmax[1], lmax[2] = t0 >= s0[4], t1 >= s1[4], t2 >= s2[4]
        table[0], table[1], table[2] = t0, t1, t2
        for i, res in self._linear:
            table[i] = math.floor(table[i] / res + 0.5) * res
        c, o, m, counters = self._counts, self._offset, self._mask, out.counters
        counters[0], counters[1], counters[2] = (c[0] - o[0]) & m, (c[1] - o[1]) & m, (c[2] - o[2]) & m
        if self._status.estop_input != self._estop:
            self._status = out.status = CardStatus(ok=True, estop_input=self._estop)
        self._read_once = True
        return out

    def _switch_table(self):
        """Per axis (home position, has switch, search is -, limit min, limit max); linear encoders."""
        sw, linear = [], []
        for i, s in enumerate(self._sim_axes):
            if s is None:
                sw.append((0.0, False, True, -math.inf, math.inf))
                continue
            sw.append((s.home_switch, True, self._search_neg[i], s.limit_min, s.limit_max))
            if s.linear_encoder_resolution > 0:
                linear.append((i, s.linear_encoder_resolution))
        return sw, tuple(linear)

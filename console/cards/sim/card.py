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
        self._stale: CardReading | None = None
        self._switches, self._linear = self._switch_table()
        self._status = CardStatus(ok=True)       # shared by readings until the E-stop input changes
        self.samples = 0
        self.is_open = False

    # --- Card protocol ---
    def open(self) -> None:
        self.is_open = True

    def close(self) -> None:
        self.is_open = False

    def read(self) -> CardReading:
        if self._faults["link_lost"]:
            stale = self._stale or self._reading()
            return CardReading(stale.counters, stale.index_latched, stale.index_counts, stale.home_switch,
                               stale.limit_min, stale.limit_max, stale.table_pos,
                               CardStatus(ok=False, reason="link lost", estop_input=self._estop))
        self._stale = self._reading()
        return self._stale

    def write(self, dac_counts, enable: bool) -> None:
        """Hold these DAC counts for one period and advance the mill (amps off: drives coast to rest)."""
        drive_on = enable and not self._estop and not self._faults["link_lost"]
        stalled, polarity = self._faults["stall"], self._faults["wrong_polarity"]
        if not (stalled or polarity or self._faults["encoder_loss"] or self._noise or any(self._index_armed)):
            self._write_plain(dac_counts if drive_on else (0, 0, 0))
            return
        for i in range(AXIS_COUNT):
            plant = self.plants[i]
            volts = dac_counts[i] * self._kdac if drive_on else 0.0
            if i in polarity:
                volts = -volts
            if i in stalled:
                plant.stall()
            else:
                plant.step(volts)
            self._advance_encoder(i)
        self.samples += 1

    def _write_plain(self, dac_counts) -> None:
        """write() with no fault, no noise and no index armed: the common case, kept cheap."""
        kdac, cpu, counts, floor = self._kdac, self._cpu, self._counts, math.floor
        for i, plant in enumerate(self.plants):
            plant.step(dac_counts[i] * kdac)
            counts[i] = floor(plant.motor_pos * cpu[i] + 0.5)
        self.samples += 1

    def arm_index(self, axis: int) -> None:
        self._index_armed[axis] = True
        self._index_latched[axis] = False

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

    def set_estop_input(self, pressed: bool) -> None:
        """Open (pressed) or close the E-stop chain; pressed also cuts the amplifiers."""
        self._estop = bool(pressed)

    def clear_faults(self) -> None:
        for axes in self._faults.values():
            axes.clear()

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
        t0, t1, t2 = (p.table_pos for p in self.plants)
        sw = self._switches
        home = [sw[0][1] and (t0 <= sw[0][0] if sw[0][2] else t0 >= sw[0][0]),
                sw[1][1] and (t1 <= sw[1][0] if sw[1][2] else t1 >= sw[1][0]),
                sw[2][1] and (t2 <= sw[2][0] if sw[2][2] else t2 >= sw[2][0])]
        lmin = [t0 <= sw[0][3], t1 <= sw[1][3], t2 <= sw[2][3]]
        lmax = [t0 >= sw[0][4], t1 >= sw[1][4], t2 >= sw[2][4]]
        table = [t0, t1, t2]
        for i, res in self._linear:
            table[i] = math.floor(table[i] / res + 0.5) * res
        c, o, m = self._counts, self._offset, self._mask
        counters = [(c[0] - o[0]) & m, (c[1] - o[1]) & m, (c[2] - o[2]) & m]
        if self._status.estop_input != self._estop:
            self._status = CardStatus(ok=True, estop_input=self._estop)
        return CardReading(counters, list(self._index_latched), list(self._index_raw), home, lmin, lmax, table,
                           self._status)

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

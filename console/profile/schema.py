"""Machine profile dataclasses: frozen, typed, with the derived quantities computed from them."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from console.profile.opcua_section import OpcUaSettings

AXES = ("x", "y", "z")
DEFAULT_MAX_LATENESS_PERIODS = 30.0       # when the profile does not say: 30 ms at 1 kHz, 200 ms at 150 Hz


def axis_index(axis) -> int:
    """"x"/"y"/"z" (any case) or 0..2 -> 0..2; ValueError naming what was given otherwise."""
    if isinstance(axis, str) and axis.lower() in AXES:
        return AXES.index(axis.lower())
    if isinstance(axis, int) and not isinstance(axis, bool) and 0 <= axis < len(AXES):
        return axis
    raise ValueError(f"unknown axis {axis!r} (expected x, y or z)")


@dataclass(frozen=True)
class Encoder:
    ppr: int                    # pulses per motor revolution
    quadrature: int             # decoding factor: 1, 2 or 4


@dataclass(frozen=True)
class Drive:
    rpm_at_full_scale: float    # motor speed at the DAC's full-scale voltage
    tau_s: float                # mechanical time constant tau_m (§2.3.2)


@dataclass(frozen=True)
class Pid:
    kp: float
    ki: float
    kd: float                   # seconds (eq. 2.8 derivative term)
    ff1: float                  # velocity feedforward (units of command per unit/s)
    ff2: float                  # acceleration feedforward (per unit/s^2)
    i_limit: float              # integrator clamp, in DAC counts (0 = integrator off)
    deadband: float             # error deadband, in counts


@dataclass(frozen=True)
class AxisHoming:
    search_vel: float           # units/min, signed: the direction of the home switch
    latch_vel: float            # units/min, positive magnitude
    offset: float               # axis position assigned at the index pulse


@dataclass(frozen=True)
class PitchPoint:
    pos: float                  # nominal axis position
    fwd: float                  # correction moving in +
    rev: float                  # correction moving in -


@dataclass(frozen=True)
class Axis:
    name: str
    gear_ratio: float           # motor revolutions per leadscrew revolution
    pitch: float                # units per leadscrew revolution
    backlash: float             # units
    soft_min: float
    soft_max: float
    gain_factor: float          # software velocity-gain factor (gain matching)
    max_feed: float             # units/min for this axis
    encoder: Encoder
    drive: Drive
    pid: Pid
    homing: AxisHoming
    pitch_map: tuple[PitchPoint, ...] = ()
    max_accel: float = 0.0      # units/s^2 for this axis in G61/G64 (0 = the path's accel/decel)

    # --- derived (never typed in) ---
    @property
    def counts_per_motor_rev(self) -> int:
        return self.encoder.ppr * self.encoder.quadrature

    @property
    def units_per_count(self) -> float:
        """BLU of this axis: table travel per encoder count."""
        return self.pitch / (self.gear_ratio * self.counts_per_motor_rev)

    @property
    def counts_per_unit(self) -> float:
        return 1.0 / self.units_per_count


@dataclass(frozen=True)
class SimAxis:
    rpm_at_full_scale: float
    tau_s: float
    backlash: float
    accel_limit: float          # units/s^2 (current limit)
    travel_min: float           # hard stops
    travel_max: float
    home_switch: float          # the switch is made beyond this position (toward search)
    limit_min: float
    limit_max: float
    start: float
    linear_encoder_resolution: float  # 0 = no linear encoder
    pitch_error_amplitude: float      # sinusoidal leadscrew pitch error, units
    pitch_error_period: float         # units
    friction_v: float = 0.0           # drive input deadband (static friction), volts


@dataclass(frozen=True)
class Sim:
    seed: int
    noise_counts: float
    axes: dict[str, SimAxis]


@dataclass(frozen=True)
class Profile:
    path: str
    name: str
    description: str
    units: str                  # "inch" or "mm"
    sample_hz: float
    dac_bits: int
    dac_full_scale_v: float
    counter_bits: int
    dialect: str                # "auto" (detect per program, console.gcode.dialect), "ngc" or "rs274d"
    implied_decimals: int
    feed_implied_decimals: int
    arc_tolerance: float
    accel: float                # units/s^2
    decel: float
    max_feed: float             # units/min
    rapid_feed: float
    backlash_mode: str          # "takeup", "offset" or "none"
    backlash_takeup_feed: float
    jog_feed: float
    jog_unhomed_feed: float
    jog_ttl_s: float
    ferror: float
    min_ferror: float
    max_overruns: int
    homing_order: tuple[str, ...]
    axes: dict[str, Axis] = field(default_factory=dict)
    sim: Sim | None = None
    opcua: OpcUaSettings = field(default_factory=OpcUaSettings)
    max_lateness_periods: float = DEFAULT_MAX_LATENESS_PERIODS   # [safety]: a sample this late latches a fault
    max_program_mb: float = 256.0    # a program file above this is refused before reading
    subroutine_path: tuple[str, ...] = ()   # [gcode]: directories searched for O<name> call files
    loop_limit: int = 1_000_000             # [gcode]: lines run beyond one pass of the file before E080
    tool_table: str = ""                    # [gcode]: tool.tbl path ("" = NAME.tbl beside the user's profile)
    path_mode: str = "G61.1"                # [motion]: the mode a program starts in: G61.1, G61 or G64
    path_tolerance: float = 0.0             # [motion]: G64 P when the program gives none (units)
    naive_cam_tolerance: float = 0.0        # [motion]: G64 Q when the program gives none (units)
    contour_tolerance: float = 0.001        # [motion]: the prediction flags lines whose contour error exceeds it (units)

    # --- derived ---
    @property
    def period_s(self) -> float:
        return 1.0 / self.sample_hz

    @property
    def dac_max_counts(self) -> int:
        return 2 ** (self.dac_bits - 1) - 1

    @property
    def kdac_v_per_count(self) -> float:
        # One LSB of a bipolar DAC is full scale / 2^(bits-1). The thesis writes
        # 10 V/127 but its Kt of 37.1 1/s is what 10 V/128 gives (docs/decisions.md).
        return self.dac_full_scale_v / 2 ** (self.dac_bits - 1)

    @property
    def blu(self) -> float:
        """Basic length unit: the finest axis resolution, in machine units."""
        return min(a.units_per_count for a in self.axes.values())

    @property
    def unit_name(self) -> str:
        return "in" if self.units == "inch" else "mm"

    def axis_model(self, name: str) -> "AxisModel":
        return AxisModel.of(self, self.axes[name])


@dataclass(frozen=True)
class AxisModel:
    """The seed's loop figures (§2.3.4) for one axis, computed from the profile."""

    kdac_v_per_count: float
    km_rad_per_s_per_v: float
    ke_counts_per_rad: float
    kt_per_s: float             # Kdac*Km*Ke, eq. 2.3 (hardware open-loop gain)
    loop_gain_per_s: float      # Kt * Kp * gain_factor
    tau_s: float
    crossover_rad_s: float
    bandwidth_hz: float
    recommended_sample_hz: float

    @classmethod
    def of(cls, profile: Profile, axis: Axis) -> "AxisModel":
        kdac = profile.kdac_v_per_count
        km = axis.drive.rpm_at_full_scale * 2.0 * math.pi / 60.0 / profile.dac_full_scale_v
        ke = axis.counts_per_motor_rev / (2.0 * math.pi)
        kt = kdac * km * ke
        gain = kt * axis.pid.kp * axis.gain_factor
        tau = axis.drive.tau_s
        wc = crossover_rad_s(gain, tau)
        bw = wc / (2.0 * math.pi)                      # eq. 2.6
        # 20x bandwidth (§2.3.4), rounded up to a whole hertz
        return cls(kdac, km, ke, kt, gain, tau, wc, bw, float(math.ceil(20.0 * bw)))


def crossover_rad_s(kt_per_s: float, tau_s: float) -> float:
    """Crossover of Kt/(s(1+tau s)) read off the asymptotic Bode plot, as Fig. 2.9 does.

    Below the break frequency 1/tau the asymptote is Kt/w; above it Kt/(tau w^2).
    For lc30a this gives sqrt(37.1/0.030) = 35.2 rad/s, the seed's figure.
    """
    if tau_s <= 0 or kt_per_s * tau_s <= 1.0:
        return kt_per_s
    return math.sqrt(kt_per_s / tau_s)

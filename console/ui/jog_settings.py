"""Jog increment and speed ladders, and the feed-override keys (AXIS layout); no Textual."""

from __future__ import annotations

from dataclasses import dataclass

CONTINUOUS = 0.0
INCREMENTS = {"inch": (0.0001, 0.001, 0.01, 0.1), "mm": (0.001, 0.01, 0.1, 1.0)}
# Jog speeds as fractions of the profile's max feed: for lc30a 0.1 .. 24 in/min.
_SPEED_FRACTIONS = (1 / 240, 1 / 120, 1 / 48, 1 / 24, 1 / 12, 1 / 8, 1 / 4, 1 / 2, 3 / 4, 1.0)
# ` and 1..9, 0 as in LinuxCNC AXIS: ` = 0 %, 1 = 10 % ... 9 = 90 %, 0 = 100 %.
OVERRIDE_KEYS = {"grave_accent": 0.0, **{str(d): d / 10 for d in range(1, 10)}, "0": 1.0}
OVERRIDE_MAX = 1.5
OVERRIDE_STEP = 0.1


@dataclass
class JogSettings:
    increments: tuple[float, ...]
    speeds_per_min: tuple[float, ...]
    increment_index: int = 0          # index into (continuous,) + increments
    speed_index: int = 0
    axis: str = "x"                   # the selected axis (X/Y/Z keys): Home and End act on it

    @classmethod
    def for_profile(cls, profile) -> "JogSettings":
        speeds = tuple(round(profile.max_feed * f, 4) for f in _SPEED_FRACTIONS)
        start = min(range(len(speeds)), key=lambda i: abs(speeds[i] - profile.jog_feed))
        return cls(INCREMENTS.get(profile.units, INCREMENTS["inch"]), speeds, 0, start)

    @property
    def increment(self) -> float:
        """The jog step in units; CONTINUOUS (0.0) means continuous jog."""
        choices = (CONTINUOUS,) + self.increments
        return choices[self.increment_index % len(choices)]

    @property
    def speed_per_min(self) -> float:
        return self.speeds_per_min[self.speed_index]

    def cycle_increment(self) -> float:
        self.increment_index = (self.increment_index + 1) % (len(self.increments) + 1)
        return self.increment

    def set_continuous(self) -> None:
        self.increment_index = 0

    def faster(self) -> float:
        self.speed_index = min(self.speed_index + 1, len(self.speeds_per_min) - 1)
        return self.speed_per_min

    def slower(self) -> float:
        self.speed_index = max(self.speed_index - 1, 0)
        return self.speed_per_min

    def increment_label(self, unit_name: str) -> str:
        return "cont" if self.increment == CONTINUOUS else f"{self.increment:g} {unit_name}"


def override_up(current: float) -> float:
    """The 100..150 % key: 10 % more, up to 150 %."""
    return min(OVERRIDE_MAX, round(current + OVERRIDE_STEP, 2))


def override_down(current: float) -> float:
    return max(0.0, round(current - OVERRIDE_STEP, 2))


def jog_line(jog: JogSettings, profile, homed) -> str:
    """The DRO's jog line: selected axis, increment, speed with its unit, the unhomed limit when it applies."""
    unit = profile.unit_name
    unhomed = f" (unhomed \u2264{profile.jog_unhomed_feed:g})" if not all(homed) else ""
    return f"[{jog.axis.upper()}] jog {jog.increment_label(unit)} @{jog.speed_per_min:g} {unit}/min{unhomed}"

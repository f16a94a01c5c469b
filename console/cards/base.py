"""The Card interface every card implements: read raw inputs, write DAC setpoints and amp enable."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

AXIS_COUNT = 3


@dataclass
class CardStatus:
    ok: bool = True               # False: the card reports a fault (watchdog, link, internal)
    reason: str = ""              # why, when not ok
    estop_input: bool = False     # hardware E-stop chain open
    link_errors: int = 0          # counted bad/missing frames (serial cards)


@dataclass
class CardReading:
    """One sample of raw inputs. Counters are raw N-bit values: the CLU unwraps them."""

    counters: list[int] = field(default_factory=lambda: [0] * AXIS_COUNT)
    index_latched: list[bool] = field(default_factory=lambda: [False] * AXIS_COUNT)
    index_counts: list[int] = field(default_factory=lambda: [0] * AXIS_COUNT)  # raw counter at the index
    home_switch: list[bool] = field(default_factory=lambda: [False] * AXIS_COUNT)
    limit_min: list[bool] = field(default_factory=lambda: [False] * AXIS_COUNT)
    limit_max: list[bool] = field(default_factory=lambda: [False] * AXIS_COUNT)
    # Table-side measurement for calibration (linear encoder or dial gauge), in
    # machine units; None where the card has no such sensor on that axis.
    table_pos: list[float | None] = field(default_factory=lambda: [None] * AXIS_COUNT)
    status: CardStatus = field(default_factory=CardStatus)


class Card(Protocol):
    """A card. The engine calls read() then write() exactly once per sample period.

    A simulated card advances its plant by one period in write(): the DAC value
    holds for one period (zero-order hold), so real and virtual clocks give the
    same numbers.
    """

    name: str

    def open(self) -> None: ...

    def read(self) -> CardReading: ...

    def write(self, dac_counts: list[int], enable: bool) -> None: ...

    def arm_index(self, axis: int) -> None:
        """Clear and re-arm the index latch of one axis (homing)."""
        ...

    def close(self) -> None: ...

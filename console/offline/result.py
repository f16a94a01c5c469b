"""SimResult: the figures of one offline run (the `simulate --json` object) and its per-sample trace."""

from __future__ import annotations

import csv
from dataclasses import dataclass, field

import numpy as np

from console.profile import AXES

TRACE_COLUMNS = ("t_s", "ref_x", "ref_y", "ref_z", "actual_x", "actual_y", "actual_z",
                 "dac_x", "dac_y", "dac_z", "contour_error")


@dataclass
class Trace:
    """Per-sample arrays of one run, machine units (actual = the encoders, table = the true table)."""

    t_s: np.ndarray             # (n,)
    ref: np.ndarray             # (n, 3) motor-side reference (with backlash compensation)
    path_ref: np.ndarray | None  # (n, 3) point on the programmed path (recorded for encoder/motor runs)
    actual: np.ndarray          # (n, 3) encoder position
    table: np.ndarray           # (n, 3) true table position
    dac: np.ndarray             # (n, 3) int DAC counts
    block_index: np.ndarray     # (n,)
    contour_error: np.ndarray   # (n,) on feed moves (G1/G2/G3); NaN on rapids and other blocks
    motor: np.ndarray | None = None  # (n, 3) true motor-side position (no backlash, no quantising)

    @property
    def following_error(self) -> np.ndarray:
        return self.ref - self.actual

    def write_csv(self, path) -> None:
        with open(path, "w", newline="", encoding="utf-8") as f:
            w = csv.writer(f)
            w.writerow(TRACE_COLUMNS)
            for k in range(len(self.t_s)):
                w.writerow([f"{self.t_s[k]:.6f}", *(f"{v:.7g}" for v in self.ref[k]),
                            *(f"{v:.7g}" for v in self.actual[k]), *(int(v) for v in self.dac[k]),
                            f"{self.contour_error[k]:.4g}"])


@dataclass
class SimResult:
    ok: bool
    samples: int
    sim_time_s: float
    wall_time_s: float
    estimated_time_s: float
    max_following_error: dict[str, float]
    max_contour_error: float
    rms_contour_error: float
    final_position_error: dict[str, float]
    units: str
    problems: list[str] = field(default_factory=list)   # why ok is False (not in the JSON object)
    reference: dict = field(default_factory=dict)       # max_path_deviation, axis/takeup figures, limits_exceeded
    trace: Trace | None = None

    def to_json(self) -> dict:
        """The `simulate --json` object of issue 5, with the reference's figures of issue 13."""
        return {"ok": self.ok, "samples": self.samples, "sim_time_s": self.sim_time_s,
                "wall_time_s": self.wall_time_s, "estimated_time_s": self.estimated_time_s,
                "max_following_error": dict(self.max_following_error),
                "max_contour_error": self.max_contour_error, "rms_contour_error": self.rms_contour_error,
                "final_position_error": dict(self.final_position_error), "units": self.units,
                **self.reference}


def per_axis(values) -> dict[str, float]:
    return {a: float(v) for a, v in zip(AXES, values)}

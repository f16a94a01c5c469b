"""Predicted contour error before cutting: the verified program on the simulated mill, in a child process.

console/offline does the simulation (planner + CLU + the [sim] plant, virtual
clock). It runs in a child Python (console/ui/predict_child.py) so the UI
process keeps its CPU and the engine client's heartbeat keeps its GIL; the
result is small: per-line worst error and a few thousand coloured points.
"""

from __future__ import annotations

import subprocess
import sys
import threading
from dataclasses import dataclass, field

import numpy as np

from console.engine.off_cpu import unpin

PREVIEW_POINTS = 4000


@dataclass
class Prediction:
    tolerance: float
    max_error: float = 0.0
    points: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))   # table positions on feed moves
    errors: np.ndarray = field(default_factory=lambda: np.zeros(0))       # contour error at each point
    line_errors: dict[int, float] = field(default_factory=dict)           # source line -> worst error
    sim_time_s: float = 0.0
    failure: str = ""

    @property
    def lines_over(self) -> list[int]:
        return sorted(line for line, e in self.line_errors.items() if e > self.tolerance)


def tolerance_for(profile) -> float:
    """The machining tolerance a predicted contour error is compared with: the profile's [motion] key."""
    return profile.contour_tolerance


def predict(profile, blocks, start, dialect=None) -> Prediction:
    """In the child: simulate and summarise (a failure comes back as text)."""
    tol = tolerance_for(profile)
    try:
        from console.offline.runner import simulate
        result = simulate(profile, blocks, start=start, trace=True, dialect=dialect, estimate=False)
    except Exception as exc:
        return Prediction(tol, failure=f"{type(exc).__name__}: {exc}")
    tr = result.trace
    err = np.abs(tr.contour_error)
    cutting = ~np.isnan(err)
    lines = blocks["line"][np.clip(tr.block_index, 0, len(blocks) - 1)]
    line_errors: dict[int, float] = {}
    for line in np.unique(lines[cutting]):
        line_errors[int(line)] = float(err[cutting & (lines == line)].max())
    idx = np.nonzero(cutting)[0]
    if len(idx) > PREVIEW_POINTS:
        idx = idx[np.linspace(0, len(idx) - 1, PREVIEW_POINTS).astype(int)]
    return Prediction(tol, float(err[cutting].max()) if cutting.any() else 0.0, tr.table[idx].copy(),
                      err[idx].copy(), line_errors, result.sim_time_s)


class PredictionJob:
    """One prediction; run() blocks (a worker thread), cancel() kills the child from any thread."""

    def __init__(self, profile, blocks, start, dialect=None):
        self.args = (profile, np.asarray(blocks), tuple(float(v) for v in start), dialect)
        self._child: subprocess.Popen | None = None
        self._cancelled = threading.Event()

    def run(self) -> Prediction | None:
        from console.ui import verify_child
        if self._cancelled.is_set():
            return None
        try:
            # nice: the prediction yields the CPU to the engine and the UI on a busy machine
            self._child = subprocess.Popen(["nice", "-n", "10", sys.executable, "-m", "console.ui.predict_child"],
                                           stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                           stderr=subprocess.DEVNULL)
            unpin(self._child.pid)        # every CPU, not only the UI's (the client keeps off the engine's)
        except OSError as exc:
            return Prediction(tolerance_for(self.args[0]), failure=f"cannot start the simulation: {exc}")
        child = self._child
        try:
            verify_child.write_frame(child.stdin, sys.path)
            verify_child.write_frame(child.stdin, self.args)
            child.stdin.close()
            message = verify_child.read_frame(child.stdout)
        except Exception as exc:
            message = None if self._cancelled.is_set() else \
                Prediction(tolerance_for(self.args[0]), failure=f"{type(exc).__name__}: {exc}")
        finally:
            if child.poll() is None:
                child.kill()
            child.wait()
        if self._cancelled.is_set():
            return None
        return message if message is not None else Prediction(tolerance_for(self.args[0]),
                                                               failure="the simulation process died")

    def cancel(self) -> None:
        self._cancelled.set()
        child = self._child
        if child is not None and child.poll() is None:
            child.kill()

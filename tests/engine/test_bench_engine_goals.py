"""bench engine's goal lines: each goal met or not from the run's own figures (no machine needed)."""

import importlib.util
from pathlib import Path

import numpy as np

from console.engine.latency import Figures

_spec = importlib.util.spec_from_file_location("bench_engine", Path(__file__).parents[2] / "bench" / "bench_engine.py")
bench_engine = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(bench_engine)


def _fig(p999):
    return Figures(0.0, 0.1, p999, p999)


def test_each_goal_says_met_or_not_from_the_figures():
    cpu = np.array([20.0] * 98 + [70.0, 80.0])        # p50 20, p99 ~70
    lines = bench_engine.goal_lines(cpu, _fig(5.0), _fig(2.0), 3, step_us=0.06)
    assert "p50 20.0 us (goal < 30): met" in lines[0]
    assert lines[1].endswith("NOT met")
    assert "2.50x" in lines[2] and lines[2].endswith("NOT met")
    assert lines[3] == "  overruns 3 (goal 0): NOT met"


def test_a_lateness_within_one_clock_read_of_the_peer_is_met_and_says_why():
    lines = bench_engine.goal_lines(np.full(10, 25.0), _fig(0.2), _fig(0.1), 0, step_us=0.12)
    assert "2.00x, 0.10 us apart: within one clock read (0.12 us)" in lines[2] and lines[2].endswith(": met")
    assert bench_engine.goal_lines(np.full(10, 25.0), _fig(0.2), _fig(0.1), 0, step_us=0.05)[2].endswith("NOT met")


def test_the_clock_step_is_measured():
    assert 0.0 < bench_engine.clock_step_us(1000) < 100.0

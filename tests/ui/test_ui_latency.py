"""L: the loop figures explained with today's numbers, and the latency test's verdict run from the console."""

from __future__ import annotations

import dataclasses
import threading

import numpy as np
from ui_fakes import FakeEngineClient
from ui_helpers import advance, log_text, make_app

from console.engine.api import LoopStats, Status, TaskState
from console.engine.latency import Figures, verdict
from console.ui.engine_notes import EngineNotes
from console.ui.latency_job import LatencyResult


def measured(rate_hz: float, cycle_us: np.ndarray, cpu_us: np.ndarray, overruns: int) -> dict:
    """A `latency-test --json` object from figures, with the command's own verdict."""
    bare, cycle, cpu = Figures.of(cycle_us / 2), Figures.of(cycle_us), Figures.of(cpu_us)
    word, reason = verdict(rate_hz, cycle, cpu, overruns)
    return {"rate_hz": rate_hz, "seconds": 5.0, "bare": bare.to_json(), "cycle": cycle.to_json(),
            "cycle_cpu_us": {"p50": cpu.p50_us, "p99": cpu.p99_us, "max": cpu.max_us}, "overruns": overruns,
            "verdict": word, "reason": reason, "policy": {"cycle": "SCHED_FIFO 50"}, "load_average": 0.4}


class HeldJob:
    """Stands in for LatencyJob: run() waits until the test lets it finish (the real one takes ~16 s)."""

    made: list["HeldJob"] = []

    def __init__(self, profile, result=None):
        self.expected_s = 16.0
        self.release = threading.Event()
        self.cancelled = False
        self.result = result
        HeldJob.made.append(self)

    def run(self):
        self.release.wait(30)
        return None if self.cancelled else self.result

    def cancel(self):
        self.cancelled = True
        self.release.set()


def job_with(result):
    return lambda profile: HeldJob(profile, result)


async def test_the_latency_test_runs_in_a_worker_and_shows_its_verdict(lc30a, monkeypatch):
    rng = np.random.default_rng(1)
    data = measured(150.0, rng.gamma(2.0, 40.0, 3000), rng.gamma(2.0, 60.0, 3000), 0)
    HeldJob.made.clear()
    monkeypatch.setattr("console.ui.screens.latency.LatencyJob", job_with(LatencyResult(data)))
    client = FakeEngineClient(lc30a)                 # in E-stop: the amps are off
    app = make_app(client, lc30a)
    async with app.run_test(size=(120, 40)) as pilot:
        await advance(pilot, app, client)
        await pilot.press("l")
        screen = app.screen
        assert type(screen).__name__ == "LatencyScreen" and len(HeldJob.made) == 1
        await pilot.pause(0.6)                       # the UI thread is free: its timer ran while the test runs
        assert "measuring:" in str(screen.query_one("#latency-state").render())
        assert "no late sample" in str(screen.query_one("#latency-now").render())
        HeldJob.made[0].release.set()
        await app.workers.wait_for_complete()
        await pilot.pause()
        result = str(screen.query_one("#latency-result").render())
        assert f"verdict: {data['verdict']}" in result and data["reason"] in result
        assert f"{data['cycle']['p999_us']:.0f} us" in result and "cycle CPU" in result
        await pilot.press("escape")
        assert f"latency test: {data['verdict']}" in log_text(app)


async def test_machine_on_the_figures_show_but_the_test_waits_for_the_amps_off(lc30a, monkeypatch):
    HeldJob.made.clear()
    monkeypatch.setattr("console.ui.screens.latency.LatencyJob", job_with(None))
    client = FakeEngineClient(lc30a)
    client.state = TaskState.IDLE
    app = make_app(client, lc30a)
    async with app.run_test(size=(120, 40)) as pilot:
        await advance(pilot, app, client)
        await pilot.press("l")
        screen = app.screen
        assert "F2 turns it off first" in str(screen.query_one("#latency-state").render())
        assert HeldJob.made == []
        await pilot.press("escape")
        assert app.screen is app.main


async def test_esc_during_the_test_stops_it(lc30a, monkeypatch):
    HeldJob.made.clear()
    monkeypatch.setattr("console.ui.screens.latency.LatencyJob", job_with(None))
    client = FakeEngineClient(lc30a)
    app = make_app(client, lc30a)
    async with app.run_test(size=(120, 40)) as pilot:
        await advance(pilot, app, client)
        await pilot.press("l")
        await pilot.press("escape")
        assert HeldJob.made[0].cancelled and app.screen is app.main


def test_the_overrun_counter_explained_with_its_figures(lc30a):
    notes = EngineNotes(lc30a)
    notes.on_trace(np.array([((0.0,) * 3, (0.0,) * 3, (0.0021, -0.0004, 0.0))],
                            dtype=[("ref", float, 3), ("act", float, 3), ("ferr", float, 3)]))
    loop = LoopStats(rate_hz=150.0, lateness_p99_us=3100.0, lateness_max_us=12000.0, overruns=226,
                     policy="SCHED_FIFO 50, cpu 1, memory locked, cpu kept awake")
    status = Status(state=TaskState.AUTO, heartbeat=81000, loop=loop)
    text = notes.meaning(status)
    assert "226 of 81000 samples late (0.28%)" in text
    assert text.endswith("The engine runs SCHED_FIFO 50, cpu 1, memory locked, cpu kept awake.")
    assert "within 3.10 ms" in text and "12.00 ms (1.80 periods of 6.67 ms)" in text
    assert "within the following-error limit: worst 0.0021 in" in text
    assert f"{lc30a.max_overruns} late in a row" in text
    faulted = dataclasses.replace(status, state=TaskState.FAULT,
                                  fault="following error x: 0.06000 over the limit 0.05000 at 24.00/min")
    assert "NOT within the following-error limit: following error x" in notes.meaning(faulted)
    # the log's overrun line says it too
    assert any("within the following-error limit" in t for t, _ in notes.on_status(status))

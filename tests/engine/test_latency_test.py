"""The latency test: its verdict from the numbers, its histogram, and the command's JSON on this PC."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from console.engine.latency import Figures, histogram, verdict

ROOT = Path(__file__).resolve().parents[2]


def _f(p50, p99, p999, mx):
    return Figures(p50, p99, p999, mx)


def test_a_quiet_pc_is_fit():
    word, reason = verdict(1000.0, _f(5, 20, 40, 80), _f(30, 50, 60, 90), overruns=0)
    assert word == "fit" and "170 us" in reason


def test_rare_spikes_need_a_card_that_closes_its_loop():
    word, reason = verdict(1000.0, _f(5, 20, 60, 900), _f(30, 50, 60, 90), overruns=0)
    assert word == "needs a card that closes its own loop" and "990 us" in reason


def test_an_overrun_is_never_fit():
    assert verdict(1000.0, _f(5, 20, 40, 80), _f(30, 50, 60, 90), overruns=1)[0] != "fit"


def test_a_pc_that_cannot_keep_the_period_is_not_fit():
    word, reason = verdict(1000.0, _f(100, 800, 1500, 3000), _f(300, 600, 700, 900), overruns=50)
    assert word == "not fit" and "1000 us period" in reason


def test_histogram_counts_every_sample_once():
    values = np.array([1.0, 15.0, 15.0, 700.0, 9000.0])
    counts = histogram(values)
    assert sum(counts) == 5 and counts[0] == 1 and counts[1] == 2 and counts[-1] == 1


@pytest.mark.realtime
def test_latency_test_json_has_every_field():
    out = subprocess.run([sys.executable, "-m", "console", "latency-test", "--seconds", "0.5", "--json"],
                         cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    assert r["rate_hz"] == 1000.0 and r["seconds"] == 0.5
    for part in ("bare", "cycle"):
        assert set(r[part]) == {"p50_us", "p99_us", "p999_us", "max_us"}
        assert 0 <= r[part]["p50_us"] <= r[part]["p99_us"] <= r[part]["p999_us"] <= r[part]["max_us"]
    assert set(r["cycle_cpu_us"]) == {"p50", "p99", "max"} and r["cycle_cpu_us"]["p50"] > 0
    assert r["verdict"] in ("fit", "needs a card that closes its own loop", "not fit") and r["reason"]
    assert r["samples"]["cycle"] >= 400 and r["samples"]["bare"] == 500


@pytest.mark.skipif(len(__import__("os").sched_getaffinity(0)) < 2, reason="needs two CPUs")
def test_the_client_keeps_off_the_engine_cpu_while_it_measures_and_gives_it_back():
    """Every thread of the measuring process leaves the CPU the engine is pinned to, and comes back after."""
    import os
    import threading

    from console.engine.off_cpu import off_the_cpu_of
    mine = os.sched_getaffinity(0)
    engine_cpu = max(mine)
    stop = threading.Event()
    worker = threading.Thread(target=stop.wait, daemon=True)
    worker.start()
    engine = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        os.sched_setaffinity(engine.pid, {engine_cpu})
        with off_the_cpu_of(engine.pid) as others:
            assert others == mine - {engine_cpu}
            assert os.sched_getaffinity(0) == others and os.sched_getaffinity(worker.native_id) == others
        assert os.sched_getaffinity(0) == mine and os.sched_getaffinity(worker.native_id) == mine
    finally:
        engine.kill()
        engine.wait()
        stop.set()


@pytest.mark.skipif(len(__import__("os").sched_getaffinity(0)) < 2, reason="needs two CPUs")
def test_a_child_spawned_while_kept_off_gets_every_cpu_back():
    """The UI's verify/prediction/latency children are unpinned: they may use the engine's CPU's spare time."""
    import os

    from console.engine.off_cpu import off_the_cpu_of, unpin
    mine = os.sched_getaffinity(0)
    engine = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    children = []
    try:
        os.sched_setaffinity(engine.pid, {max(mine)})
        with off_the_cpu_of(engine.pid) as others:
            child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
            children.append(child)
            assert os.sched_getaffinity(child.pid) == others          # inherited from the spawning thread
            unpin(child.pid)
            assert os.sched_getaffinity(child.pid) == mine
        late = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
        children.append(late)
        unpin(late.pid)                                                # not pinned now: nothing to do
        assert os.sched_getaffinity(late.pid) == mine
    finally:
        for p in children + [engine]:
            p.kill()
            p.wait()

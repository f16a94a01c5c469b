"""The cycle gives the golden runs' output sample for sample: DAC, enable, counters, trace, status, events."""

import json

import numpy as np
import pytest

from golden_cycle import RUNS, load, run


def _first_difference(got: np.ndarray, want: np.ndarray) -> str:
    n = min(len(got), len(want))
    bad = np.nonzero(np.any(got[:n].reshape(n, -1) != want[:n].reshape(n, -1), axis=1))[0]
    if len(bad):
        k = int(bad[0])
        return f"first at sample {k + 1}: {got[k].tolist()} instead of {want[k].tolist()}"
    return f"{len(got)} samples instead of {len(want)}"


@pytest.mark.parametrize("name", sorted(RUNS))
def test_cycle_matches_its_golden_run(name):
    want = load(name)
    got = run(name, tape=want)
    for key in ("dac", "enable", "counters"):
        assert np.array_equal(got[key], want[key]), f"{name} {key}: {_first_difference(got[key], want[key])}"
    # the trace rows and the status vectors, digested per sample; the checkpoints say where they part
    if got["digest"][0] != want["digest"][0]:
        k = next(i for i, (a, b) in enumerate(zip(got["checkpoints"], want["checkpoints"])) if a != b)
        pytest.fail(f"{name}: trace or status differ before sample {(k + 1) * 500}; rows there: "
                    f"{got['rows'][k].tolist()} vs {want['rows'][k].tolist()}")
    assert json.loads(got["events"]) == json.loads(str(want["events"]))
    assert json.loads(got["texts"]) == json.loads(str(want["texts"]))


def test_a_changed_cycle_is_caught(monkeypatch):
    """The comparison can fail: a following error 1e-9 off from sample 3000 on moves the digest alone."""
    from console.engine.cycle import Engine
    real = Engine.cycle

    def nudged(self, *args, **kw):
        real(self, *args, **kw)
        if self.sample > 3000:
            self.ferr[0] += 1e-9

    monkeypatch.setattr(Engine, "cycle", nudged)
    want = load("fig3_8")
    got = run("fig3_8", tape=want)
    assert np.array_equal(got["dac"], want["dac"])
    assert got["digest"][0] != want["digest"][0]
    k = next(i for i, (a, b) in enumerate(zip(got["checkpoints"], want["checkpoints"])) if a != b)
    assert (k + 1) * 500 > 3000

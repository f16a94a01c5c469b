"""Issue 20: nothing is imported inside the engine loop (an import is tens of ms without a frame to the card).

In a fresh interpreter, as the engine process starts (process_main.preload, the card, the Engine),
then every command path of the task states is driven on the SimCard: no module may load after that.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np

from console.gcode.canon import Block, Kind, blocks_to_array

SCRIPT = r"""
import json, sys
import numpy as np
from console.engine import process_main                  # what the spawned engine process imports
from console.cards.factory import open_card
from console.engine.cycle import Engine
from console.engine.dispatch import handle
from console.profile import load_profile

profile = load_profile("lc30a")
process_main.preload()
card = open_card("sim", profile)
card.open()
eng = Engine(profile, card)
blocks = np.load(sys.argv[1])
before = set(sys.modules)

def cmd(name, **args):
    ok, why = handle(eng, name, args)
    assert ok, (name, why)

def run_until(pred, n=200000):
    for _ in range(n):
        eng.cycle((eng.sample + 1) * eng.period_s)
        if pred():
            return
    raise AssertionError(("stuck", eng.state, eng.auto_state, eng.fault))

def state(): return eng.state.value
def auto(): return eng.auto_state.value

eng.cycle(eng.period_s)
cmd("estop_reset"); cmd("machine_on"); cmd("home")
run_until(lambda: state() != "HOMING")
assert all(eng.homed), (eng.state, eng.fault)
cmd("program_begin", program_name="p", total=len(blocks))
cmd("program_chunk", data=blocks.tobytes()); cmd("program_end")
cmd("run")
run_until(lambda: auto() == "STOPPED")
cmd("resume")
run_until(lambda: state() == "IDLE")
cmd("step")                                              # single block through the program
steps = 0
while state() != "IDLE":
    run_until(lambda: auto() in ("STEP_WAIT", "STOPPED") or state() == "IDLE")
    if state() != "IDLE":
        cmd("step"); steps += 1
assert steps >= 3, steps
cmd("set_single_block", on=False)
cmd("run")                                               # and a feed hold with resume
run_until(lambda: eng.sample % 50 == 0)
cmd("hold")
run_until(lambda: auto() == "HELD")
cmd("resume")
run_until(lambda: auto() == "STOPPED")
cmd("abort")
run_until(lambda: state() == "IDLE")
cmd("mdi", blocks=blocks[:1].tobytes())
run_until(lambda: state() == "IDLE")
cmd("jog", axis="x", direction=1)
run_until(lambda: True, 30)
cmd("jog_stop", axis="x")
run_until(lambda: state() == "IDLE")
cmd("estop"); run_until(lambda: True, 3); cmd("estop_reset"); cmd("machine_on")
print(json.dumps(sorted(m for m in set(sys.modules) - before)))
"""


def _program():
    return blocks_to_array([
        Block(Kind.LINE, 1, end=(0.2, 0.1, -0.05), feed=30.0),
        Block(Kind.STOP, 2),
        Block(Kind.ARC, 3, end=(0.3, 0.2, -0.05), center=(0.2, 0.2, -0.05), direction=1, turns=1,
              feed=30.0),
        Block(Kind.LINE, 4, end=(0.1, 0.1, -0.05), feed=30.0),
        Block(Kind.END, 5),
    ])


def test_no_module_is_imported_after_the_engine_started(tmp_path):
    path = tmp_path / "blocks.npy"
    np.save(path, _program())
    done = subprocess.run([sys.executable, "-c", SCRIPT, str(path)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    loaded = json.loads(done.stdout.strip().splitlines()[-1])
    assert loaded == [], f"imported inside the loop: {loaded}"

"""The engine's memory reserve: after it, new objects and buffers take no page fault (fresh interpreters)."""

import json
import subprocess
import sys

_PROBE = """
import json, sys
def minor_faults():
    return int(open("/proc/self/stat").read().rsplit(")", 1)[1].split()[7])
if sys.argv[1] == "reserve":
    from console.engine.memory_reserve import reserve_memory
    problem = reserve_memory()
else:
    problem = "none asked"
f0 = minor_faults()
small = [bytes(48) for _ in range(20000)]          # ~2 MB of the interpreter's small objects
large = [bytearray(4000) for _ in range(500)]      # ~2 MB of malloc'ed buffers
print(json.dumps({"faults": minor_faults() - f0, "problem": problem}))
"""


def _faults(mode: str) -> dict:
    out = subprocess.run([sys.executable, "-c", _PROBE, mode], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def test_allocations_after_the_reserve_take_no_new_pages():
    without, with_reserve = _faults("none"), _faults("reserve")
    assert with_reserve["problem"] == ""
    assert without["faults"] > 500                 # ~4 MB of new pages: about 1000 faults of 4 kB
    assert with_reserve["faults"] < without["faults"] / 20

"""The latency test from the console: `mill-console latency-test --json` in a child process, its verdict shown.

No Textual. The child is the command itself (console/engine/latency.py does the
measuring), so the console's UI thread and its engine client keep their CPU and
the GIL; run() blocks a worker thread, cancel() kills the child from any thread.
The child is not niced: it measures what real-time priority gets on this PC.
"""

from __future__ import annotations

import json
import subprocess
import sys
import threading
from dataclasses import dataclass, field

from console.engine.off_cpu import unpin

SECONDS = 5.0            # per measurement (bare clock, then the full cycle): 10 s of measuring
START_S = 6.0            # about what starting the engine process and the spawned clock cost here


@dataclass
class LatencyResult:
    data: dict = field(default_factory=dict)     # the `latency-test --json` object
    failure: str = ""

    def lines(self) -> list[str]:
        """The verdict and the figures it rests on, as the command prints them."""
        if self.failure:
            return [f"latency test failed: {self.failure}"]
        d = self.data
        out = [f"verdict: {d['verdict']}", f"  {d['reason']}", "",
               f"{'':16}{'p50':>10}{'p99':>10}{'p99.9':>10}{'max':>10}"]
        for label, key in (("bare clock late", "bare"), ("full cycle late", "cycle")):
            f = d[key]
            out.append(f"{label:16}" + "".join(f"{f[k]:>7.0f} us" for k in ("p50_us", "p99_us", "p999_us", "max_us")))
        cpu = d["cycle_cpu_us"]
        out.append(f"{'cycle CPU':16}{cpu['p50']:>7.0f} us{cpu['p99']:>7.0f} us{'':10}{cpu['max']:>7.0f} us")
        out.append(f"overruns {d['overruns']} at {d['rate_hz']:g} Hz ({1e6 / d['rate_hz']:.0f} us period), "
                   f"{d['seconds']:g} s each, load average {d.get('load_average', float('nan')):.1f}; "
                   f"{d.get('policy', {}).get('cycle', '')}")
        return out


class LatencyJob:
    def __init__(self, profile, seconds: float = SECONDS):
        self.seconds = seconds
        self.expected_s = 2 * seconds + START_S
        self.argv = [sys.executable, "-m", "console", "latency-test", "--profile", str(profile.path),
                     "--rate", f"{profile.sample_hz:g}", "--seconds", f"{seconds:g}", "--json"]
        self._child: subprocess.Popen | None = None
        self._cancelled = threading.Event()

    def run(self) -> LatencyResult | None:
        """None when cancelled."""
        try:
            self._child = subprocess.Popen(self.argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            unpin(self._child.pid)        # its own engine chooses its CPU among all of them
        except OSError as exc:
            return LatencyResult(failure=f"cannot start it: {exc}")
        if self._cancelled.is_set():       # cancelled while it was starting
            self._child.kill()
        out, err = self._child.communicate()
        if self._cancelled.is_set():
            return None
        try:
            data = json.loads(out)
        except ValueError:
            last = (err.strip().splitlines() or [f"exit status {self._child.returncode}"])[-1]
            return LatencyResult(failure=last)
        if self._child.returncode != 0 or "verdict" not in data:
            return LatencyResult(failure=data.get("error") or f"exit status {self._child.returncode}")
        return LatencyResult(data)

    def cancel(self) -> None:
        self._cancelled.set()
        child = self._child
        if child is not None and child.poll() is None:
            child.kill()

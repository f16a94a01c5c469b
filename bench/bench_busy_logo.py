"""The seed's logo run N times over a pty to `card-emulator` with two busy loops beside it: card lost, end points, frame gaps.

Each run is the command a user types (`mill-console run ... --card serial:/dev/pts/N --json`), one
emulator process serving all of them back to back. The peer is the same command with `--virtual`
(in-process engine, simulated card, virtual clock): its end point is the one every run must reach.
Runs: MILL_BUSY_RUNS (default 20; --quick: 1). Each run takes about 4-5 minutes of wall clock.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PROGRAM = str(ROOT / "tests" / "data" / "fig3_10_logo.nc")
RUN_ARGS = [PROGRAM, "--profile", "lc30a", "--dialect", "rs274d", "--work-offset", "0,0,-1", "--json"]
BUSY_LOOPS = 2
END_TOLERANCE = 0.002             # in: the end point within two encoder-scale steps of the peer's


def console(*args: str, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "console", *args], capture_output=True, text=True, **kw)


def outcome(proc: subprocess.CompletedProcess) -> dict:
    try:
        return json.loads(proc.stdout)
    except json.JSONDecodeError:
        return {"ok": False, "error": f"no JSON (exit {proc.returncode}): {proc.stderr.strip()[-300:]}"}


def busy_loops(n: int) -> list[subprocess.Popen]:
    return [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(n)]


def card_lost(result: dict) -> bool:
    text = json.dumps(result.get("faults", [])) + str(result.get("error", ""))
    return "card lost" in text


def end_error(result: dict, expected: dict) -> float:
    final = result.get("final_position") or {}
    if not final:
        return float("inf")
    return max(abs(final[a] - expected[a]) for a in expected)


def run(quick: bool = False) -> None:
    runs = 1 if quick else int(os.environ.get("MILL_BUSY_RUNS", "20"))
    peer = outcome(console("run", *RUN_ARGS, "--virtual"))
    expected = peer.get("final_position")
    if not peer.get("ok") or not expected:
        print(f"peer run (--virtual) failed: {peer}")
        return
    print(f"peer: run --virtual ends at {expected}, max following error {peer.get('max_following_error')}")
    emu = subprocess.Popen([sys.executable, "-m", "console", "card-emulator", "--profile", "lc30a", "--pty"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    path = emu.stdout.readline().strip()
    loops = busy_loops(BUSY_LOOPS)
    print(f"{runs} runs over {path} with {BUSY_LOOPS} busy loops beside them (load {os.getloadavg()[0]:.1f}):",
          flush=True)
    lost = at_end = 0
    gaps_by_state: dict[str, float] = {}
    try:
        for i in range(1, runs + 1):
            t0 = time.monotonic()
            result = outcome(console("run", *RUN_ARGS, "--card", f"serial:{path}"))
            err = end_error(result, expected)
            lost += card_lost(result)
            at_end += bool(result.get("ok")) and err <= END_TOLERANCE
            for state, gap in (result.get("frame_gap_by_state_ms") or {}).items():
                gaps_by_state[state] = max(gaps_by_state.get(state, 0.0), gap)
            print(f"  run {i:2d}: ok {result.get('ok')}  end error {err:.4f} in  max frame gap "
                  f"{result.get('max_frame_gap_ms')} ms  faults {result.get('faults', result.get('error'))}  "
                  f"{time.monotonic() - t0:.0f} s wall, load {os.getloadavg()[0]:.1f}", flush=True)
            if not result.get("ok"):
                print(f"          frame gaps by state (ms): {result.get('frame_gap_by_state_ms')}", flush=True)
    finally:
        for p in loops:
            p.kill()
            p.wait()
        emu.terminate()
        _, emu_err = emu.communicate(timeout=30)
    summary = emu_err.strip().splitlines()[-1] if emu_err.strip() else "(no summary)"
    print(f"runs {runs}, card lost {lost}, ending on the end point {at_end}/{runs}")
    print("largest frame gap per task state (ms): "
          + ", ".join(f"{s} {g:.1f}" for s, g in sorted(gaps_by_state.items())))
    print(f"emulator: {summary}")


if __name__ == "__main__":
    run(quick="--quick" in sys.argv)

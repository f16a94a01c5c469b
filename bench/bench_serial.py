"""Serial card link: round-trip time over a pty and the highest 3-axis rate it sustains (TCP and SimCard as peers)."""

from __future__ import annotations

import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from console.cards.serial import SerialCard
from console.cards.sim import SimCard
from console.profile import load_profile, resolve_profile_path

RATES_HZ = (150, 500, 1000, 2000, 4000, 8000, 12000, 16000, 20000)
SUSTAINED_MISSING = 0.001          # at most 0.1 % of replies late or lost
TRIALS = 3                         # a rate is sustained when most trials pass (other load shares the CPUs)


class Emulator:
    """`mill-console card-emulator` in its own process (a card is separate hardware: no shared GIL)."""

    def __init__(self, profile_path: str, *args: str):
        self.proc = subprocess.Popen([sys.executable, "-m", "console", "card-emulator", "--profile",
                                      profile_path, *args], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                     text=True)
        self.path = self.proc.stdout.readline().strip()

    def close(self) -> None:
        self.proc.terminate()
        try:
            self.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self.proc.stdout.close()


def profile_at(rate_hz: float, workdir: Path) -> str:
    """A copy of lc30a.toml with sample_hz = rate_hz (the emulated plant runs at the profile's rate)."""
    text = resolve_profile_path("lc30a").read_text()
    text = re.sub(r"(?m)^sample_hz\s*=.*$", f"sample_hz = {float(rate_hz)}", text)
    path = workdir / f"lc30a-{int(rate_hz)}.toml"
    path.write_text(text)
    return str(path)


def round_trips_us(card, n: int) -> list[float]:
    """write() then read() back to back (lockstep): each is one round trip of the link."""
    out = []
    card.read()
    for _ in range(n):
        t0 = time.perf_counter()
        card.write([10, -10, 5], True)
        card.read()
        out.append((time.perf_counter() - t0) * 1e6)
    return out


def paced(card, rate_hz: float, seconds: float) -> tuple[int, int, bool]:
    """Run read/write on the wall clock at rate_hz; (periods, missing replies, link ok and rate kept).

    A host that cannot keep the rate falls behind its grid and would run back to back (still in
    lockstep, so no reply would be missing): that counts as not sustained too."""
    period = 1.0 / rate_hz
    n = max(50, int(seconds * rate_hz))
    missing0 = card.stats()["missing"]
    start = next_t = time.perf_counter()
    ok = True
    for _ in range(n):
        next_t += period
        reading = card.read()
        ok = ok and reading.status.ok
        card.write([10, -10, 5], True)
        while True:                                  # sleep most of the period, spin the end
            left = next_t - time.perf_counter()
            if left <= 0:
                break
            if left > 0.0003:
                time.sleep(left - 0.0002)
    kept = time.perf_counter() - start <= n * period * 1.01 + period
    card.read()
    return n, card.stats()["missing"] - missing0, ok and kept


def trial(path: str, rate_hz: float, seconds: float, link_args=("--pty",)) -> tuple[int, int, bool]:
    """One paced run against a fresh emulator process."""
    emu = Emulator(path, *link_args)
    try:
        card = SerialCard(emu.path, load_profile(path), watchdog_s=max(0.05, 20 / rate_hz))
        card.open()
        try:
            return paced(card, rate_hz, seconds)
        finally:
            card.close()
    finally:
        emu.close()


def pstats(values: list[float]) -> str:
    v = sorted(values)
    return (f"p50 {statistics.median(v):7.0f} us  p99 {v[int(0.99 * (len(v) - 1))]:7.0f} us  "
            f"max {v[-1]:7.0f} us")


def host_priority() -> tuple[str, object]:
    """Run the paced host like the engine: SCHED_FIFO 50 on CPU 0 when permitted (restored afterwards)."""
    saved = (os.sched_getscheduler(0), os.sched_getparam(0), os.sched_getaffinity(0))
    try:
        os.sched_setaffinity(0, {0})
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(50))
        return "SCHED_FIFO 50, cpu 0", saved
    except (AttributeError, OSError) as exc:
        return f"normal priority ({exc})", saved


def restore_priority(saved) -> None:
    policy, param, cpus = saved
    try:
        os.sched_setscheduler(0, policy, param)
        os.sched_setaffinity(0, cpus)
    except (AttributeError, OSError):
        pass


def run(quick: bool = False) -> None:
    n_rtt = 300 if quick else 3000
    seconds = 0.3 if quick else 2.0
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        base = profile_at(150, work)
        profile = load_profile(base)
        print(f"link round trip: write a HOST_CYCLIC, read its CARD_CYCLIC back ({n_rtt} frames, lockstep):")
        for label, args in (("pty", ("--pty",)), ("tcp", ("--tcp", "0"))):
            emu = Emulator(base, *args)
            try:
                card = SerialCard(emu.path, profile, reply_timeout_s=1.0, watchdog_s=2.0)
                card.open()
                rtt = round_trips_us(card, n_rtt)
                card.close()
                print(f"  {label:4s} {pstats(rtt)}")
            finally:
                emu.close()
        direct = SimCard(profile)
        t0 = time.perf_counter()
        for _ in range(n_rtt):
            direct.read()
            direct.write([10, -10, 5], True)
        print(f"  peer: SimCard in-process, no link: {(time.perf_counter() - t0) / n_rtt * 1e6:.1f} us per read+write")
        policy, saved = host_priority()
        print(f"highest rate sustained with 3 axes (host paced on the wall clock, {policy}; {seconds:g} s x "
              f"{TRIALS} trials per rate; sustained = most trials with <= {SUSTAINED_MISSING:.1%} replies "
              f"missing, the link never lost and the rate kept within 1 %):")
        best = {"pty": 0, "tcp": 0}
        live = {"pty": True, "tcp": True}
        try:
            for rate in RATES_HZ:
                path = profile_at(rate, work)
                cells = []
                for label, args in (("pty", ("--pty",)), ("tcp", ("--tcp", "0"))):
                    if not live[label]:
                        cells.append(f"{label} -")
                        continue
                    results = [trial(path, rate, seconds, args) for _ in range(TRIALS)]
                    passed = sum(1 for n, missing, ok in results if ok and missing <= SUSTAINED_MISSING * n)
                    missing = sum(m for _, m, _ in results)
                    cells.append(f"{label} {passed}/{TRIALS} ({missing} missing)")
                    if passed * 2 > TRIALS:
                        best[label] = rate
                    if passed == 0:
                        live[label] = False
                print(f"  {rate:6d} Hz: " + "   ".join(f"{c:26s}" for c in cells), flush=True)
                if not any(live.values()):
                    break
        finally:
            restore_priority(saved)
        print(f"highest sustained rate, 3 axes: pty {best['pty']} Hz, tcp (peer) {best['tcp']} Hz")


if __name__ == "__main__":
    run(quick="--quick" in sys.argv)

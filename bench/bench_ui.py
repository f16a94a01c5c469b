"""UI benchmark: DRO refresh rate and UI-process CPU while the engine runs at 1 kHz (bench-mill-mm)
and the contour-error prediction of a verified program runs in the background."""

from __future__ import annotations

import asyncio
import math
import time

from console.profile import load_profile

GOAL_REFRESH_HZ = 20.0
GOAL_CPU_PCT = 30.0
KEY_REPEAT_S = 1 / 30     # a keyboard's auto-repeat (25-33 Hz); each repeat renews the 0.15 s jog keep-alive


SPIRAL_SEGMENTS = 12000


def _client(profile):
    """The engine process if it can start here, else the in-process virtual engine (its CPU then counts)."""
    from console.engine import connect
    try:
        return connect(profile, "sim", virtual=False), False
    except Exception as exc:
        print(f"  engine process unavailable ({type(exc).__name__}: {exc}); in-process virtual engine")
        return connect(profile, "sim", virtual=True), True


def _long_program(path, profile) -> None:
    """A 12000-segment spiral inside the bench mill's travel: its prediction (7.5 s alone for 3000 segments
    on an idle 2-CPU machine) outlasts the 10 s measurement."""
    lo = [profile.axes[a].soft_min for a in "xy"]
    hi = [profile.axes[a].soft_max for a in "xy"]
    cx, cy = (lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2
    r_max = 0.4 * min(hi[0] - lo[0], hi[1] - lo[1])
    lines = ["G90 G21 F2000"]
    for k in range(SPIRAL_SEGMENTS):
        a, r = k * 0.05, r_max * (0.2 + 0.8 * k / SPIRAL_SEGMENTS)
        lines.append(f"G1 X{cx + r * math.cos(a):.3f} Y{cy + r * math.sin(a):.3f}")
    lines.append("M2")
    path.write_text("\n".join(lines) + "\n")


def _start_prediction(app, profile) -> None:
    import tempfile
    from pathlib import Path

    from console.gcode.verify import verify_program
    from console.ui.rules import LoadedProgram
    path = Path(tempfile.mkdtemp()) / "spiral.ngc"
    _long_program(path, profile)
    start = app.link.snapshot.status.machine_pos
    report = verify_program(path, profile, "ngc", start=start, estimate=False)
    app.main.programs.program = LoadedProgram(str(path), [], report, "verified")
    app.main.programs.start_prediction()


def _predicting(app) -> bool:
    job = app.main.programs.prediction
    child = getattr(job, "_child", None)
    return child is not None and child.poll() is None


async def _measure(profile, size, seconds: float) -> dict:
    from console.ui.app import MillApp
    from console.ui.link import ThreadLink

    client, virtual = _client(profile)
    app = MillApp(ThreadLink(client, virtual=virtual), profile, persist=False)
    try:
        async with app.run_test(size=size) as pilot:
            for key in ("f1", "f2"):
                await pilot.press(key)
                await asyncio.sleep(0.3)
            dro, plot = app.main.query_one("#dro"), app.main.query_one("#plot")
            _start_prediction(app, profile)
            await asyncio.sleep(0.5)
            predicting_at_start = _predicting(app)
            renders0, redraws0, polls0 = dro.renders, plot.redraws, app.main._polls
            xs = [app.link.snapshot.status.machine_pos[0]]
            cpu0, wall0 = time.process_time(), time.perf_counter()
            direction, next_flip = 1, wall0 + 1.0
            while time.perf_counter() - wall0 < seconds:
                if time.perf_counter() > next_flip:   # back and forth so the DRO keeps changing
                    direction, next_flip = -direction, next_flip + 1.0
                # a key repeat renews the jog; simulate_key posts it like a terminal would (pilot.press waits
                # for the app to go idle, which a live DRO never does, and would pace the test itself)
                app.simulate_key("right" if direction > 0 else "left")
                await asyncio.sleep(KEY_REPEAT_S)
                xs.append(app.link.snapshot.status.machine_pos[0])
            wall = time.perf_counter() - wall0
            cpu = time.process_time() - cpu0
            predicting = predicting_at_start and _predicting(app)
            status = app.link.snapshot.status
            polls = app.main._polls
            travel = max(xs) - min(xs)
            await pilot.pause(0.2)        # the last posted keys are handled before the app (and its screens) go
            return {"size": f"{size[0]}x{size[1]}", "virtual": virtual, "wall_s": wall,
                    "dro_hz": (dro.renders - renders0) / wall, "plot_hz": (plot.redraws - redraws0) / wall,
                    "cpu_pct": 100.0 * cpu / wall, "poll_hz": (polls - polls0) / wall,
                    "travel": travel, "engine_hz": status.loop.rate_hz,
                    "policy": status.loop.policy, "state": status.state.value, "predicting": predicting,
                    "fault": status.fault}
    finally:
        client.close()


async def _peer(size, seconds: float) -> float:
    """The same machine's ceiling: a bare Textual app repainting one number on the console's poll timer."""
    from textual.app import App
    from textual.widgets import Static

    from console.ui.screens.main import STATUS_POLL_S

    class Peer(App):
        def compose(self):
            yield Static("0", id="n")

        def on_mount(self) -> None:
            self.count = 0
            self.set_interval(STATUS_POLL_S, self.tick)

        def tick(self) -> None:
            self.count += 1
            self.query_one("#n", Static).update(str(self.count))

    app = Peer()
    async with app.run_test(size=size) as pilot:
        start, t0 = app.count, time.perf_counter()
        await asyncio.sleep(seconds)
        rate = (app.count - start) / (time.perf_counter() - t0)
        await pilot.pause()
    return rate


def run(quick: bool = False) -> None:
    profile = load_profile("bench-mill-mm")
    seconds = 3.0 if quick else 10.0
    print(f"profile {profile.name}: engine {profile.sample_hz:.0f} Hz; jogging X back and forth {seconds:.0f} s "
          f"per size (headless Textual, the full render pipeline runs)")
    rows = [asyncio.run(_measure(profile, size, seconds)) for size in ((80, 24), (160, 48))]
    peer_hz = asyncio.run(_peer((80, 24), min(seconds, 5.0)))
    print(f"{'size':>8} {'DRO refresh/s':>14} {'plot redraw/s':>14} {'UI CPU % core':>14} "
          f"{'engine Hz':>10} {'X range':>8}  engine")
    for r in rows:
        where = "in UI process (virtual, CPU included)" if r["virtual"] else f"own process ({r['policy']})"
        pred = "prediction running throughout" if r["predicting"] else "PREDICTION NOT RUNNING throughout"
        print(f"{r['size']:>8} {r['dro_hz']:>14.1f} {r['plot_hz']:>14.1f} {r['cpu_pct']:>14.1f} "
              f"{r['engine_hz']:>10.0f} {r['travel']:>8.2f}  {where}; state {r['state']}; {pred}")
        if r["fault"]:   # a faulted engine stops the jog, so the DRO has nothing to repaint: say why
            print(f"{'':>8} engine fault during the run: {r['fault']}")
    import os
    from console.ui.screens.main import STATUS_POLL_S
    print(f"peer: a bare Textual app repainting one number every {1000 * STATUS_POLL_S:.0f} ms ran {peer_hz:.1f} "
          f"repaints/s in the same run (load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)")
    worst_hz = min(r["dro_hz"] for r in rows)
    worst_cpu = max(r["cpu_pct"] for r in rows)
    print("(DRO refresh = repaints of the DRO widget, which repaints only when a shown value changes; "
          "UI CPU = time.process_time of the UI process: Textual, the engine thread, the client; the "
          "prediction's simulation runs in a child process, niced, and is not counted)")
    print(f"goal: >= {GOAL_REFRESH_HZ:.0f} refreshes/s -> {'met' if worst_hz >= GOAL_REFRESH_HZ else 'MISSED'}"
          f" ({worst_hz:.1f}); < {GOAL_CPU_PCT:.0f}% of one core -> "
          f"{'met' if worst_cpu < GOAL_CPU_PCT else 'MISSED'} ({worst_cpu:.1f}%)"
          + ("" if all(r["predicting"] for r in rows) else
             "; NOT the goal's condition: the prediction was not running throughout"))

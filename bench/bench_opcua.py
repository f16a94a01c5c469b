"""The engine with and without the OPC UA server attached and a client subscribed, same run, side by side."""

from __future__ import annotations

import multiprocessing as mp
import os
import socket
import tempfile
import time

import numpy as np

from console.engine import connect
from console.engine.ipc import OVERRUNS
from console.engine.latency import jog_back_and_forth
from console.profile import load_profile
from console.shopfloor.watch import watch_process_main

SUBSCRIBE_MS = 50
SUBSCRIBE_LEAD_S = 8.0


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _measure(profile, seconds: float, with_server: bool) -> dict:
    client = connect(profile, "sim", virtual=False)
    server = sub = None
    extra = {}
    try:
        if with_server:
            from console.shopfloor.process import ServerProcess
            port = _free_port()
            server = ServerProcess(profile, "127.0.0.1", port, client.shm.name)
            url = server.start()
            ctx = mp.get_context("spawn")
            q = ctx.Queue()
            sub = ctx.Process(target=watch_process_main, args=(url, seconds + SUBSCRIBE_LEAD_S, q))
            sub.start()
            time.sleep(SUBSCRIBE_LEAD_S)              # the client connects and subscribes before we measure
        client.estop_reset()
        client.machine_on()
        start_overruns = int(client.shm.ctrl[OVERRUNS])
        jog_back_and_forth(client, seconds)
        timing = client.shm.recent_timing()
        n = min(len(timing), int(seconds * profile.sample_hz))
        timing = timing[-n:]
        overruns = int(client.shm.ctrl[OVERRUNS]) - start_overruns
        if sub is not None:
            kind, count = q.get(timeout=60)
            extra["notifications_per_s"] = count / (seconds + SUBSCRIBE_LEAD_S)
    finally:
        if server is not None:
            server.stop()
        if sub is not None:
            sub.join(10)
            if sub.is_alive():
                sub.terminate()
        client.close()
    late = timing["lateness_us"].astype(float)
    cpu = timing["cpu_us"].astype(float)
    return {"late": np.percentile(late, [50, 99, 99.9]).tolist() + [float(late.max())],
            "cpu": np.percentile(cpu, [50, 99]).tolist(), "overruns": overruns, "samples": n, **extra}


def run(quick: bool = False) -> None:
    os.environ.setdefault("XDG_CONFIG_HOME", tempfile.mkdtemp(prefix="bench-opcua-"))
    seconds = 3.0 if quick else 10.0
    profile = load_profile("lc30a")
    print(f"engine process, lc30a at {profile.sample_hz:g} Hz, {seconds:g} s each, x jogging; "
          f"without and with the OPC UA server (update {profile.opcua.update_hz:g} Hz) and a client "
          f"subscribed to every variable ({SUBSCRIBE_MS} ms)")
    print(f"{'':>16} {'late p50':>9} {'p99':>8} {'p99.9':>8} {'max':>8} {'cpu p50':>8} {'cpu p99':>8} "
          f"{'overruns':>8}")
    rows = []
    for label, with_server in (("no server", False), ("server + client", True), ("no server again", False)):
        m = _measure(profile, seconds, with_server)
        rows.append(m)
        p50, p99, p999, mx = m["late"]
        note = (f"  subscriber saw {m['notifications_per_s']:.0f} data changes/s"
                if with_server else "")
        print(f"{label:>16} {p50:>6.1f} us {p99:>5.1f} us {p999:>5.1f} us {mx:>5.1f} us {m['cpu'][0]:>5.1f} us "
              f"{m['cpu'][1]:>5.1f} us {m['overruns']:>8d}{note}")
    base_cpu = (rows[0]["cpu"][0] + rows[2]["cpu"][0]) / 2
    print(f"cpu p50 with the server / without (mean of the two runs without): {rows[1]['cpu'][0] / base_cpu:.2f}")
    print(f"load average while measuring: {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")


if __name__ == "__main__":
    run()

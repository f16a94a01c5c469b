"""Start and stop the OPC UA server in its own process, beside a console that owns the engine."""

from __future__ import annotations

import asyncio
import logging
import multiprocessing as mp
import sys
import time

STOP_TIMEOUT_S = 3.0
READY_TIMEOUT_S = 90.0       # imports and a first-use RSA key on a busy machine


def server_main(profile_path: str, host: str, port: int, shm_name: str, sample_hz: float, conn) -> None:
    """The child process: attach to the status memory read-only and serve until the console goes."""
    from console.profile.loader import load_profile
    from console.shopfloor.server import serve
    from console.shopfloor.status_source import ShmStatusSource
    logging.basicConfig(stream=sys.stderr, level=logging.WARNING, format="mill-console opcua: %(message)s")
    profile = load_profile(profile_path)
    source = ShmStatusSource(shm_name, sample_hz, untrack=False)
    try:
        asyncio.run(serve(profile, host, port, source, conn))
    except KeyboardInterrupt:
        pass
    finally:
        source.close()


class ServerProcess:
    """The owner's handle: `conn` carries requests from the server; the owner answers them (RemoteGate)."""

    def __init__(self, profile, host: str, port: int, shm_name: str):
        ctx = mp.get_context("spawn")
        self.conn, child = ctx.Pipe()
        self.proc = ctx.Process(target=server_main, name="mill-console-opcua", daemon=True,
                                args=(profile.path, host, port, shm_name, profile.sample_hz, child))
        self.endpoint = ""

    def start(self) -> str:
        self.proc.start()
        if not self.conn.poll(READY_TIMEOUT_S):
            self.stop()
            raise RuntimeError("the OPC UA server did not start (see the messages above)")
        try:
            msg = self.conn.recv()
        except (EOFError, OSError):
            self.stop()
            raise RuntimeError("the OPC UA server stopped at start-up (see the messages above)") from None
        self.endpoint = msg[1]
        return self.endpoint

    def stop(self) -> None:
        """Ask for a last publish (subscribers see the final state), then end the process."""
        if self.proc.is_alive() and self.endpoint:
            try:
                self.conn.send(("stop",))
                end = time.monotonic() + STOP_TIMEOUT_S
                while time.monotonic() < end:
                    if self.conn.poll(0.1) and self.conn.recv()[0] == "stopped":
                        self.proc.join(STOP_TIMEOUT_S)
                        break
            except (EOFError, OSError):
                pass
        if self.proc.is_alive():
            self.proc.terminate()
            self.proc.join(5)
        try:
            self.conn.close()
        except OSError:
            pass

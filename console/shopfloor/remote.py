"""The console's side of remote operation: nothing remote acts unless the operator armed it here."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from console.profile.user_dir import config_dir

NOT_ARMED = "refused: remote operation is not armed at the console"


def program_store(profile) -> Path:
    store = profile.opcua.program_store
    return Path(store).expanduser() if store else config_dir() / "programs"


@dataclass
class RemoteNotice:
    """What the console shows: who asked for what, and the answer."""
    user: str
    action: str
    ok: bool
    text: str


class RemoteGate:
    """Answers the server's requests with the engine client, under the machine's own rules.

    `verify(path, work_offset)` returns (blocks, error text or ""); the same verify a local load runs,
    with the machine's current work offset.
    """

    def __init__(self, client, conn, profile, verify, notify=None):
        self.client = client
        self.conn = conn
        self.profile = profile
        self.verify = verify
        self.notify = notify or (lambda notice: None)
        self.armed = False
        self.last_sender = ""

    def announce(self, program: str, estimate_s: float | None) -> None:
        """The loaded program and its verify estimate, for the server's estimated time left."""
        self.conn.send(("estimate", program, estimate_s))

    def arm(self, on: bool) -> None:
        self.armed = bool(on)
        self.conn.send(("armed", self.armed))

    def poll(self) -> int:
        """Answer every waiting request; returns how many. Call it from the console's own loop."""
        handled = 0
        while self.conn.poll(0):
            msg = self.conn.recv()
            if msg[0] != "request":
                continue
            _, req, kind, arg, user = msg
            ok, text = self._answer(kind, arg)
            if ok and kind == "load":
                self.last_sender = user or "?"
            self.conn.send(("reply", req, ok, text))
            self.notify(RemoteNotice(user or "?", f"{kind} {arg}".strip(), ok, text))
            handled += 1
        return handled

    def _answer(self, kind: str, arg: str) -> tuple[bool, str]:
        if not self.armed:
            return False, NOT_ARMED
        if kind == "load":
            return self._load(arg)
        if kind == "reset":
            if self.client.status().state.value == "ESTOP":
                return False, "refused: E-stop is released only at the machine"
            return _ack(self.client.reset())
        action = {"start": self.client.run, "hold": self.client.hold, "resume": self.client.resume}.get(kind)
        if action is None:
            return False, f"refused: unknown request {kind!r}"
        return _ack(action())

    def _load(self, name: str) -> tuple[bool, str]:
        store = program_store(self.profile).resolve()
        path = (store / name).resolve()
        if not name or path.parent != store:
            return False, f"refused: {name!r} is not a file name in the program store {store}"
        if not path.is_file():
            return False, f"refused: {name!r} is not in the program store {store}"
        result = self.verify(path, self.client.status().work_offset)
        blocks, error = result[0], result[1]
        if error:
            return False, f"refused: {name} does not verify: {error}"
        ok, text = _ack(self.client.load_program(blocks, str(path)))
        if ok and len(result) > 2:
            self.announce(str(path), result[2])
        return ok, (f"loaded {name}: {len(blocks)} blocks, verified" if ok else text)


def _ack(ack) -> tuple[bool, str]:
    return (True, "ok") if ack.ok else (False, f"refused: {ack.reason}")


class GateThread:
    """Answers remote requests on its own thread, so a remote load's verify never blocks the console."""

    def __init__(self, gate: RemoteGate, period_s: float = 0.05):
        import threading
        self.gate = gate
        self.period_s = period_s
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, name="opcua-gate", daemon=True)

    def start(self) -> None:
        self._thread.start()

    def _loop(self) -> None:
        while not self._stop.wait(self.period_s):
            try:
                self.gate.poll()
            except (EOFError, OSError):
                return                      # the server process is gone: nothing more to answer

    def stop(self) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=2.0)

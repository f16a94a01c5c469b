"""The console's remote gate: nothing remote acts until the operator arms it; loads come verified from the store."""

import multiprocessing as mp
from pathlib import Path

import pytest

from console.engine import connect
from console.profile import load_profile
from console.shopfloor.attach import verify_for_remote
from console.shopfloor.remote import NOT_ARMED, RemoteGate, program_store

DATA = Path(__file__).resolve().parents[1] / "data"


@pytest.fixture
def gate_and_server_end():
    profile = load_profile("lc30a")
    client = connect(profile, virtual=True)
    assert client.estop_reset().ok
    ours, theirs = mp.Pipe()
    notices = []
    gate = RemoteGate(client, ours, profile, verify_for_remote(profile, (0.0, 0.0, 0.0)), notices.append)
    yield gate, theirs, client, notices
    client.close()


def _ask(gate, server_end, kind, arg=""):
    server_end.send(("request", 7, kind, arg, "op"))
    assert gate.poll() == 1
    msg = server_end.recv()
    while msg[0] != "reply":
        msg = server_end.recv()
    return msg[2], msg[3]


def test_every_request_is_refused_until_armed(gate_and_server_end):
    gate, server_end, client, notices = gate_and_server_end
    for kind in ("start", "hold", "resume", "reset", "load"):
        assert _ask(gate, server_end, kind) == (False, NOT_ARMED)
    assert [n.ok for n in notices] == [False] * 5 and notices[0].user == "op"
    gate.arm(True)
    assert server_end.recv() == ("armed", True)


def test_estop_is_never_released_remotely(gate_and_server_end):
    gate, server_end, client, _ = gate_and_server_end
    client.estop()
    gate.arm(True)
    ok, text = _ask(gate, server_end, "reset")
    assert not ok and "E-stop" in text
    assert client.status().state.value == "ESTOP"


def test_load_comes_from_the_store_verified(gate_and_server_end):
    gate, server_end, client, _ = gate_and_server_end
    store = program_store(gate.profile)
    store.mkdir(parents=True)
    (store / "good.nc").write_text("G0 X1 Y1 Z-1\nG1 X2 F10\nM2\n")
    (store / "bad.nc").write_text("G1 X1 F10\nG2 X2 Y2 I0 J0 F10\nM2\n")
    gate.arm(True)
    assert _ask(gate, server_end, "load", "../etc/passwd")[0] is False
    assert "not in the program store" in _ask(gate, server_end, "load", "missing.nc")[1]
    ok, text = _ask(gate, server_end, "load", "bad.nc")
    assert not ok and "does not verify: line 2" in text
    assert client.status().program_name == ""
    ok, text = _ask(gate, server_end, "load", "good.nc")
    assert ok, text
    assert "good.nc" in client.status().program_name and gate.last_sender == "op"

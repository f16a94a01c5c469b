"""F12 arms remote operation (the OPC UA gate); remote requests and who sent them show in the log."""

from __future__ import annotations

import multiprocessing as mp

from ui_helpers import advance, log_text, make_app

from console.engine import connect
from console.shopfloor.remote import NOT_ARMED, RemoteGate


def _gate(client, profile):
    ours, theirs = mp.Pipe()
    return RemoteGate(client, ours, profile, lambda path, wo: ([], "unused")), theirs


async def _reply(pilot, server_end, timeout_polls: int = 100):
    for _ in range(timeout_polls):
        if server_end.poll(0.02):
            msg = server_end.recv()
            if msg[0] == "reply":
                return msg
        await pilot.pause()
    raise AssertionError("the console never answered")


async def test_f12_arms_and_disarms_and_requests_show_who_asked(lc30a):
    client = connect(lc30a, "sim", virtual=True)
    gate, server_end = _gate(client, lc30a)
    app = make_app(client, lc30a, remote=gate)
    try:
        async with app.run_test(size=(100, 30)) as pilot:
            await advance(pilot, app, client)
            server_end.send(("request", 1, "hold", "", "alice"))
            assert (await _reply(pilot, server_end))[2:] == (False, NOT_ARMED)
            await pilot.pause(0.1)
            assert "remote hold by alice" in log_text(app)
            await pilot.press("f12")
            assert gate.armed and server_end.recv() == ("armed", True)
            assert "remote operation ARMED" in log_text(app)
            await pilot.press("f12")
            assert not gate.armed and "disarmed" in log_text(app)
    finally:
        client.close()


async def test_f12_without_a_server_says_how_to_get_one(lc30a):
    client = connect(lc30a, "sim", virtual=True)
    app = make_app(client, lc30a)
    try:
        async with app.run_test(size=(100, 30)) as pilot:
            await pilot.press("f12")
            assert "--opcua HOST:PORT" in log_text(app)
    finally:
        client.close()

"""The process client waits for a command's ack as long as the engine may take to give it."""

import multiprocessing as mp
import threading
import time

import pytest

from console.engine.api import LATER_LIMIT_S
from console.engine.ipc import EngineShm
from console.engine.process_client import ACK_TIMEOUT_S, ProcessClient


@pytest.fixture
def wired(profile):
    """A ProcessClient on a pipe whose other end we answer by hand (no engine process)."""
    client = ProcessClient(profile)
    ours, theirs = mp.Pipe()
    client._conn, client.shm = theirs, EngineShm.create(profile.sample_hz)
    yield client, ours
    client.shm.close()
    ours.close()
    theirs.close()


def _answer_after(conn, delay_s, ok=True, reason=""):
    def run():
        seq, _name, _args = conn.recv()
        time.sleep(delay_s)
        conn.send((seq, ok, reason))
    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    return thread


def test_a_reset_acked_after_the_plain_timeout_is_still_its_answer(wired):
    """A serial card's reset may reconnect for ~2.25 s; the engine acks it when the card has answered."""
    client, conn = wired
    _answer_after(conn, ACK_TIMEOUT_S + 0.5)
    ack = client.command("reset")
    assert ack.ok, ack.reason


def test_an_ordinary_command_still_times_out(wired):
    client, conn = wired
    late = _answer_after(conn, ACK_TIMEOUT_S + 0.5)
    ack = client.command("machine_on")
    assert not ack.ok and ack.reason == "engine did not answer in time"
    late.join()


def test_the_client_waits_longer_than_the_engine_may_take():
    from console.engine.process_client import LATER_ACK_TIMEOUT_S
    assert LATER_ACK_TIMEOUT_S > LATER_LIMIT_S

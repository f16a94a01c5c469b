"""`mill-console card-emulator` as a subprocess: prints its path, serves the driver, watchdog, clean errors."""

from __future__ import annotations

import subprocess
import sys
import time

import pytest

from serial_helpers import stop_process

from console.cards.serial import SerialCard
from console.cards.serial import frames as fr


@pytest.fixture
def emulator_process():
    """Start `mill-console card-emulator ARGS`; return (process, first stdout line); terminate afterwards."""
    procs = []

    def start(*args):
        proc = subprocess.Popen([sys.executable, "-m", "console", "card-emulator", *args],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        procs.append(proc)
        line = proc.stdout.readline().strip()
        return proc, line

    yield start
    for proc in procs:
        stop_process(proc)


def run_periods(card, n, dac=(20, -20, 5)):
    for _ in range(n):
        card.read()
        card.write(list(dac), True)
    return card.read()


def test_pty_emulator_prints_its_path_and_serves(emulator_process, profile):
    proc, path = emulator_process("--pty")
    assert path.startswith("/dev/pts/")
    card = SerialCard(path, profile, reply_timeout_s=2.0, watchdog_s=2.0)
    card.open()
    try:
        start = card.read().counters
        reading = run_periods(card, 50)
        assert reading.status.ok and reading.counters != start
        assert card.stats()["good"] == 50
        assert card.card_stats()["rx_good"] == 50
    finally:
        card.close()
    proc.terminate()
    assert proc.wait(timeout=5) == 0
    assert "stopped" in proc.stderr.read()


def test_tcp_emulator_serves_a_socket_url(emulator_process, profile):
    _, url = emulator_process("--tcp", "0")
    assert url.startswith("socket://127.0.0.1:")
    card = SerialCard(url, profile, reply_timeout_s=2.0, watchdog_s=2.0)
    card.open()
    try:
        assert run_periods(card, 30).status.ok
    finally:
        card.close()


def test_stopping_the_host_trips_the_emulators_watchdog(emulator_process, profile):
    _, path = emulator_process("--pty")
    card = SerialCard(path, profile, reply_timeout_s=2.0, watchdog_s=0.05)
    card.open()
    try:
        run_periods(card, 20, dac=(60, 60, 60))
        assert card.latest.dac_applied == [60, 60, 60] and card.latest.fault == fr.FAULT_NONE
        # the host stops sending; the emulator reports its state in the frames it now sends on its own clock
        end = time.monotonic() + 5
        while card.latest.fault != fr.FAULT_WATCHDOG and time.monotonic() < end:
            card._pump(time.monotonic() + 0.01)
        assert card.latest.fault == fr.FAULT_WATCHDOG
        assert card.latest.dac_applied == [0, 0, 0] and not card.latest.enable_applied
        # stays faulted when the host comes back, until reset
        reading = run_periods(card, 3, dac=(60, 60, 60))
        assert not reading.status.ok and card.latest.dac_applied == [0, 0, 0]
        assert card.clear_faults()
        assert run_periods(card, 2, dac=(60, 60, 60)).status.ok and card.latest.dac_applied == [60, 60, 60]
    finally:
        card.close()


@pytest.mark.parametrize("args, message", [
    (["--pty", "--drop-rate", "1.5"], "--drop-rate must be within 0..1"),
    (["--tcp", "70000"], "--tcp port must be within"),
    (["--pty", "--profile", "no-such-profile"], "no-such-profile"),
])
def test_bad_arguments_are_usage_errors_without_traceback(args, message):
    proc = subprocess.run([sys.executable, "-m", "console", "card-emulator", *args],
                          capture_output=True, text=True, timeout=30)
    assert proc.returncode == 2
    assert message in proc.stderr and "Traceback" not in proc.stderr

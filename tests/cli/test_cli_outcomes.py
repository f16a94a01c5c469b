"""How commands end: exit codes as the README says, one JSON object on every outcome, no traceback, bounded inputs."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from console.profile import PROFILE_DIR

DATA = os.path.join(os.path.dirname(__file__), "..", "data")
LOGO = os.path.join(DATA, "fig3_10_logo.nc")
TIMEOUT_S = 60


def _cli(*args, stdout=subprocess.PIPE, timeout=TIMEOUT_S):
    return subprocess.run([sys.executable, "-m", "console", *args], stdout=stdout, stderr=subprocess.PIPE,
                          text=True, timeout=timeout)


def _one_object(text: str) -> dict:
    obj = json.loads(text)            # raises on none, two, or a partial object
    assert isinstance(obj, dict)
    return obj


def test_profile_check_of_a_device_is_refused_before_reading():
    proc = _cli("profile", "check", "/dev/zero")          # used to grow to 23.6 GB
    assert proc.returncode == 2, proc.stderr
    assert "character device, not a regular file" in proc.stderr and "Traceback" not in proc.stderr


def test_verify_of_a_fifo_is_refused_not_a_hang(tmp_path):
    fifo = tmp_path / "prog.nc"
    os.mkfifo(fifo)
    proc = _cli("verify", str(fifo), "--json", timeout=30)  # used to block forever
    assert proc.returncode == 2
    assert "FIFO" in _one_object(proc.stdout)["error"]


def test_verify_of_a_1_gib_sparse_file_is_refused_by_size(tmp_path):
    sparse = tmp_path / "huge.nc"
    with open(sparse, "wb") as f:
        f.truncate(1 << 30)
    proc = _cli("verify", str(sparse), "--json")
    obj = _one_object(proc.stdout)
    assert proc.returncode == 2 and obj["ok"] is False
    assert "1024.0 MB, above the 256.0 MB limit (gcode.max_program_mb" in obj["error"]
    assert "E098" not in proc.stdout + proc.stderr


def test_profile_io_errors_exit_2_like_program_io_errors(tmp_path):
    for target in (str(tmp_path), str(tmp_path / "missing.toml")):
        proc = _cli("profile", "check", target, "--json")
        assert proc.returncode == 2, (target, proc.stderr)
        assert _one_object(proc.stdout)["exit_code"] == 2


def test_a_bad_profile_is_still_refused_input_exit_1(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text((PROFILE_DIR / "lc30a.toml").read_text().replace("bits = 8 ", "bits = 99 ", 1))
    proc = _cli("profile", "check", str(bad), "--json")
    assert proc.returncode == 1 and "dac.bits" in _one_object(proc.stdout)["error"]


def test_json_to_a_full_disk_is_a_message_not_a_traceback():
    with open("/dev/full", "w") as full:
        proc = _cli("verify", LOGO, "--json", stdout=full)
    assert proc.returncode == 2
    assert "No space left on device" in proc.stderr
    assert "Traceback" not in proc.stderr and "Exception ignored" not in proc.stderr


def test_json_into_a_closed_pipe_is_quiet():
    proc = subprocess.Popen([sys.executable, "-m", "console", "verify", LOGO, "--json"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    proc.stdout.close()                                    # the reader is gone before the first byte
    _, err = proc.communicate(timeout=TIMEOUT_S)
    assert proc.returncode == 2
    assert b"Traceback" not in err and b"Exception ignored" not in err


@pytest.mark.parametrize("args, words", [
    (("verify", LOGO, "--work-offset", "1e308,0,0", "--json"), "within -1e+06..1e+06"),
    (("verify", LOGO, "--work-offset", "nan,0,0", "--json"), "finite"),
    (("calibrate", "pitch", "--spacing", "nan", "--json"), "expected a finite number"),
    (("verify", "--json"), "required"),
])
def test_usage_errors_say_what_is_wrong_and_print_one_object(args, words):
    proc = _cli(*args)
    assert proc.returncode == 2
    obj = _one_object(proc.stdout)
    assert obj["ok"] is False and words in obj["error"], obj


def test_run_virtual_on_a_serial_card_is_refused():
    proc = _cli("run", LOGO, "--work-offset", "0,0,-1", "--virtual", "--card", "serial:/dev/ttyS0", "--json")
    assert proc.returncode == 2
    assert "virtual clock" in _one_object(proc.stdout)["error"]


def _long_program(tmp_path):
    path = tmp_path / "dwell.nc"
    path.write_text("G90 G0 X0.5 Y0.5\nG4 P600\nM2\n")
    return str(path)


def _segments(owner: int):
    """This run's shared memory (other tests may be starting engines at the same time)."""
    from console.engine.ipc import owner_of
    return {n for n in os.listdir("/dev/shm") if owner_of(n) == owner}


@pytest.mark.parametrize("sig, words", [
    (signal.SIGINT, "interrupted"),
    (signal.SIGTERM, "terminated")])
def test_a_signal_ends_run_cleanly_with_one_object_and_no_segment_left(tmp_path, sig, words):
    # A suite started in the background of a script inherits SIGINT ignored (POSIX), and a command
    # rightly keeps it so: give the run what a terminal gives it.
    proc = subprocess.Popen([sys.executable, "-m", "console", "run", _long_program(tmp_path), "--json"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + TIMEOUT_S
    while time.monotonic() < deadline and not _segments(proc.pid):
        time.sleep(0.05)                                   # the engine is up once its memory exists
    assert _segments(proc.pid), "the engine never started"
    time.sleep(1.0)
    proc.send_signal(sig)
    try:
        out, err = proc.communicate(timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        proc.send_signal(signal.SIGUSR1)                   # the CLI prints every thread's stack
        time.sleep(1.0)
        proc.kill()
        out, err = proc.communicate()
        pytest.fail(f"run did not end within {TIMEOUT_S} s of {sig.name}; its stacks:\n{err}")
    assert proc.returncode == 2, err
    assert words in _one_object(out)["error"]
    assert "Traceback" not in err
    assert not _segments(proc.pid), "shared memory left behind"

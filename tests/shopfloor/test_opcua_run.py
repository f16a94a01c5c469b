"""`run --virtual --opcua` on the seed's logo: a subscriber sees it run; only a trusted, listed user starts it."""

import asyncio
import json
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from console.profile.loader import PROFILE_DIR
from console.shopfloor.passwords import hash_password

ROOT = Path(__file__).resolve().parents[2]
LOGO = ROOT / "tests" / "data" / "fig3_10_logo.nc"
CONNECT_TIMEOUT_S = 180.0     # a spawned server imports asyncua and makes its RSA key: slow on a busy machine
RUN_TIMEOUT_S = 300.0


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


async def _client_cert(tmp: Path, name: str):
    from asyncua.crypto.cert_gen import setup_self_signed_certificate
    from cryptography.x509.oid import ExtendedKeyUsageOID
    key, cert = tmp / f"{name}_key.pem", tmp / f"{name}_cert.der"
    await setup_self_signed_certificate(key, cert, f"urn:test:{name}", "localhost",
                                        [ExtendedKeyUsageOID.CLIENT_AUTH], {"commonName": name})
    return key, cert


async def _connect(url: str, deadline: float, proc):
    from asyncua import Client
    while True:
        client = Client(url)
        try:
            await client.connect()
            return client
        except (OSError, asyncio.TimeoutError, ConnectionError):
            if proc.poll() is not None:
                raise AssertionError(f"run exited early: {proc.stderr.read()}")
            if time.monotonic() > deadline:
                raise
            await asyncio.sleep(0.5)


async def _signed(url, key, cert, user, password):
    from asyncua import Client
    client = Client(url)
    await client.set_security_string(f"Basic256Sha256,SignAndEncrypt,{cert},{key}")
    client.set_user(user)
    client.set_password(password)
    await client.connect()
    return client


class Recorder:
    def __init__(self):
        self.seen = []

    def datachange_notification(self, node, value, data):
        self.seen.append((self.names[node.nodeid], value))


@pytest.mark.realtime
def test_subscriber_sees_the_logo_run_started_by_a_listed_user(tmp_path):
    profile = tmp_path / "shop.toml"
    hashed = hash_password("chips", iterations=1000)
    profile.write_text((PROFILE_DIR / "lc30a.toml").read_text()
                       + f'\n[opcua]\nusers = [{{name = "operator", password_pbkdf2 = "{hashed}"}}]\n')
    port = _free_port()
    url = f"opc.tcp://127.0.0.1:{port}/mill-console/"
    proc = subprocess.Popen([sys.executable, "-m", "console", "run", str(LOGO), "--profile", str(profile),
                             "--dialect", "rs274d", "--work-offset", "0,0,-1", "--virtual",
                             "--opcua", f"127.0.0.1:{port}", "--remote-start", "--json"],
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=dict(os.environ))
    try:
        from console.profile.loader import load_profile
        seen, refusals = asyncio.run(_session(url, tmp_path, proc, load_profile(profile).name))
        out, err = proc.communicate(timeout=RUN_TIMEOUT_S)
    finally:
        proc.kill()
    assert proc.returncode == 0, err
    result = json.loads(out)
    assert result["ok"], result
    # an anonymous call, a wrong password, an untrusted certificate, a password in the clear: all refused
    assert refusals == {"anonymous": "BadUserAccessDenied", "password": "refused", "certificate": "refused",
                        "plain": "refused"}
    states = [v for n, v in seen if n == "TaskState"]
    lines = [v for n, v in seen if n == "Line"]
    xs = [v for n, v in seen if n == "X"]
    assert "AUTO" in states and states[-1] == "IDLE" and states.index("AUTO") < len(states) - 1
    climb = lines[:lines.index(max(lines)) + 1]
    assert max(lines) > 10 and climb == sorted(climb)       # the line only moves forward while it runs
    assert len(set(round(x, 4) for x in xs)) > 5
    left = [v for n, v in seen if n == "Left" and v >= 0]
    assert left and left[0] > 10.0 and min(left) < left[0] / 2     # the estimate runs down as it cuts
    assert "remote start by operator: ok" in err


async def _session(url, tmp, proc, machine_name):
    from asyncua import ua
    deadline = time.monotonic() + CONNECT_TIMEOUT_S
    reader = await _connect(url, deadline, proc)
    idx = await reader.get_namespace_index("urn:mill-console:machine")
    machine = [f"{idx}:Machines", f"{idx}:{machine_name}"]
    nodes = {
        "TaskState": await reader.nodes.objects.get_child(machine + [f"{idx}:Monitoring", f"{idx}:MachineTool",
                                                                     f"{idx}:TaskState"]),
        "Line": await reader.nodes.objects.get_child(machine + [f"{idx}:Production", f"{idx}:ActiveProgram",
                                                                f"{idx}:Line"]),
        "X": await reader.nodes.objects.get_child(machine + [f"{idx}:Monitoring", f"{idx}:Axes", f"{idx}:X",
                                                             f"{idx}:MachinePosition"]),
        "Left": await reader.nodes.objects.get_child(machine + [f"{idx}:Production", f"{idx}:ActiveProgram",
                                                                f"{idx}:EstimatedTimeLeftS"]),
    }
    armed = await reader.nodes.objects.get_child(machine + [f"{idx}:Monitoring", f"{idx}:MachineTool",
                                                            f"{idx}:RemoteArmed"])
    control = await reader.nodes.objects.get_child(machine + [f"{idx}:Control"])
    rec = Recorder()
    rec.names = {n.nodeid: name for name, n in nodes.items()}
    sub = await reader.create_subscription(50, rec)
    await sub.subscribe_data_change(list(nodes.values()))
    refusals = {}
    try:
        await control.call_method(f"{idx}:Start")
    except ua.UaStatusCodeError as exc:
        refusals["anonymous"] = type(exc).__name__
    key, cert = await _client_cert(tmp, "trusted")
    bad_key, bad_cert = await _client_cert(tmp, "stranger")
    from console.shopfloor.access import fingerprint, trusted_dir
    trusted_dir().mkdir(parents=True, exist_ok=True)
    (trusted_dir() / f"{fingerprint(cert.read_bytes())[:16]}.der").write_bytes(cert.read_bytes())
    for what, args in (("password", (key, cert, "operator", "wrong")), ("certificate", (bad_key, bad_cert, "operator", "chips"))):
        try:
            c = await _signed(url, *args)
            await c.disconnect()
            refusals[what] = "accepted"
        except Exception:
            refusals[what] = "refused"
    from asyncua import Client
    plain = Client(url)                    # the right password, but no security: no right to call
    plain.set_user("operator")
    plain.set_password("chips")
    try:
        await plain.connect()
        plain_control = await plain.nodes.objects.get_child(machine + [f"{idx}:Control"])
        await plain_control.call_method(f"{idx}:Start")
        refusals["plain"] = "accepted"
    except Exception:
        refusals["plain"] = "refused"
    finally:
        try:
            await plain.disconnect()
        except Exception:
            pass
    writer = await _signed(url, key, cert, "operator", "chips")
    while not await armed.read_value():              # the run arms remote operation once homed and loaded
        assert time.monotonic() < deadline, "remote operation never armed"
        await asyncio.sleep(0.2)
    writer_control = await writer.nodes.objects.get_child(machine + [f"{idx}:Control"])
    ok, text = await writer_control.call_method(f"{idx}:Start")
    assert ok, text
    while proc.poll() is None and (not rec.seen or rec.seen[-1] != ("TaskState", "IDLE")
                                   or "AUTO" not in [v for _, v in rec.seen]):
        await asyncio.sleep(0.1)
    await writer.disconnect()
    try:
        await reader.disconnect()
    except Exception:
        pass                                         # the server may be gone with the run
    return rec.seen, refusals

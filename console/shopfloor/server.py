"""The OPC UA server process: status memory -> address space at the profile's rate; methods -> the console."""

from __future__ import annotations

import asyncio
import itertools
import logging

from console.shopfloor.access import (APPLICATION_URI, MachineRules, MachineUsers, make_certificate_validator, server_certificate,
                                      trusted_dir)
from console.shopfloor.address_space import NAMESPACE_URI, build, status_values, update
from console.shopfloor.time_left import TimeLeft

log = logging.getLogger("mill-console.opcua")
REPLY_TIMEOUT_S = 10.0
PUMP_S = 0.02
FINAL_PUBLISH_S = 0.5
METHODS = (("LoadProgram", "load", True), ("Start", "start", False), ("Hold", "hold", False),
           ("Resume", "resume", False), ("ResetFault", "reset", False))


class ConsoleLink:
    """The pipe to the console that owns the engine: requests out, replies and the armed flag in."""

    def __init__(self, conn):
        self.conn = conn
        self.armed = False
        self._ids = itertools.count(1)
        self._waiting: dict[int, asyncio.Future] = {}
        self.stopping = asyncio.Event()      # the console is closing: publish the last status, then go
        self.time_left = TimeLeft()

    async def pump(self) -> None:
        while True:
            while self.conn is not None and self.conn.poll(0):
                try:
                    self._handle(self.conn.recv())
                except (EOFError, OSError):
                    self.conn = None                 # the console is gone: writes are refused from now on
                    self.armed = False
            await asyncio.sleep(PUMP_S)

    def _handle(self, msg) -> None:
        if msg[0] == "armed":
            self.armed = bool(msg[1])
        elif msg[0] == "estimate":
            self.time_left.announce(str(msg[1]), msg[2])
        elif msg[0] == "stop":
            self.stopping.set()
        elif msg[0] == "reply" and msg[1] in self._waiting:
            self._waiting.pop(msg[1]).set_result((bool(msg[2]), str(msg[3])))

    async def request(self, kind: str, arg: str, user: str) -> tuple[bool, str]:
        if self.conn is None:
            return False, "refused: no console is attached to this server"
        req = next(self._ids)
        fut = asyncio.get_running_loop().create_future()
        self._waiting[req] = fut
        self.conn.send(("request", req, kind, arg, user))
        try:
            return await asyncio.wait_for(fut, REPLY_TIMEOUT_S)
        except asyncio.TimeoutError:
            self._waiting.pop(req, None)
            return False, "refused: the console did not answer"


async def serve(profile, host: str, port: int, source, conn=None, stop: asyncio.Event | None = None) -> None:
    """Run until `stop` is set (or forever). `source.snapshot()` gives the engine's Status."""
    from asyncua import Server, ua
    settings = profile.opcua
    rules = MachineRules()
    server = Server(user_manager=MachineUsers(settings.users))
    await server.init()
    server.set_endpoint(f"opc.tcp://{host}:{port}/mill-console/")
    server.set_server_name(f"mill-console {profile.name}")
    await server.set_application_uri(APPLICATION_URI)
    key, cert = await server_certificate(host)
    await server.load_certificate(str(cert))
    await server.load_private_key(str(key))
    server.set_security_policy([ua.SecurityPolicyType.NoSecurity,
                                ua.SecurityPolicyType.Basic256Sha256_SignAndEncrypt], permission_ruleset=rules)
    server.set_identity_tokens([ua.AnonymousIdentityToken, ua.UserNameIdentityToken])
    server.set_certificate_validator(make_certificate_validator(trusted_dir()))
    idx = await server.register_namespace(NAMESPACE_URI)
    nodes = await build(server, idx, profile)
    link = ConsoleLink(conn)
    await _add_methods(nodes.control, idx, link, rules)
    last_fault = ["", 0.0]
    period_s = 1.0 / settings.update_hz
    async with server:
        if conn is not None:
            conn.send(("ready", f"opc.tcp://{host}:{port}/mill-console/"))
        pump = asyncio.create_task(link.pump())
        try:
            while not (stop is not None and stop.is_set()) and not link.stopping.is_set():
                await _refresh(nodes, source, link, last_fault)
                await asyncio.sleep(period_s)
            if link.stopping.is_set():
                await _refresh(nodes, source, link, last_fault)
                await asyncio.sleep(FINAL_PUBLISH_S)     # let subscriptions deliver the last change
                link.conn.send(("stopped",))
        finally:
            pump.cancel()


async def _refresh(nodes, source, link, last_fault: list) -> None:
    st = source.snapshot()
    if st is not None:
        if st.fault and st.fault != last_fault[0]:
            last_fault[:] = [st.fault, st.time_s]
        await update(nodes, status_values(st, link.armed, tuple(last_fault), link.time_left.update(st)))


async def _add_methods(control, idx, link: ConsoleLink, rules: MachineRules) -> None:
    from asyncua import ua
    for name, kind, takes_arg in METHODS:
        async def handler(parent, *args, _kind=kind):
            arg = str(args[0].Value) if args else ""
            ok, text = await link.request(_kind, arg, rules.last_caller)
            log.info("%s(%s) by %s: %s", _kind, arg, rules.last_caller or "?", text)
            return [ua.Variant(ok, ua.VariantType.Boolean), ua.Variant(text, ua.VariantType.String)]
        inputs = [ua.VariantType.String] if takes_arg else []
        await control.add_method(idx, name, handler, inputs, [ua.VariantType.Boolean, ua.VariantType.String])

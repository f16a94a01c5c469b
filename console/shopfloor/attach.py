"""Attach an OPC UA server to a console's engine client: its status memory, its remote gate."""

from __future__ import annotations

import sys

from console.shopfloor.process import ServerProcess
from console.shopfloor.remote import RemoteGate


def status_memory_name(client) -> str:
    """The process engine already publishes into shared memory; the virtual one exports on request."""
    shm = getattr(client, "shm", None)
    if shm is not None:
        return shm.name
    return client.export_status()


def verify_for_remote(profile, start):
    """The verify a remote load goes through: the same decoder and checks as a local load."""

    def verify(path, work_offset=None):
        from console.gcode.verify import verify_program
        try:
            report = verify_program(str(path), profile, None, start=start,
                                    work_offsets=None if work_offset is None else [tuple(work_offset)])
        except OSError as exc:
            return [], f"cannot read: {exc.strerror or exc}"
        if not report.ok:
            first = report.program.errors[0]
            return [], f"line {first.line}: {first.code} {first.message}"
        if not report.within_soft_limits:
            return [], "leaves the soft limits"
        if len(report.program.blocks) == 0:
            return [], "no blocks"
        return report.program.blocks, "", report.estimated_time_s

    return verify


def attach_server(client, profile, host: str, port: int, start, notify=None) -> tuple[ServerProcess, RemoteGate]:
    server = ServerProcess(profile, host, port, status_memory_name(client))
    endpoint = server.start()
    print(f"mill-console: OPC UA server on {endpoint} (anonymous read-only; remote operation "
          f"needs a signed session and the console's consent)", file=sys.stderr)
    gate = RemoteGate(client, server.conn, profile, verify_for_remote(profile, start), notify)
    return server, gate

"""The profile's optional [opcua] table: where the shop-floor server listens, how often it updates, who may write."""

from __future__ import annotations

import ipaddress
from dataclasses import dataclass, field

from console.profile.reader import Section

DEFAULT_LISTEN = "127.0.0.1:4840"     # loopback unless the profile names an address
MIN_UPDATE_HZ = 10.0


@dataclass(frozen=True)
class OpcUaUser:
    name: str
    password_pbkdf2: str       # "pbkdf2_sha256$<iterations>$<salt hex>$<hash hex>" (mill-console opcua hash-password)


@dataclass(frozen=True)
class OpcUaSettings:
    host: str = "127.0.0.1"
    port: int = 4840
    update_hz: float = MIN_UPDATE_HZ
    program_store: str = ""     # a directory several machines share; "" = <config dir>/programs
    users: tuple[OpcUaUser, ...] = field(default_factory=tuple)

    @property
    def is_loopback(self) -> bool:
        return host_is_loopback(self.host)


def host_is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def parse_listen(text: str) -> tuple[str, int]:
    """'HOST:PORT' -> (host, port); ValueError with the reason."""
    host, sep, port_text = text.rpartition(":")
    if not sep or not host:
        raise ValueError(f"{text!r}: expected HOST:PORT (e.g. {DEFAULT_LISTEN})")
    host = host.strip("[]")
    try:
        port = int(port_text)
    except ValueError:
        raise ValueError(f"{text!r}: the port {port_text!r} is not a number") from None
    if not 1 <= port <= 65535:
        raise ValueError(f"{text!r}: the port must be 1..65535")
    return host, port


def read_opcua(sec: Section | None) -> OpcUaSettings:
    if sec is None:
        return OpcUaSettings()
    listen = sec.get_str("listen", DEFAULT_LISTEN)
    try:
        host, port = parse_listen(listen)
    except ValueError as exc:
        sec.problem("listen", str(exc))
        host, port = parse_listen(DEFAULT_LISTEN)
    return OpcUaSettings(
        host=host, port=port,
        update_hz=sec.get_float("update_hz", MIN_UPDATE_HZ, minval=MIN_UPDATE_HZ, maxval=100),
        program_store=sec.get_str("program_store", ""),
        users=_users(sec),
    )


def _users(sec: Section) -> tuple[OpcUaUser, ...]:
    rows = sec.get_list("users", [])
    users = []
    for i, row in enumerate(rows):
        if not isinstance(row, dict) or set(row) != {"name", "password_pbkdf2"}:
            sec.problem(f"users[{i}]", "expected {name = \"...\", password_pbkdf2 = \"...\"} "
                        "(make the hash with `mill-console opcua hash-password`)")
            continue
        name, hashed = row["name"], row["password_pbkdf2"]
        if not (isinstance(name, str) and name and isinstance(hashed, str) and hashed.count("$") == 3
                and hashed.startswith("pbkdf2_sha256$")):
            sec.problem(f"users[{i}]", "name must be a non-empty string and password_pbkdf2 a "
                        "pbkdf2_sha256$iterations$salt$hash string")
            continue
        users.append(OpcUaUser(name, hashed))
    return tuple(users)

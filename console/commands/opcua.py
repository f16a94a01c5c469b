"""`mill-console opcua serve|hash-password|trust`: the shop-floor OPC UA server and its credentials."""

from __future__ import annotations

import getpass
import shutil
import sys

from console.commands.common import EXIT_OK, EXIT_USAGE, CliError, add_profile_option, guarded, profile_or_exit


def add_arguments(parser) -> None:
    sub = parser.add_subparsers(dest="opcua_command", metavar="ACTION", required=True)
    serve = sub.add_parser("serve", help="serve a running console's status read-only (the console's own "
                           "--opcua option serves with remote operation)")
    add_profile_option(serve)
    serve.add_argument("--listen", default=None, metavar="HOST:PORT", help="default: the profile's [opcua] listen")
    serve.add_argument("--shm", required=True, metavar="NAME", help="the engine's status memory name")
    watch = sub.add_parser("watch", help="subscribe to a machine's server anonymously and print what changes")
    watch.add_argument("url", metavar="opc.tcp://HOST:PORT/mill-console/")
    watch.add_argument("--seconds", type=float, default=10.0, help="how long to watch (default 10)")
    sub.add_parser("hash-password", help="read a password on stdin, print the profile's password_pbkdf2 value")
    trust = sub.add_parser("trust", help="trust a client certificate (DER) for signed sessions")
    trust.add_argument("cert", metavar="CERT.der")


@guarded
def run(args) -> int:
    if args.opcua_command == "hash-password":
        return _hash_password()
    if args.opcua_command == "trust":
        return _trust(args.cert)
    if args.opcua_command == "watch":
        return _watch(args.url, args.seconds)
    return _serve(args)


def _hash_password() -> int:
    from console.shopfloor.passwords import hash_password
    password = getpass.getpass("password: ") if sys.stdin.isatty() else sys.stdin.readline().rstrip("\n")
    if not password:
        raise CliError("an empty password is not allowed", EXIT_USAGE)
    print(hash_password(password))
    return EXIT_OK


def _trust(cert_path: str) -> int:
    from pathlib import Path

    from console.shopfloor.access import fingerprint, trusted_dir
    src = Path(cert_path)
    try:
        der = src.read_bytes()
    except OSError as exc:
        raise CliError(f"cannot read {cert_path}: {exc.strerror or exc}", EXIT_USAGE) from None
    if not der.startswith(b"\x30"):
        raise CliError(f"{cert_path} is not a DER certificate", EXIT_USAGE)
    target = trusted_dir()
    target.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(src, target / f"{fingerprint(der)[:16]}.der")
    print(f"trusted {cert_path} (sha256 {fingerprint(der)[:16]}...) in {target}")
    return EXIT_OK


def _watch(url: str, seconds: float) -> int:
    import asyncio
    import logging

    from console.shopfloor.watch import watch
    logging.getLogger("asyncua").setLevel(logging.ERROR)
    if not (seconds > 0):
        raise CliError("--seconds must be above 0", EXIT_USAGE)
    try:
        n = asyncio.run(watch(url, seconds, lambda path, value: print(f"{path} = {value}", flush=True)))
    except (OSError, asyncio.TimeoutError) as exc:
        raise CliError(f"cannot connect to {url}: {exc}", EXIT_USAGE) from None
    except Exception as exc:                     # asyncua reports a refused session as its own errors
        raise CliError(f"{url}: {type(exc).__name__}: {exc}", EXIT_USAGE) from None
    print(f"{n} changes in {seconds:g} s", file=sys.stderr)
    return EXIT_OK


def _serve(args) -> int:
    import asyncio
    import logging

    from console.shopfloor.server import serve
    from console.shopfloor.status_source import ShmStatusSource
    profile = profile_or_exit(args.profile)
    host, port = listen_address(args.listen, profile)
    logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="mill-console opcua: %(message)s")
    try:
        source = ShmStatusSource(args.shm, profile.sample_hz)
    except FileNotFoundError:
        raise CliError(f"no status memory named {args.shm!r}: is the console running?", EXIT_USAGE) from None
    print(f"serving {profile.name} read-only on opc.tcp://{host}:{port}/mill-console/", file=sys.stderr)
    try:
        asyncio.run(serve(profile, host, port, source))
    except KeyboardInterrupt:
        pass
    except OSError as exc:
        raise CliError(f"cannot listen on {host}:{port}: {exc.strerror or exc}", EXIT_USAGE) from None
    finally:
        source.close()
    return EXIT_OK


def listen_address(text: str | None, profile) -> tuple[str, int]:
    """--listen/--opcua HOST:PORT, or the profile's; an address outside loopback must be in the profile."""
    from console.profile.opcua_section import host_is_loopback, parse_listen
    if text is None:
        return profile.opcua.host, profile.opcua.port
    try:
        host, port = parse_listen(text)
    except ValueError as exc:
        raise CliError(str(exc), EXIT_USAGE) from None
    if not host_is_loopback(host) and host != profile.opcua.host:
        raise CliError(f"{host} is not a loopback address: name it in the profile's [opcua] listen to serve "
                       f"the shop network", EXIT_USAGE)
    return host, port

"""Card side of the link for the emulator: a pseudo-terminal or a TCP port, non-blocking, never raising."""

from __future__ import annotations

import errno
import ipaddress
import os
import socket
import tty


class PtyLink:
    """A pty pair: the host opens `path` (the slave); the card reads and writes the master."""

    def __init__(self):
        self.master, self._slave = os.openpty()
        tty.setraw(self._slave)          # no echo, no CR/LF mapping: binary frames pass unchanged
        os.set_blocking(self.master, False)
        self.path = os.ttyname(self._slave)
        self.closed = False

    def fileno(self) -> int | None:
        return None if self.closed else self.master

    def recv(self) -> bytes:
        if self.closed:
            return b""
        try:
            return os.read(self.master, 4096)
        except BlockingIOError:
            return b""
        except OSError as exc:
            if exc.errno == errno.EIO:   # no slave open (we keep one, so rare): nothing to read
                return b""
            raise

    def send(self, data: bytes) -> bool:
        """Write a frame; False when the host does not drain the pty (a UART just loses the bytes)."""
        if self.closed or not data:
            return False
        try:
            return os.write(self.master, data) == len(data)
        except (BlockingIOError, OSError):
            return False

    def poll(self) -> None:
        """Nothing to do for a pty: the slave stays open, so the host may close and reopen it."""

    def close(self) -> None:
        """Unplug: the host's reads fail at once (EIO)."""
        if not self.closed:
            self.closed = True
            for fd in (self.master, self._slave):
                try:
                    os.close(fd)
                except OSError:
                    pass


class TcpLink:
    """Listens on 127.0.0.1:port (0 = any free port); serves one host connection at a time.

    For local testing only: the protocol has no authentication, so anyone who can
    connect could drive the (simulated) machine. Only a loopback address is accepted.
    """

    def __init__(self, port: int, host: str = "127.0.0.1"):
        if not ipaddress.ip_address(host).is_loopback:
            raise ValueError(f"the emulator listens on loopback only (for local testing; no authentication), "
                             f"not {host}")
        self._server = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self._server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self._server.bind((host, port))
        self._server.listen(1)
        self._server.setblocking(False)
        self.port = self._server.getsockname()[1]
        self.path = f"socket://{host}:{self.port}"
        self._conn: socket.socket | None = None
        self.closed = False

    def fileno(self) -> int | None:
        if self.closed:
            return None
        return self._conn.fileno() if self._conn is not None else self._server.fileno()

    def poll(self) -> None:
        """Accept a waiting host when none is connected."""
        if self._conn is None and not self.closed:
            try:
                conn, _ = self._server.accept()
            except (BlockingIOError, OSError):
                return
            conn.setblocking(False)
            conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            self._conn = conn

    def recv(self) -> bytes:
        self.poll()
        if self._conn is None:
            return b""
        try:
            data = self._conn.recv(4096)
        except BlockingIOError:
            return b""
        except OSError:
            data = b""
        if not data:                     # host went away: wait for the next one
            self._drop_conn()
        return data

    def send(self, data: bytes) -> bool:
        if self._conn is None or not data:
            return False
        try:
            return self._conn.send(data) == len(data)
        except BlockingIOError:
            return False
        except OSError:
            self._drop_conn()
            return False

    def _drop_conn(self) -> None:
        if self._conn is not None:
            try:
                self._conn.close()
            except OSError:
                pass
            self._conn = None

    def close(self) -> None:
        if not self.closed:
            self.closed = True
            self._drop_conn()
            self._server.close()

"""Host side of the link: a pyserial port (device path or URL) with deadline reads and bounded writes."""

from __future__ import annotations

import errno
import select
import socket
import time

import serial

from console.cards.serial.holders import holder_text

DEFAULT_BAUD = 921600
READ_CHUNK = 4096


class LinkLost(ConnectionError):
    """The port is gone (device unplugged, pty closed, socket reset)."""


class PortBusy(LinkLost):
    """Another process holds the device (its exclusive lock)."""


def _lock_refused(exc) -> bool:
    return "exclusively lock" in str(exc) or getattr(exc, "errno", None) in (errno.EAGAIN, errno.EWOULDBLOCK)


def _no_delay(serial_port) -> None:
    """socket:// sends each frame at once: with Nagle on, a frame written while the previous one is
    not yet acknowledged waits for that ack, which the receiver may delay up to 40 ms."""
    sock = getattr(serial_port, "_socket", None)
    if sock is not None:
        try:
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        except OSError:
            pass


def _close_socket(serial_port) -> bool:
    """socket://: close the socket without pyserial's close(), which then sleeps 0.3 s "in case of quick
    reconnects" (a reconnect inside the engine loop sent no frame for 322 ms, issue 20). True if done."""
    sock = getattr(serial_port, "_socket", None)
    if sock is None:
        return False
    try:
        sock.shutdown(socket.SHUT_RDWR)
    except OSError:
        pass                                # not connected any more: closing is all there is to do
    sock.close()
    serial_port._socket = None
    serial_port.is_open = False
    return True


class Port:
    """Wraps pyserial so that nothing but LinkLost ever escapes, and no call blocks past a deadline."""

    def __init__(self, path_or_url: str, *, baudrate: int = DEFAULT_BAUD, write_timeout_s: float = 0.05):
        self.path = path_or_url
        self.baudrate = baudrate
        self.write_timeout_s = write_timeout_s
        self.tx_timeouts = 0
        self._serial = None
        self._fd: int | None = None

    def open(self, name_holder: bool = True) -> None:
        """name_holder: a busy device's error names who holds it (reads /proc: ~20 ms, not in the loop)."""
        device = "://" not in self.path
        try:
            # serial_for_url takes plain device paths as well as socket://, loop://, rfc2217://.
            # A device is locked (flock, as pyserial's exclusive does): a second console on the
            # same card would send its own setpoints between ours.
            extra = {"exclusive": True} if device else {}
            self._serial = serial.serial_for_url(self.path, baudrate=self.baudrate, timeout=0,
                                                 write_timeout=self.write_timeout_s, **extra)
            self._serial.reset_input_buffer()          # stale frames from before we opened
        except (serial.SerialException, OSError, ValueError) as exc:
            if device and _lock_refused(exc):
                who = f" ({holder_text(self.path)})" if name_holder else ""
                raise PortBusy(f"cannot open {self.path}: port busy{who}") from None
            raise LinkLost(f"cannot open {self.path}: {exc}") from None
        _no_delay(self._serial)
        try:
            self._fd = self._serial.fileno()
        except (AttributeError, NotImplementedError, serial.SerialException, OSError):
            self._fd = None                             # loop:// has no descriptor: poll instead

    @property
    def is_open(self) -> bool:
        return self._serial is not None

    def close(self) -> None:
        if self._serial is not None:
            try:
                if not _close_socket(self._serial):
                    self._serial.close()
            except (serial.SerialException, OSError):
                pass
            self._serial = None

    def write(self, data: bytes) -> None:
        try:
            self._serial.write(data)
        except serial.SerialTimeoutException:
            self.tx_timeouts += 1                       # receiver not draining; it resyncs at a delimiter
        except (serial.SerialException, OSError, AttributeError, TypeError) as exc:
            raise LinkLost(f"write failed: {exc}") from None

    def read_until(self, deadline: float) -> bytes:
        """Bytes available now, else wait until some arrive or the monotonic deadline passes."""
        data = self._read_now()
        if data:
            return data
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            return b""
        if self._fd is not None:
            try:
                select.select([self._fd], [], [], remaining)
            except (OSError, ValueError) as exc:
                raise LinkLost(f"read failed: {exc}") from None
        else:
            time.sleep(min(remaining, 0.0002))
        return self._read_now()

    def _read_now(self) -> bytes:
        try:
            # Not read(in_waiting): socket:// reports 1 for "some"; with timeout=0 read() returns
            # what is there now, up to the size asked for.
            return self._serial.read(max(READ_CHUNK, self._serial.in_waiting))
        except (serial.SerialException, OSError, AttributeError, TypeError) as exc:
            raise LinkLost(f"read failed: {exc}") from None

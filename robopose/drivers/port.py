"""The port seam: one string picks the transport under dynamixel-sdk.

dynamixel-sdk's ``PortHandler`` opens ``serial.Serial`` itself; :class:`UrlPortHandler` opens
``serial.serial_for_url`` instead, so a device path (``/dev/ttyUSB0``, a pty), a pyserial URL
(``spy://``, ``loop://``) and ``sim://NAME`` all work. ``sim://`` resolves through pyserial's
handler packages: pyserial imports ``robopose.sim.protocol_sim`` only when such a URL is opened,
so nothing here depends on the simulator.

The handler is also the one place where dynamixel-sdk touches the port. Whatever the transport
raises there (pyserial's ``SerialException``, ``OSError``, ``termios.error`` from a flush on a
pty whose other end closed, ``ValueError`` or ``TypeError`` from a closed port object) becomes
:class:`~robopose.errors.PortLost`, which names the port and the OS's reason; from then on the
handler refuses every read, write and flush at once, without touching the port.

On Linux, an FTDI adapter holds replies for up to its latency timer (16 ms by default), which
caps a read loop near 60 Hz; :func:`tune_latency` lowers it where it can and otherwise says how.
"""

from __future__ import annotations

import contextlib
import os
import select
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar

import serial
from dynamixel_sdk import PortHandler

from robopose.errors import PortLost

T = TypeVar("T")

URL_HANDLER_PACKAGE = "robopose.sim"
DEFAULT_LATENCY_MS = 16.0  # the FTDI default, and the SDK's assumption
SYSFS_SERIAL = Path("/sys/bus/usb-serial/devices")
MAX_WAIT_MS = 1.0  # [ms] longest single wait for a reply byte
POLL_MARGIN_MS = 0.5  # [ms] polling continues this long past a reply's expected wire time


def os_reason(exc: BaseException) -> str:
    """The operating system's reason behind ``exc``: the text of the first errno found in it or
    in what it wraps (pyserial wraps the ``OSError``; ``termios.error`` carries
    ``(errno, text)``), else its own message and type."""
    seen: BaseException | None = exc
    for _ in range(8):  # a short chain: the transport's exception and what it wraps
        if seen is None:
            break
        errno = getattr(seen, "errno", None)
        if not isinstance(errno, int) and len(seen.args) >= 2 and isinstance(seen.args[0], int):
            errno = seen.args[0]
        if isinstance(errno, int) and errno > 0:
            return os.strerror(errno)
        seen = seen.__cause__ or seen.__context__
    text = str(exc)
    if isinstance(exc, serial.SerialException) and text:
        return text  # pyserial's own words, e.g. "... returned no data (device disconnected ...)"
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def enable_url_handlers() -> None:
    """Let ``serial_for_url`` resolve ``sim://`` (idempotent; imports nothing)."""
    packages = serial.protocol_handler_packages
    if URL_HANDLER_PACKAGE not in packages:
        packages.append(URL_HANDLER_PACKAGE)


class UrlPortHandler(PortHandler):
    """A ``PortHandler`` that opens its port name as a pyserial URL.

    ``latency_timer_ms`` [ms] replaces the SDK's global ``LATENCY_TIMER`` in the reply
    timeout (2 × latency + 2 ms + the packet's wire time), so a port whose latency timer was
    lowered, or a simulated one, does not wait 34 ms for a servo that will never answer.
    """

    is_open: bool  # the SDK's own flag (its PortHandler is untyped)

    def __init__(self, port_name: str, latency_timer_ms: float = DEFAULT_LATENCY_MS) -> None:
        super().__init__(port_name)
        self.latency_timer_ms = float(latency_timer_ms)
        self.lost: PortLost | None = None  # set once the transport failed; never cleared
        self._fd: int | None = None
        self._poll_ms = 0.0  # [ms] after the request: poll until then, then wait in select()

    def _refuse(self) -> PortLost:
        """A fresh :class:`PortLost` for a port already lost (no I/O is attempted)."""
        lost = self.lost
        assert lost is not None, "only a lost port is refused"
        return PortLost(self.port_name, lost.detail)

    def _lose(self, exc: Exception, doing: str) -> PortLost:
        if self.lost is None:
            self.lost = PortLost(self.port_name, f"{os_reason(exc)} (while {doing})")
        return self._refuse()

    def setupPort(self, cflag_baud):
        if self.is_open:
            self.closePort()
        enable_url_handlers()
        # timeout=0: the SDK polls read() without blocking.
        self.ser = serial.serial_for_url(self.port_name, baudrate=self.baudrate,
                                         bytesize=serial.EIGHTBITS, timeout=0)
        self.is_open = True
        self.ser.reset_input_buffer()
        self.tx_time_per_byte = (1000.0 / self.baudrate) * 10.0
        self._fd = _file_descriptor(self.ser)
        return True

    def readPort(self, length):
        if self.lost is not None:
            raise self._refuse()
        if length <= 0:  # the SDK asks for a negative count after a short LEN field
            return b""
        try:
            data = self.ser.read(length)
            if data or self._fd is None:
                return data
            # Poll (as the SDK does) while the reply could still be on the wire; once it is
            # overdue, wait for the port to turn readable instead, so the process at the other
            # end of a pty, or the USB driver, gets the CPU. Each wait is short and bounded by
            # the reply timeout, so the SDK's own timeout check still runs.
            since_ms = self.getTimeSinceStart()
            if since_ms < self._poll_ms:
                return data
            left_ms = self.packet_timeout - since_ms
            if left_ms > 0:
                with contextlib.suppress(OSError, ValueError):
                    select.select([self._fd], [], [], min(left_ms, MAX_WAIT_MS) / 1000.0)
            return self.ser.read(length)
        except Exception as exc:
            raise self._lose(exc, "reading") from exc

    def _guarded(self, doing: str, operation: Callable[[], T]) -> T:
        """``operation()`` on a port not yet lost; whatever it raises loses the port."""
        if self.lost is not None:
            raise self._refuse()
        try:
            return operation()
        except Exception as exc:
            raise self._lose(exc, doing) from exc

    def writePort(self, packet):
        return self._guarded("writing", lambda: self.ser.write(packet))

    def clearPort(self):
        self._guarded("flushing the input", lambda: self.ser.reset_input_buffer())

    def getBytesAvailable(self):
        return self._guarded("asking for the bytes waiting", lambda: self.ser.in_waiting)

    def closePort(self):
        """Close the port; never raises (a lost port's device may refuse even that)."""
        self.is_open = False
        ser = self.ser
        if ser is not None:
            with contextlib.suppress(Exception):
                ser.close()

    def setPacketTimeoutMillis(self, msec):
        super().setPacketTimeoutMillis(msec)
        self._poll_ms = 0.0

    def setPacketTimeout(self, packet_length):
        self.packet_start_time = self.getCurrentTime()
        wire_ms = self.tx_time_per_byte * packet_length
        self.packet_timeout = wire_ms + 2.0 * self.latency_timer_ms + 2.0
        self._poll_ms = wire_ms + POLL_MARGIN_MS


def _file_descriptor(ser) -> int | None:
    """The OS file descriptor behind a serial object, when it has one (devices and ptys do;
    in-process ports such as ``sim://`` and ``loop://`` do not)."""
    fileno = getattr(ser, "fileno", None)
    if fileno is None:
        return None
    try:
        fd = fileno()
    except (OSError, ValueError, AttributeError, NotImplementedError):
        return None
    return fd if isinstance(fd, int) and fd >= 0 else None


@dataclass(frozen=True)
class LatencyTuning:
    """What :func:`tune_latency` found: the timer now in force [ms] (``None`` if unknown) and a
    warning with the command to run when it could not be lowered."""

    latency_ms: float | None
    warning: str | None = None


def _sysfs_timer(port_name: str) -> Path | None:
    if not port_name.startswith("/dev/"):
        return None
    try:
        device = Path(os.path.realpath(port_name)).name
    except OSError:
        return None
    path = SYSFS_SERIAL / device / "latency_timer"
    return path if path.exists() else None


def tune_latency(ser, port_name: str, target_ms: int = 1) -> LatencyTuning:
    """Lower the USB-serial latency timer of ``port_name`` to ``target_ms`` where possible.

    Uses the Linux sysfs ``latency_timer`` of a usb-serial device and pyserial's low-latency
    mode; transports without either (ptys, simulated ports) are left alone.
    """
    if hasattr(ser, "set_low_latency_mode"):
        # A pty or other non-UART device refuses: then there is nothing to tune.
        with contextlib.suppress(OSError, ValueError, AttributeError):
            ser.set_low_latency_mode(True)
    path = _sysfs_timer(port_name)
    if path is None:
        return LatencyTuning(None)
    try:
        current = int(path.read_text().strip())
    except (OSError, ValueError):
        return LatencyTuning(None)
    if current <= target_ms:
        return LatencyTuning(float(current))
    try:
        path.write_text(f"{target_ms}\n")
        return LatencyTuning(float(int(path.read_text().strip())))
    except (OSError, ValueError):
        command = f"echo {target_ms} | sudo tee {path}"
        return LatencyTuning(
            float(current),
            f"the USB latency timer of {port_name} is {current} ms, which caps the loop near "
            f"{1000 / (2 * current + 2):.0f} Hz; lower it with: {command}",
        )

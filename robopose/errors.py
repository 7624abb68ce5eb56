"""The exception hierarchy of robopose.

Every error raised on purpose derives from :class:`RoboposeError`, so a caller (the CLI, the
editor) can catch one type and print its message. Errors carry the offending values as
attributes, not only in their text, so code can react to them without parsing strings.
"""

from __future__ import annotations

from collections.abc import Iterable


def _listing(names: Iterable[str]) -> str:
    names = list(names)
    return ", ".join(names) if names else "(none)"


class RoboposeError(Exception):
    """Base class of every error robopose raises on purpose."""


class ModelError(RoboposeError):
    """An arm model (joint tree, pose, servo map) is inconsistent.

    ``subject`` names the offending joint, effector or servo where there is one.
    """

    def __init__(self, message: str, subject: str | None = None) -> None:
        super().__init__(message)
        self.subject = subject


class UnknownNameError(ModelError, KeyError):
    """A joint, effector or pose name that does not exist; the message lists those that do."""

    def __init__(self, kind: str, name: str, known: Iterable[str]) -> None:
        self.kind = kind
        self.name = name
        self.known = tuple(known)
        ModelError.__init__(
            self, f"unknown {kind} {name!r}; known: {_listing(self.known)}", subject=name
        )

    def __str__(self) -> str:  # KeyError would otherwise quote the message
        return self.args[0]


class ConfigError(RoboposeError):
    """A configuration or animation file is invalid.

    The message reads ``file:line: key.path: what is wrong`` so an editor can jump to it.
    """

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        line: int | None = None,
        key: str | None = None,
    ) -> None:
        self.file = file
        self.line = line
        self.key = key
        self.detail = message
        where = ""
        if file is not None:
            where = f"{file}:{line}: " if line is not None else f"{file}: "
        if key:
            where += f"{key}: "
        super().__init__(where + message)


class LimitError(RoboposeError):
    """A joint value outside its limits where clamping is not allowed [rad or m]."""

    def __init__(self, joint: str, value: float, lower: float, upper: float) -> None:
        self.joint = joint
        self.value = value
        self.lower = lower
        self.upper = upper
        super().__init__(
            f"joint {joint!r}: {value:.6g} is outside its limits [{lower:.6g}, {upper:.6g}]"
        )


class BusError(RoboposeError):
    """Communication with the servo bus failed."""


class StopRequested(RoboposeError):
    """A stream was asked to start after a stop was requested; nothing was moved. A stop
    stays in force until the caller re-arms the stream deliberately."""


class ServoTimeout(BusError):
    """A servo did not answer (or answered garbage) while reading or writing ``item``."""

    def __init__(self, servo_id: int, item: str, detail: str = "no status packet") -> None:
        self.servo_id = servo_id
        self.item = item
        super().__init__(f"servo {servo_id}: {item}: {detail}")


class ServoFault(BusError):
    """A servo reported an error in its status packet or hardware error register."""

    def __init__(self, servo_id: int, error_bits: int, detail: str = "") -> None:
        self.servo_id = servo_id
        self.error_bits = error_bits
        text = f"servo {servo_id}: error 0x{error_bits:02X}"
        super().__init__(f"{text}: {detail}" if detail else text)


class ServoSilent(ServoTimeout):
    """A servo stayed silent past the driver's budget while streaming; the arm was stopped."""

    def __init__(self, servo_id: int, joint: str, item: str, attempts: int) -> None:
        self.joint = joint
        self.attempts = attempts
        detail = f"joint {joint!r}: no valid reply in {attempts} attempts; arm stopped"
        super().__init__(servo_id, item, detail)


class HardwareFault(ServoFault):
    """A servo raised its Alert bit: ``flags`` are the decoded hardware error names."""

    def __init__(self, servo_id: int, joint: str, error_bits: int, flags: Iterable[str]) -> None:
        self.joint = joint
        self.flags = tuple(flags)
        super().__init__(servo_id, error_bits,
                         f"joint {joint!r}: hardware error: {_listing(self.flags)}; arm stopped")


class ServoMismatch(BusError):
    """The servos on the bus are not the ones the config expects; nothing was moved.

    ``expected`` and ``found`` are ``(id, model)`` pairs; ``problems`` one line per servo.
    """

    def __init__(self, expected: Iterable[tuple[int, str]], found: Iterable[tuple[int, str]],
                 problems: Iterable[str]) -> None:
        self.expected = tuple(expected)
        self.found = tuple(found)
        self.problems = tuple(problems)
        want = ", ".join(f"{i} {m}" for i, m in self.expected) or "(none)"
        got = ", ".join(f"{i} {m}" for i, m in self.found) or "(none)"
        super().__init__("the bus does not match the config:\n  " + "\n  ".join(self.problems)
                         + f"\n  expected (id model): {want}\n  found (id model): {got}")


class PortLost(BusError):
    """The port went away under the bus: a USB adapter unplugged, the process behind a pty
    gone, a device that stopped answering the OS. ``port`` is the port name, ``detail`` the
    operating system's reason. After it nothing more is sent to the port."""

    def __init__(self, port: str, detail: str) -> None:
        self.port = port
        self.detail = detail
        super().__init__(f"port {port!r} lost: {detail}; nothing more is sent to it")


class UnsafeCommand(BusError):
    """A goal the driver's last stage refuses to send: not a finite number, or outside what the
    limits and the velocity cap allow [rad or m; ``ticks`` for a check on the wire]. Nothing of
    it reached the servos; while streaming, the arm was held."""

    def __init__(self, joint: str, value: float, reason: str = "not a finite number") -> None:
        self.joint = joint
        self.value = value
        self.reason = reason
        super().__init__(f"joint {joint!r}: refusing goal {value!r}: {reason}; nothing of it was sent")


class MotionFault(BusError):
    """A servo does not move as commanded while streaming (its goals are refused, it stopped
    following, its watchdog tripped, or it moves faster than its cap); the arm was stopped.
    ``kind`` is a short name of what was seen."""

    def __init__(self, servo_id: int, joint: str, kind: str, detail: str) -> None:
        self.servo_id = servo_id
        self.joint = joint
        self.kind = kind
        super().__init__(f"servo {servo_id}: joint {joint!r}: {detail}; arm stopped")


class CollisionHeld(BusError):
    """The collision guard held the arm short of where it was sent for ``seconds`` [s] on end:
    the way there collides, or it started in contact and every way on goes deeper. The arm
    holds at the last collision-free pose; ``reason`` names the pair and the distance."""

    def __init__(self, reason: str, seconds: float) -> None:
        self.reason = reason
        self.seconds = seconds
        super().__init__(f"{reason}; no way on for {seconds:.1f} s, so the run ends there")


class WrongFileKind(ConfigError):
    """An animation given where an arm config is expected, or an arm config where an animation
    is. ``expected`` is ``"arm config"`` or ``"animation"``; ``arm`` is the arm config an
    animation names (resolved against the animation's folder), when it names one."""

    def __init__(self, message: str, *, file: str | None, line: int | None, expected: str,
                 arm: str | None = None) -> None:
        self.expected = expected
        self.arm = arm
        super().__init__(message, file=file, line=line)


class OptionError(RoboposeError, ValueError):
    """An option given a value outside its range (``option`` names it, ``value`` is what it got)."""

    def __init__(self, option: str, value: object, expected: str) -> None:
        self.option = option
        self.value = value
        super().__init__(f"{option} must be {expected}, got {value!r}")

"""Which code runs the solver's attempts: the Python kernel, or the same arithmetic compiled with
numba (:mod:`robopose.solver.compiled`, installed by ``pip install 'robopose[fast]'``).

The choice is process-wide: :func:`use_backend`, or the environment variable
``ROBOPOSE_SOLVER`` (``python``, ``compiled`` or ``auto``) read when no call made one. ``auto``,
the default, is the compiled path when numba is installed. Both paths take the same steps and
end on the same poses to rounding; the compiled one is several times faster per solve.

The compiled path is made ready, once per process, by the first solve that would run it (or by
:func:`warm_up`): numba is imported and one attempt runs on a two-joint arm, which loads the
machine code from numba's on-disk cache (about a second), or compiles it on the very first use
after an install (tens of seconds, once). When that fails (numba installed for another numpy, no cache it can
write, a compiler error) ``auto`` warns once (:class:`RuntimeWarning`, with the reason) and
solves in Python, and ``compiled`` raises :class:`~robopose.errors.OptionError` with the reason,
as it does without numba installed.
"""

from __future__ import annotations

import functools
import importlib
import importlib.util
import os
import threading
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from enum import Enum
from types import ModuleType

from robopose.errors import OptionError

#: The environment variable that chooses the backend when no call to :func:`use_backend` has.
ENVIRONMENT = "ROBOPOSE_SOLVER"
#: The module of the compiled attempts.
COMPILED_MODULE = "robopose.solver.compiled"


class Backend(Enum):
    """The code that runs the solver's attempts."""

    PYTHON = "python"
    COMPILED = "compiled"
    AUTO = "auto"
    """Compiled when numba is installed and loads, else Python."""


_chosen: Backend | None = None
#: The backend that runs and its module, worked out on first use after each choice.
_resolved: tuple[Backend, ModuleType | None] | None = None


@functools.cache
def compiled_installed() -> bool:
    """True when numba can be imported (looked up once, not imported)."""
    return importlib.util.find_spec("numba") is not None


def _parse(value: Backend | str) -> Backend:
    if isinstance(value, Backend):
        return value
    try:
        return Backend(str(value).strip().lower())
    except ValueError:
        raise OptionError("solver backend", value, "python, compiled or auto") from None


def use_backend(backend: Backend | str | None) -> None:
    """Choose the backend for this process; ``None`` goes back to ``ROBOPOSE_SOLVER`` (or auto),
    read again at the next solve."""
    global _chosen, _resolved
    _chosen = None if backend is None else _parse(backend)
    _resolved = None


def chosen() -> Backend:
    """The backend asked for: :func:`use_backend`'s, else ``ROBOPOSE_SOLVER``'s, else auto."""
    if _chosen is not None:
        return _chosen
    return _parse(os.environ.get(ENVIRONMENT) or Backend.AUTO)


#: The compiled module once it has loaded and run, or why it did not: worked out once per process.
_loaded: ModuleType | Exception | None = None


def _load() -> ModuleType:
    """The compiled attempts, imported and run once per process (see the module's text); raises
    what the first try raised, every time."""
    global _loaded
    if _loaded is None:
        try:
            module = importlib.import_module(COMPILED_MODULE)
            module.warm_up()
            _loaded = module
        except Exception as exc:  # whatever numba raises: kept, so it is not tried again
            _loaded = exc
    if isinstance(_loaded, Exception):
        raise _loaded.with_traceback(None)  # the kept error, its traceback never growing
    return _loaded


def _resolve() -> tuple[Backend, ModuleType | None]:
    global _resolved
    if _resolved is None:
        backend = chosen()
        module = None
        if backend is not Backend.PYTHON:
            if not compiled_installed():
                if backend is Backend.COMPILED:
                    raise OptionError("solver backend", "compiled",
                                      "installed numba: pip install 'robopose[fast]'")
            else:
                try:
                    module = _load()
                except Exception as exc:  # whatever numba raises; the Python path always works
                    if backend is Backend.COMPILED:
                        raise OptionError("solver backend", "compiled",
                                          f"a numba that loads ({type(exc).__name__}: {exc})") from exc
                    warnings.warn(f"robopose: the compiled solver did not load ({type(exc).__name__}: "
                                  f"{exc}); solving in Python (ROBOPOSE_SOLVER=python hides this)",
                                  RuntimeWarning, stacklevel=3)
        _resolved = (Backend.PYTHON if module is None else Backend.COMPILED, module)
    return _resolved


def active() -> Backend:
    """The backend that runs: :attr:`Backend.PYTHON` or :attr:`Backend.COMPILED` (making the
    compiled one ready when it is the choice)."""
    return _resolve()[0]


def compiled() -> ModuleType | None:
    """:mod:`robopose.solver.compiled` when it is the active backend, else ``None``."""
    resolved = _resolved or _resolve()
    return resolved[1]


#: [s] a load taking longer than this is a compile: :func:`warm_up` says so.
SLOW_LOAD = 1.5


def warm_up(slow: Callable[[], None] | None = None, after: float = SLOW_LOAD) -> Backend:
    """Make the chosen backend ready now (for the compiled one: load or compile its code), so
    that the first solve a user waits for does not pause; returns the active backend. ``slow``
    is called (from another thread) if that takes more than ``after`` [s], as a compile after
    installing does: a program can tell its user why it waits. A program that solves at once
    need not call it."""
    timer = threading.Timer(after, slow) if slow is not None else None
    if timer is not None:
        timer.daemon = True
        timer.start()
    try:
        return active()
    finally:
        if timer is not None:
            timer.cancel()


@contextmanager
def solver_backend(backend: Backend | str | None) -> Iterator[None]:
    """:func:`use_backend` for the duration of a ``with`` block, then the choice before it."""
    before = _chosen
    use_backend(backend)
    try:
        yield
    finally:
        use_backend(before)

"""Which code runs the solver's attempts: the Python kernel, or the same arithmetic compiled with
numba (:mod:`robopose.solver.compiled`, installed by ``pip install 'robopose[fast]'``).

The choice is process-wide: :func:`use_backend`, or the environment variable
``ROBOPOSE_SOLVER`` (``python``, ``compiled`` or ``auto``) read when no call made one. ``auto``,
the default, is the compiled path when numba is installed. Both paths take the same steps and
end on the same poses to rounding; the compiled one is several times faster per solve. Its first
use in a process imports numba and loads the compiled code from numba's on-disk cache (about a
second), and the very first use after an install compiles it (tens of seconds, once). A
backend of ``compiled`` without numba installed raises :class:`~robopose.errors.OptionError`
when the solver is first used.
"""

from __future__ import annotations

import functools
import importlib.util
import os
from collections.abc import Iterator
from contextlib import contextmanager
from enum import Enum
from types import ModuleType

from robopose.errors import OptionError

#: The environment variable that chooses the backend when no call to :func:`use_backend` has.
ENVIRONMENT = "ROBOPOSE_SOLVER"


class Backend(Enum):
    """The code that runs the solver's attempts."""

    PYTHON = "python"
    COMPILED = "compiled"
    AUTO = "auto"
    """Compiled when numba is installed, else Python."""


_chosen: Backend | None = None
#: The active backend and its module, worked out on first use after each choice.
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


def active() -> Backend:
    """The backend that runs: :attr:`Backend.PYTHON` or :attr:`Backend.COMPILED`."""
    backend = chosen()
    if backend is Backend.AUTO:
        return Backend.COMPILED if compiled_installed() else Backend.PYTHON
    if backend is Backend.COMPILED and not compiled_installed():
        raise OptionError("solver backend", "compiled", "installed numba: pip install 'robopose[fast]'")
    return backend


def compiled() -> ModuleType | None:
    """:mod:`robopose.solver.compiled` when it is the active backend (imported on first use),
    else ``None``."""
    global _resolved
    if _resolved is None:
        backend = active()
        module: ModuleType | None = None
        if backend is Backend.COMPILED:
            module = importlib.import_module("robopose.solver.compiled")
        _resolved = (backend, module)
    return _resolved[1]


def warm_up() -> Backend:
    """Load the compiled attempts now, when they are the backend (import numba and read its cache,
    or compile on the very first use), so that the first solve a user waits for does not pause;
    returns the active backend. A program that solves at once need not call it."""
    module = compiled()
    if module is not None:
        module.warm_up()
    return active()


@contextmanager
def solver_backend(backend: Backend | str | None) -> Iterator[None]:
    """:func:`use_backend` for the duration of a ``with`` block, then the choice before it."""
    before = _chosen
    use_backend(backend)
    try:
        yield
    finally:
        use_backend(before)

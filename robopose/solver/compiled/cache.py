"""numba's on-disk cache for the compiled solver, keyed to all of its sources at once.

numba keys a cached function to its own file's contents only, but a compiled function carries
the machine code of the compiled functions it calls: after an edit (or an upgrade) that changes
only a callee's file, the caller's cache would still run the old callee. Here every compiled
solver function's cache is keyed to one digest of every file the compiled code comes from (this
package and the Python modules whose functions it compiles), so any change to any of them
recompiles them all. :func:`install` registers the locators with numba before the package's
functions are decorated; the rest of numba's caching is unchanged.
"""

from __future__ import annotations

import functools
import hashlib
import os
from pathlib import Path

from numba.core import caching

_HERE = Path(__file__).resolve().parent
#: Every file the compiled code is made from: this package, and the Python modules it compiles
#: functions of (``njit(...)(module.function)``) or reads constants from, which numba freezes
#: into the machine code.
SOURCES: tuple[Path, ...] = (*sorted(_HERE.glob("*.py")),
                             *(_HERE.parent / f"{name}.py" for name in ("angle", "ccd_point", "damped",
                                                                        "kernel", "options", "orientation",
                                                                        "polish", "rotation")))
#: The numba locators (by the name they have had) given the solver's stamp.
_LOCATORS = ("UserProvidedCacheLocator", "InTreeCacheLocator", "UserWideCacheLocator")


def sources_digest() -> bytes:
    """The SHA-256 of every file of :data:`SOURCES`: names and contents, in order."""
    return _digest(SOURCES)


@functools.cache
def _digest(paths: tuple[Path, ...]) -> bytes:
    digest = hashlib.sha256()
    for path in paths:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.digest()


def _ours(py_file: str) -> bool:
    return Path(os.path.realpath(py_file)) in {p.resolve() for p in SOURCES}


def _keyed(base: type) -> type:
    """``base``, for the solver's files only, stamped with :func:`sources_digest`."""

    class Keyed(base):
        def get_source_stamp(self):
            return sources_digest()

        @classmethod
        def from_function(cls, py_func, py_file):
            return super().from_function(py_func, py_file) if _ours(py_file) else None

    Keyed.__name__ = Keyed.__qualname__ = "Solver" + base.__name__.lstrip("_")
    return Keyed


def install() -> None:
    """Put the solver's locators first in numba's list (once); numba's own serve every other
    function. Raises ``AttributeError`` when this numba keeps its locators elsewhere."""
    impl = getattr(caching, "CacheImpl", None) or getattr(caching, "_CacheImpl")  # noqa: B009  (older numba)
    if any(c.__name__.startswith("Solver") for c in impl._locator_classes):
        return
    bases = [getattr(caching, name, None) or getattr(caching, "_" + name) for name in _LOCATORS]
    impl._locator_classes = [*(_keyed(b) for b in bases), *impl._locator_classes]

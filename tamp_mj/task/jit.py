"""Numba's ``njit`` for the task kernels, with Numba imported while SciPy is out of reach,
and their on-disk cache in a folder named after the kernels' sources.

Importing Numba imports SciPy twice over when it is installed: for a version check, and
for a BLAS probe that only decides how ``np.vdot`` is compiled (``numba.np.arraymath``);
together 0.1-0.3 s, a quarter of Numba's start here, for nothing our kernels use.  With
``sys.modules["scipy"]`` set to None meanwhile, both imports fail at once and Numba goes
on without (``np.dot`` and the other BLAS users look for SciPy when they are compiled, and
still find it).  Where SciPy is loaded already Numba is imported as usual.

Numba keeps a cached function while its own source file is unchanged ("cache invalidation
fails to recognize changes in symbols defined in a different file", Numba's notes on
caching), but the search kernels have h_FF's kernel compiled into them: after an edit of
``hff_kernel.py`` alone they would run its old code.  So every kernel is cached in
``tamp_mj-<key>``, ``<key>`` a hash of all of :data:`KERNELS`: an edit of any of them
starts a new folder, compiled once, that later processes load.  The folder lies where
Numba would put the cache: under ``NUMBA_CACHE_DIR`` when the user set it, else in this
package's ``__pycache__``, else (an installed copy in a read-only site-packages) in
Numba's user-wide cache; where none can be written the kernels are compiled uncached.
"""

from __future__ import annotations

import hashlib
import sys
import tempfile
from collections.abc import Callable, Iterable
from functools import cache
from pathlib import Path
from typing import Any, TypeVar

_hide = "scipy" not in sys.modules
if _hide:
    sys.modules["scipy"] = None  # type: ignore[assignment]  # an import of it fails at once
try:
    import numba
    import numba.np.arraymath  # noqa: F401  (the module that probes for BLAS)
    from numba.core import config as numba_config
finally:
    if _hide:
        del sys.modules["scipy"]

#: Numba's settings, NUMBA_CACHE_DIR's among them (set at Numba's import, hence untyped)
config: Any = numba_config
#: the modules whose compiled code the kernels hold (their own and each other's), and
#: this one (the options they are compiled with)
KERNELS = ("hff_kernel.py", "jit.py", "search_kernel.py")
HERE = Path(__file__).resolve().parent

F = TypeVar("F", bound=Callable[..., Any])


def cache_key(sources: Iterable[Path]) -> str:
    """A hash of the files' names and contents (16 hex digits)."""
    digest = hashlib.sha256()
    for path in sorted(sources):
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def cache_folder(key: str, bases: Iterable[Path]) -> Path | None:
    """``<base>/tamp_mj-<key>`` for the first of ``bases`` where it can be written (made
    if need be), as Numba tests its own cache folders; None if in none of them."""
    for base in bases:
        folder = base / f"tamp_mj-{key}"
        try:
            folder.mkdir(parents=True, exist_ok=True)
            tempfile.TemporaryFile(dir=folder).close()
        except OSError:
            continue
        return folder
    return None


@cache
def _folder() -> Path | None:
    """This process's cache folder for the kernels (see the module's docstring)."""
    bases = [Path(config.CACHE_DIR)] if config.CACHE_DIR else []
    bases.append(HERE / "__pycache__")
    try:  # where Numba caches what it cannot cache in the source's tree
        from numba.misc.appdirs import AppDirs
    except ImportError:  # moved (it is no public API): that fallback is lost
        pass
    else:
        bases.append(Path(AppDirs(appname="numba", appauthor=False).user_cache_dir))
    return cache_folder(cache_key(HERE / name for name in KERNELS), bases)


def njit(**options: Any) -> Callable[[F], F]:
    """``numba.njit(**options)``; with ``cache=True``, cached in the kernels' folder.

    Numba picks a function's cache folder when it is decorated, from ``NUMBA_CACHE_DIR``
    (``config.CACHE_DIR``) first: it points there during the decoration only, so other
    Numba users in the process keep their own."""
    def decorate(function: F) -> F:
        folder = _folder() if options.get("cache") else None
        if folder is None:
            return numba.njit(**{**options, "cache": False})(function)
        user = config.CACHE_DIR
        config.CACHE_DIR = str(folder)
        try:
            return numba.njit(**options)(function)
        finally:
            config.CACHE_DIR = user

    return decorate


__all__ = ["KERNELS", "cache_folder", "cache_key", "njit"]

"""Numba's ``njit`` for the task kernels, with Numba imported while SciPy is out of reach.

Importing Numba imports SciPy twice over when it is installed: for a version check, and
for a BLAS probe that only decides how ``np.vdot`` is compiled (``numba.np.arraymath``);
together 0.1-0.3 s, a quarter of Numba's start here, for nothing our kernels use.  With
``sys.modules["scipy"]`` set to None meanwhile, both imports fail at once and Numba goes
on without (``np.dot`` and the other BLAS users look for SciPy when they are compiled, and
still find it).  Where SciPy is loaded already Numba is imported as usual.
"""

from __future__ import annotations

import gc
import sys

_hide = "scipy" not in sys.modules
if _hide:
    sys.modules["scipy"] = None  # type: ignore[assignment]  # an import of it fails at once
try:
    import numba.np.arraymath  # noqa: F401  (the module that probes for BLAS)
    from numba import njit
finally:
    if _hide:
        del sys.modules["scipy"]
# Numba's import leaves about 60,000 objects that live as long as the process; out of the
# cyclic collector's sight, interpreter exit (whose collections walk them all) takes
# 0.02 s instead of 0.14 s, and no full collection during a search walks them either.
# What else is alive now is frozen too, so cyclic garbage among it is kept to the end
gc.freeze()

__all__ = ["njit"]

"""Where compiled code is cached, keyed by the package's own source.

numba caches each ``cache=True`` kernel by its own file only: a kernel whose module is
unchanged keeps the machine code it was compiled with, including the functions of other
modules it inlined, after those changed (a changed hydraulic solver stayed out of the
unchanged brake kernel).  So the package points numba's cache at a directory named by a
digest of all its source files, and the scheduler keys its generated step modules by the
same digest: any change to the source compiles afresh, an unchanged one starts from the
cache.  ``$NUMBA_CACHE_DIR``, if set, is respected as given.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

from wtsim import derived_cache

__all__ = ["cache_base", "configure_numba_cache", "source_digest"]


def source_digest() -> str:
    """SHA-256 (first 16 hex digits) over the paths and contents of the package's .py files
    (:func:`wtsim.derived_cache.source_digest` of the whole package)."""
    return derived_cache.source_digest()


def cache_base() -> Path:
    """``$WTSIM_CACHE_DIR`` or ``~/.cache/wtsim/jit``."""
    d = os.environ.get("WTSIM_CACHE_DIR")
    return Path(d) if d else Path.home() / ".cache" / "wtsim" / "jit"


def configure_numba_cache() -> None:
    """Point numba's cache at ``~/.cache/wtsim/numba/<source digest>`` unless the user set
    ``$NUMBA_CACHE_DIR``; before numba is imported (the environment) or after (its config)."""
    if "NUMBA_CACHE_DIR" in os.environ:
        return
    d = Path.home() / ".cache" / "wtsim" / "numba" / source_digest()
    os.environ["NUMBA_CACHE_DIR"] = str(d)
    if "numba" in sys.modules:
        from numba.core import config
        config.CACHE_DIR = str(d)

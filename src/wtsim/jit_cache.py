"""Where compiled code is cached, keyed by the package's own source.

numba caches each ``cache=True`` kernel by its own file only: a kernel whose module is
unchanged keeps the machine code it was compiled with, including the functions of other
modules it inlined, after those changed (a changed hydraulic solver stayed out of the
unchanged brake kernel).  So the package points numba's cache at a directory named by a
digest of the source files kernels can come from, and the scheduler keys its generated step
modules by the same digest: any change there compiles afresh, an unchanged one starts from
the cache.  The packages that assemble, read, write and report (:data:`KERNEL_FREE`) hold no
kernel and no kernel imports from them (tests/sim/test_jit_cache.py checks both), so editing
the command line, a report or the deck reader does not throw away minutes of compiled code.
``$NUMBA_CACHE_DIR``, if set, is respected as given.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

from wtsim import derived_cache

__all__ = ["KERNEL_FREE", "kernel_sources", "cache_base", "configure_numba_cache", "source_digest"]

#: Package-relative files and folders without compiled code, whose changes leave the kernels.
KERNEL_FREE = ("cli.py", "bench.py", "docs.py", "model", "post", "campaign", "io", "ui")

_PACKAGE = Path(__file__).resolve().parent


def kernel_sources() -> tuple[str, ...]:
    """The package-relative top-level files and folders that kernels can come from: all but
    :data:`KERNEL_FREE`."""
    return tuple(sorted(p.name for p in _PACKAGE.iterdir()
                        if (p.suffix == ".py" or (p.is_dir() and any(p.rglob("*.py"))))
                        and p.name not in KERNEL_FREE))


def source_digest() -> str:
    """SHA-256 (first 16 hex digits) over the paths and contents of the .py files of
    :func:`kernel_sources` (:func:`wtsim.derived_cache.source_digest` of them)."""
    return derived_cache.source_digest(*kernel_sources())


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

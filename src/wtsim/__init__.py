"""wtsim: real-time process simulator of a complete wind turbine."""
from wtsim.jit_cache import configure_numba_cache as _configure_numba_cache

__version__ = "0.1.0"

_configure_numba_cache()          # before any kernel is compiled (wtsim/jit_cache.py)

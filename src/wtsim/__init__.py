"""wtsim: real-time process simulator of a complete wind turbine."""
from time import perf_counter as _perf_counter

#: ``time.perf_counter()`` when the package was first imported [s]: the start of a ``wtsim``
#: command, whose first act is this import; a run's end-to-end time counts from here
#: (:func:`wtsim.session.simulate`, ``started_s``)
IMPORTED_AT_S = _perf_counter()

from wtsim.jit_cache import configure_numba_cache as _configure_numba_cache  # noqa: E402

__version__ = "0.1.0"

_configure_numba_cache()          # before any kernel is compiled (wtsim/jit_cache.py)

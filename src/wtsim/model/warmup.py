"""Warm the caches: compile a turbine's plants and derive its data before the first run.

A fresh machine (or a changed kernel source) has no compiled kernels and no derived data;
the first run of a configuration then spends minutes in numba before its first step.
``wtsim warmup`` pays that once, ahead of time, for the configurations a user runs: it
builds each configuration's plant and takes a few steps, in separate processes (one per
core, so the configurations compile side by side), which leaves in the caches

* the compiled kernels (``$NUMBA_CACHE_DIR``, keyed by the kernel source digest,
  :mod:`wtsim.jit_cache`),
* the generated step functions of each plant (``$WTSIM_CACHE_DIR/jit``),
* the turbine's derived data: the BEM's C_P table, the structural working-point set
  (:mod:`wtsim.derived_cache`).

The Makefile runs it once after installing (``make``'s set-up); a user runs it for their own
turbine (``wtsim warmup --turbine DECK.fst``).  A configuration whose warm-up fails is
reported with its error; the others are still warmed.
"""
from __future__ import annotations

import os
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from multiprocessing import get_context
from pathlib import Path

__all__ = ["CONFIGURATIONS", "WarmResult", "warm", "warm_one"]

#: name -> run options: the complete plant, the default run (``make run``'s), the flexible
#: rotor; in the order they are started: the longest first, so that the other worker takes
#: the short ones meanwhile and the second complete plant finds the kernels compiled
CONFIGURATIONS: dict[str, dict] = {
    "complete_rosco": {"controller": "rosco", "aero": "bem", "structure": "linear", "generator": "dfig",
                       "devices": True, "wind": "turbulent:14,B,seed=1"},
    "default_rosco": {"controller": "rosco"},
    "default_builtin": {"controller": "builtin"},
    "flexible_rosco": {"controller": "rosco", "aero": "bem", "structure": "linear"},
    "complete_builtin": {"controller": "builtin", "aero": "bem", "structure": "linear", "generator": "dfig",
                         "devices": True, "wind": "turbulent:14,B,seed=1"},
}

#: simulated time of each warm-up run [s]: a few controller steps
WARM_TMAX_S = 0.1


@dataclass(frozen=True)
class WarmResult:
    """One configuration's warm-up: its wall time and, if it failed, the error's line."""
    name: str
    wall_s: float
    error: str | None = None


def warm_one(turbine: str, name: str, options: dict) -> WarmResult:
    """Build and step the plant of ``options`` on ``turbine`` for :data:`WARM_TMAX_S` into a
    scratch folder; the caches keep what it compiled and derived."""
    t0 = time.perf_counter()
    try:
        from wtsim.model.run import run_from_options
        from wtsim.session import simulate
        run = run_from_options({"turbine": turbine, **options, "tmax": WARM_TMAX_S})
        with tempfile.TemporaryDirectory() as tmp:
            res = simulate(run, Path(tmp) / "run")
            if res.status != "completed":
                return WarmResult(name, time.perf_counter() - t0, f"{res.status}: {res.summary.get('error')}")
    except Exception as e:                                    # reported, the others go on
        return WarmResult(name, time.perf_counter() - t0, f"{type(e).__name__}: {e}")
    return WarmResult(name, time.perf_counter() - t0)


def warm(turbine: str = "nrel5mw", names: list[str] | None = None, workers: int | None = None,
         progress=None) -> list[WarmResult]:
    """Warm ``names`` (default: all of :data:`CONFIGURATIONS`) for ``turbine`` on ``workers``
    processes (default: the cores, at most the configurations).  ``progress(result)`` is
    called as each one finishes."""
    names = list(CONFIGURATIONS) if names is None else names
    workers = max(1, min(workers or os.cpu_count() or 1, len(names)))
    results = []
    # spawn: a fresh interpreter per worker, as a user's run starts (no forked numba state)
    with ProcessPoolExecutor(workers, mp_context=get_context("spawn")) as pool:
        futures = [pool.submit(warm_one, turbine, n, CONFIGURATIONS[n]) for n in names]
        for f in futures:
            r = f.result()
            results.append(r)
            if progress:
                progress(r)
    return results

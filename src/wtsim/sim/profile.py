"""Per-block cost of a built diagram, measured by calling each block's kernels.

The compiled step fuses all blocks, so per-block time cannot be read from inside
it.  This calibration calls every block's output and update kernels on copies of
the live arrays (the run's state is untouched), ``n`` times each, and subtracts
the cost of calling an empty compiled function with the same arguments (the
dispatch overhead, which the fused step does not pay).  Python-side blocks
(external controllers) are timed by their own call counters during the run.

The costs depend on the generated step (its blocks, sizes and rates, which its source
holds), not on the case's values, so a process calibrates each distinct step once: a
campaign worker running many cases of one configuration pays it for the first only.
"""
from __future__ import annotations

import hashlib
import time

import numpy as np
from numba import njit


@njit(cache=True)
def _empty_out(t, x, u, y, p):
    pass


@njit(cache=True)
def _empty_upd(t, dt, x, u, p):
    pass


def _time(fn, args, n):
    fn(*args)
    t0 = time.perf_counter()
    for _ in range(n):
        fn(*args)
    return (time.perf_counter() - t0) / n


#: the calibrations of this process, by generated step
_MEASURED: dict[str, dict[str, float]] = {}


def block_costs_us(diagram, n: int = 2000) -> dict[str, float]:
    """Microseconds per base step each compiled block costs (its rate included); measured
    once per process and generated step (see the module docstring)."""
    key = hashlib.sha256(f"{diagram.source}|{diagram.dt!r}|{n}".encode()).hexdigest()
    if key not in _MEASURED:
        _MEASURED[key] = _measure(diagram, n)
    return dict(_MEASURED[key])


def _measure(diagram, n: int) -> dict[str, float]:
    d = diagram
    xs, sig = d.store.x.copy(), d.sig.copy()
    out: dict[str, float] = {}
    params = {b.name: b.pack_params() for b in d.blocks}
    for b in d.blocks:
        if b.python_update or b.request_state is not None:
            continue            # calls out of the plant (a controller): timed by the block itself
        x0, x1 = d.store.offsets[b.name]
        x = xs[x0:x1]
        u = sig[d.in_index[b.name]]
        y0 = d.out_start[b.name]
        y = sig[y0:y0 + b.n_outputs()]
        p = np.ascontiguousarray(params[b.name], dtype=np.float64)
        if p.size == 0:
            p = np.zeros(1)
        cost = max(0.0, _time(type(b).output_kernel, (0.0, x, u, y, p), n)
                   - _time(_empty_out, (0.0, x, u, y, p), n))
        per_step = cost if not b.feedthrough else cost / b.rate
        if b.update_kernel is not None and b.n_states():
            xc = x.copy()
            args = (0.0, d.dt * b.rate, xc, u, p) + ((y.copy(),) if b.update_reads_outputs else ())
            cu = max(0.0, _time(type(b).update_kernel, args, n)
                     - _time(_empty_upd, (0.0, d.dt * b.rate, xc, u, p), n))
            per_step += cu / b.rate
        out[b.name] = 1e6 * per_step
    return out

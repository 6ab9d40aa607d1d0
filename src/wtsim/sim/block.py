"""The block: wtsim's one unit of simulation.

A block models one part of the turbine or its surroundings (report chapter 2: the
simulation blocks of the process simulator). It declares, once, at class level:

* ``inputs``, ``outputs`` and ``states``: tuples of :class:`Signal` (name, SI unit,
  size, description).  These tables are the single source of truth for wiring,
  documentation and output-channel headers.
* ``Params``: a frozen, validated pydantic model of its parameters.
* ``feedthrough``: the inputs its outputs depend on directly (used by the scheduler
  to order output evaluation and to detect algebraic loops).
* ``output_kernel(t, x, u, y, p)`` and ``update_kernel(t, dt, x, u, p)``: pure
  numba-compiled functions on flat float64 arrays.  ``x`` is the block's state
  slice, ``u`` its gathered inputs, ``y`` its outputs, ``p`` its packed parameter
  vector (built once by :meth:`Block.pack_params`).  ``update_kernel`` advances
  ``x`` in place from t to t + dt with the inputs held (zero-order hold); a block
  with continuous dynamics integrates them itself with a fixed-step scheme chosen
  for it (RK4, exact discretisation, ...).  A block with ``update_reads_outputs``
  gets its own outputs of the same instant as a sixth argument,
  ``update_kernel(t, dt, x, u, p, y)``, so that the update need not recompute what
  the output kernel already evaluated at (t, x, u) (the BEM's rotor evaluation).

A block instance is immutable: its state lives in the scheduler's
:class:`~wtsim.sim.store.StateStore`, so snapshot, reset and checkpoint are array
copies.  Blocks run at ``rate`` = an integer multiple of the base step; between
their sample instants their outputs are held.

Python-side blocks (``python_update = True``), such as an external DISCON
controller, cannot be compiled: the scheduler copies their held outputs from their
state (they must have no feedthrough) and the runner calls
:meth:`Block.py_update` at their sample instants.

A compiled block that now and then needs the host (a DISCON controller: its first
call, a failure or a message) names one of its states ``request_state``; its
update kernel sets that state non-zero to ask.  The compiled step then stops after
the current base step and the runner calls :meth:`Block.serve` with the block's
state and inputs of that step; ``serve`` handles the request (or raises) and clears
the state.  No Python runs for the block in the steps between requests.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict


@dataclass(frozen=True)
class Signal:
    """One declared quantity: ``name`` (snake_case with SI unit suffix), ``unit``
    (SI, as text), ``size`` (flat length) and a one-line ``description``."""

    name: str
    unit: str
    size: int = 1
    description: str = ""
    initial: float = 0.0


class Params(BaseModel):
    """Base of every block's parameter class: frozen, unknown keys rejected."""

    model_config = ConfigDict(frozen=True, extra="forbid", arbitrary_types_allowed=True)


def sizes(signals: tuple[Signal, ...]) -> int:
    return int(sum(s.size for s in signals))


class Block:
    """Base class; see the module docstring for the contract."""

    inputs: ClassVar[tuple[Signal, ...]] = ()
    outputs: ClassVar[tuple[Signal, ...]] = ()
    states: ClassVar[tuple[Signal, ...]] = ()
    feedthrough: ClassVar[frozenset[str]] = frozenset()
    Params: ClassVar[type[Params]] = Params
    python_update: ClassVar[bool] = False
    request_state: ClassVar[str | None] = None
    update_reads_outputs: ClassVar[bool] = False

    # numba dispatchers (module-level @njit functions), set by subclasses
    output_kernel: ClassVar[Any] = None
    update_kernel: ClassVar[Any] = None

    def __init__(self, name: str, params: Params, rate: int = 1,
                 connect: dict[str, str] | None = None) -> None:
        if not isinstance(params, self.Params):
            raise TypeError(f"block {name!r}: params must be {self.Params.__name__}, "
                            f"got {type(params).__name__}")
        if int(rate) != rate or rate < 1:
            raise ValueError(f"block {name!r}: rate must be a positive integer number "
                             f"of base steps, got {rate!r}")
        unknown = set(self.feedthrough) - {s.name for s in self.inputs}
        if unknown:
            raise ValueError(f"block {name!r}: feedthrough names unknown inputs {sorted(unknown)}")
        if self.python_update and self.feedthrough:
            raise ValueError(f"block {name!r}: a Python-side block must not feed through")
        if self.request_state is not None and self.request_state not in {s.name for s in self.states}:
            raise ValueError(f"block {name!r}: request_state {self.request_state!r} is not one of its states")
        connect = dict(connect or {})
        bad = set(connect) - {s.name for s in self.inputs}
        if bad:
            raise ValueError(f"block {name!r}: connect names unknown inputs {sorted(bad)}")
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "params", params)
        object.__setattr__(self, "rate", int(rate))
        object.__setattr__(self, "connect", connect)
        object.__setattr__(self, "_frozen", True)

    def __setattr__(self, key: str, value: Any) -> None:
        if getattr(self, "_frozen", False):
            raise AttributeError(f"block {self.name!r} is immutable")
        object.__setattr__(self, key, value)

    # ------------------------------------------------------------------ layout
    @classmethod
    def n_inputs(cls) -> int:
        return sizes(cls.inputs)

    @classmethod
    def n_outputs(cls) -> int:
        return sizes(cls.outputs)

    @classmethod
    def n_states(cls) -> int:
        return sizes(cls.states)

    # ------------------------------------------------------------- overridables
    def pack_params(self) -> np.ndarray:
        """Parameter vector handed to the kernels (float64, 1-D)."""
        return np.zeros(1)

    def initial_state(self) -> np.ndarray:
        """State vector at t = 0 (defaults to the declared initial values)."""
        return np.concatenate([np.full(s.size, s.initial, dtype=np.float64)
                               for s in self.states]) if self.states else np.zeros(0)

    def py_update(self, t: float, dt: float, x: np.ndarray, u: np.ndarray) -> None:
        """Python-side state update (only for ``python_update`` blocks)."""
        raise NotImplementedError

    def serve(self, t: float, x: np.ndarray, u: np.ndarray) -> None:
        """Handle the request the update kernel raised at time ``t`` (only for blocks
        with a ``request_state``); must clear that state or raise."""
        raise NotImplementedError

    def close(self) -> None:
        """Release external resources (libraries, sockets)."""

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r}, rate={self.rate})"

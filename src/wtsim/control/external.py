"""External controllers as sampled blocks.

Both adapt a controller to the block contract: inputs are the measurement table,
outputs the command table, held as the block's states between samples (no
feedthrough; the plant sees new commands from the next base step on).  The first
sample makes the initial call (DISCON status 0), later ones the time-step call
(status 1); :meth:`finish` makes the final call.

* :class:`DisconBlock`: a DISCON library (e.g. ROSCO) called from the compiled plant
  step (:func:`wtsim.control.discon_ffi.discon_sample` through its function address), so
  that a controller sample costs the library's own time and no Python.  The first
  call, a controller failure or message and a rejected record go to the host
  (``request_state``, :meth:`DisconBlock.serve`).
* :class:`ExternalController`: any object with ``start``/``step``/``finish``/``close``
  (the UDP bridge), called from Python at its samples.
"""
from __future__ import annotations

import numpy as np
from numba import carray, njit

from wtsim.control.baseline import baseline_output
from wtsim.control.discon_ffi import CALL_OK, N_ARGS, discon_sample
from wtsim.control.interface import CMD, FEEDBACK, MEASUREMENTS, N_CMD
from wtsim.errors import ControllerError
from wtsim.numerics.ffi import address_of, i64_ptr
from wtsim.sim.block import Block, Params, Signal


class ExternalParams(Params):
    pass


def _initial_commands(torque_n_m: float, pitch_rad: float, n_states: int) -> np.ndarray:
    x = np.zeros(n_states)
    x[CMD["gen_torque_demand_n_m"]] = torque_n_m
    x[CMD["pitch_demand_rad"]] = pitch_rad
    x[CMD["gen_contactor"]] = 1.0
    return x


REQUEST_START = -1.0
"""``host_request`` value asking for the first call (any other non-zero value is a
:data:`wtsim.control.discon_ffi.CALL_WARNED` .. ``CALL_CLOSED`` code of a time-step call)."""

_I_STARTED = N_CMD
_I_REQUEST = N_CMD + 1


@njit(cache=True)
def discon_update(t, dt, x, u, p):
    """One controller sample: the time-step call straight into the held commands;
    before the first call, and when the call reports anything but OK, a host request."""
    if x[_I_STARTED] == 0.0:
        x[_I_REQUEST] = REQUEST_START
        return
    a = carray(i64_ptr(np.int64(p[0])), N_ARGS)
    code = discon_sample(a, t, u, x[:N_CMD])
    if code != CALL_OK:
        x[_I_REQUEST] = code


class DisconParams(Params):
    pass


class DisconBlock(Block):
    """A DISCON library in the loop, called from the compiled step."""

    inputs = MEASUREMENTS
    outputs = FEEDBACK
    states = FEEDBACK + (
        Signal("controller_started", "-", 1, "1 once the first DISCON call (status 0) is made"),
        Signal("host_request", "-", 1, "non-zero: the step asks the host (first call, "
               "controller message or failure, rejected record)"),
    )
    Params = DisconParams
    output_kernel = baseline_output        # copies the held commands
    update_kernel = discon_update
    request_state = "host_request"

    def __init__(self, name, controller, rate=1, initial_torque_n_m=0.0, initial_pitch_rad=0.0):
        if controller.trace is not None:
            raise ControllerError("DisconBlock: the compiled step keeps no call trace; "
                                  "make the controller with trace=False")
        super().__init__(name, DisconParams(), rate)
        object.__setattr__(self, "controller", controller)
        object.__setattr__(self, "_x0", (float(initial_torque_n_m), float(initial_pitch_rad)))

    def pack_params(self) -> np.ndarray:
        # the argument vector's address: exact in a float64 (user-space addresses < 2**53)
        return np.array([float(address_of(self.controller.call_args))])

    def initial_state(self) -> np.ndarray:
        return _initial_commands(*self._x0, self.n_states())

    def serve(self, t: float, x: np.ndarray, u: np.ndarray) -> None:
        code = x[_I_REQUEST]
        x[_I_REQUEST] = 0.0
        if code == REQUEST_START:
            x[:N_CMD] = self.controller.start(t, u)
            x[_I_STARTED] = 1.0
        else:
            self.controller.sample_result(int(code), t)   # notes a message, or raises

    @property
    def call_time_s(self) -> float:
        return self.controller.call_time_s

    def finish(self) -> None:
        self.controller.finish()              # repeats the last call's time and measurements

    def close(self) -> None:
        self.controller.close()


class ExternalController(Block):
    """A Python-side controller (the UDP bridge) in the loop."""

    inputs = MEASUREMENTS
    outputs = FEEDBACK
    states = FEEDBACK
    Params = ExternalParams
    python_update = True
    output_kernel = baseline_output        # copies the held commands

    def __init__(self, name, controller, rate=1, initial_torque_n_m=0.0, initial_pitch_rad=0.0):
        super().__init__(name, ExternalParams(), rate)
        object.__setattr__(self, "controller", controller)
        object.__setattr__(self, "_x0", (float(initial_torque_n_m), float(initial_pitch_rad)))
        object.__setattr__(self, "_state", {"started": False, "last_t": 0.0, "last_u": None})

    def initial_state(self) -> np.ndarray:
        return _initial_commands(*self._x0, N_CMD)

    def py_update(self, t: float, dt: float, x: np.ndarray, u: np.ndarray) -> None:
        st = self._state
        if not st["started"]:
            cmd = self.controller.start(t, u)
            st["started"] = True
            x[:] = cmd
        else:
            self.controller.step(t, u, out=x)       # commands straight into the held state
        st["last_t"] = t
        st["last_u"] = u

    @property
    def call_time_s(self) -> float:
        return float(getattr(self.controller, "call_time_s", 0.0))

    def finish(self) -> None:
        st = self._state
        if st["started"] and st["last_u"] is not None:
            self.controller.finish(st["last_t"], st["last_u"])

    def close(self) -> None:
        self.controller.close()

"""The converter's trip relay: the status signal a tripped converter sends the turbine controller.

A power converter that trips (over-current, DC-link fault, cooling, an internal
error) blocks its switches and reports the trip on a status contact.  The generator
then makes no torque: the torque lag's converter current decays to zero (reduced
model, :mod:`.torque_lag`), or the DFIG loses its excitation and grid connection
(:mod:`.dfig`, where the plant models the trip as the loss of the converter's grid).
Only the status signal tells the turbine's safety logic why: the supervisor answers
it with an emergency stop (trip code 8, :mod:`wtsim.control.supervisor`), since the
rotor must then be stopped by pitch alone.

Output ``converter_fault`` (0 / 1): 1 from the scenario fault's time ``trip_at_s`` on
(``converter_trip``; never without one).  No state, no inputs.
"""
from __future__ import annotations

import numpy as np
from numba import njit
from pydantic import Field

from wtsim.external.grid import T_EPS
from wtsim.sim.block import Block, Params, Signal

__all__ = ["ConverterStatusParams", "ConverterStatus"]


class ConverterStatusParams(Params):
    trip_at_s: float = Field(float("inf"), ge=0, description="fault: the converter trips at [s] (inf: never)")


@njit(cache=True)
def converter_status_output(t, x, u, y, p):
    y[0] = 1.0 if t >= p[0] - T_EPS else 0.0    # event times resolved as the grid's (t = k dt)


class ConverterStatus(Block):
    """Trip status of the power converter (the relay contact to the turbine controller)."""

    outputs = (Signal("converter_fault", "-", 1, "1: the converter has tripped"),)
    Params = ConverterStatusParams
    output_kernel = converter_status_output

    def pack_params(self) -> np.ndarray:
        return np.array([self.params.trip_at_s])

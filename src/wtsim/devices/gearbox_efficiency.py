"""Gearbox loss at a constant efficiency, reduced: ElastoDyn's ``GBoxEff``.

Without the devices, the gearbox is ElastoDyn's: a constant efficiency eta on the torque
the shaft passes to the generator (Jonkman & Buhl, FAST User's Guide, NREL/EL-500-38230,
"GBoxEff"; ElastoDyn's ``GBoxEffFac``).  With power flowing to the generator the HSS
receives eta Q_s / N; driven from the generator (motoring) it must deliver Q_s / (eta N).
As the gearbox loss torque of the drive trains (LSS side, in the sense of rotation;
their HSS torque is (Q_s - Q_loss) / N)::

    Q_loss = (1 - eta) Q_s          (Q_s Omega_r >= 0)
    Q_loss = (1 - 1 / eta) Q_s      (otherwise)

A 100 % gearbox (the NREL 5-MW deck) gives Q_loss = 0.  The report's gearbox with its
load-dependent losses (``devices/gearbox.py``, eqs 3.13-3.19) replaces it with
``--devices``.
"""
from __future__ import annotations

import numpy as np
from numba import njit
from pydantic import Field

from wtsim.sim.block import Block, Params, Signal


class GearboxEfficiencyParams(Params):
    efficiency: float = Field(gt=0.5, le=1.0, description="ElastoDyn GBoxEff [-]")


@njit(cache=True)
def gearbox_efficiency_output(t, x, u, y, p):
    eta = p[0]
    qs = u[0]
    if qs * u[1] >= 0.0:
        y[0] = (1.0 - eta) * qs
    else:
        y[0] = (1.0 - 1.0 / eta) * qs


@njit(cache=True)
def gearbox_efficiency_update(t, dt, x, u, p):
    pass


class GearboxEfficiency(Block):
    """Constant-efficiency gearbox loss torque from the shaft torque."""

    inputs = (Signal("lss_torque_n_m", "N*m", 1, "low-speed shaft torque"),
              Signal("rotor_speed_rad_s", "rad/s", 1, "rotor (LSS) speed"))
    outputs = (Signal("gbx_loss_torque_n_m", "N*m", 1, "gearbox loss torque, LSS side, in the sense of rotation"),)
    states = ()
    feedthrough = frozenset({"lss_torque_n_m", "rotor_speed_rad_s"})
    Params = GearboxEfficiencyParams
    output_kernel = gearbox_efficiency_output
    update_kernel = gearbox_efficiency_update

    def pack_params(self) -> np.ndarray:
        return np.array([self.params.efficiency])

    def initial_state(self) -> np.ndarray:
        return np.zeros(0)

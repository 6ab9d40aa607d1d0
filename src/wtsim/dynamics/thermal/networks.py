"""The nacelle interior air: the simplest thermal network (report 2.2 "heat transfer",
4.4), heated by the heat the devices release and ventilated to ambient.

The network builder and its compiled step kernels are the library
:mod:`wtsim.numerics.thermal_network` (shared with the device blocks' heat exchanger
and radiator and the thermal blocks of the gearbox, generator and brake disc).

References: report sections 2.2 and 4.4; F.P. Incropera, D.P. DeWitt, "Fundamentals
of Heat and Mass Transfer", ch. 5 (lumped capacitance).
"""
from __future__ import annotations

import numpy as np
from numba import njit
from pydantic import Field

from wtsim.devices.params import NacelleThermalSpec
from wtsim.numerics.thermal_network import BuiltNetwork, ThermalNetwork, network_state_size, network_update
from wtsim.sim.block import Block, Params, Signal

# --------------------------------------------------------------------------- nacelle interior


def nacelle_network(spec: NacelleThermalSpec) -> BuiltNetwork:
    """C dtheta/dt = Q_in - G (theta - theta_amb), G = Q_rat / dtheta_rat."""
    g = spec.rated_heat_w / spec.rated_temp_rise_k
    net = ThermalNetwork(["nacelle"], ["ambient", "heat"], outputs=["vent"])
    net.capacity_of("nacelle", spec.capacity_j_k)
    net.conductance("nacelle", "ambient", g)
    net.heat("nacelle", {"heat": 1.0})
    net.output("vent", {"nacelle": g, "ambient": -g})
    return net.build()


class NacelleThermalParams(Params):
    spec: NacelleThermalSpec
    step_s: float = Field(gt=0, description="block step the build-time discretisation is for [s]")
    initial_temp_k: float = Field(gt=200, lt=400, description="initial nacelle temperature [K]")


@njit(cache=True)
def nacelle_update(t, dt, x, u, p):
    # u: ambient, then the heat sources (summed)
    v = np.empty(2)
    v[0] = u[0]
    v[1] = 0.0
    for i in range(1, u.shape[0]):
        v[1] += u[i]
    network_update(x, dt, v, np.zeros(0), p)


@njit(cache=True)
def nacelle_output(t, x, u, y, p):
    y[0] = x[0]


class NacelleThermal(Block):
    """Nacelle interior air temperature, heated by the devices' released heat."""

    inputs = (
        Signal("ambient_temp_k", "K", 1, "outside air temperature"),
        Signal("gbx_heat_to_nacelle_w", "W", 1, "gearbox housing and bearings to the nacelle"),
        Signal("gen_heat_to_nacelle_w", "W", 1, "generator housing, bearings and ventilation air"),
        Signal("brake_heat_to_nacelle_w", "W", 1, "brake disc to the nacelle"),
        Signal("hex_heat_loss_w", "W", 1, "gearbox heat-exchanger leakage"),
        Signal("gbx_oil_pump_loss_w", "W", 1, "gearbox oil pump drive losses"),
        Signal("gen_water_pump_loss_w", "W", 1, "generator water pump drive losses"),
    )
    outputs = (Signal("nacelle_temp_k", "K", 1, "nacelle interior air temperature"),)
    Params = NacelleThermalParams
    output_kernel = nacelle_output
    update_kernel = nacelle_update

    @property
    def network(self) -> BuiltNetwork:
        return nacelle_network(self.params.spec)

    @property
    def states(self):
        return (Signal("nacelle_temp_k", "K", 1, "nacelle temperature"),
                Signal("discretisation_cache", "-", network_state_size(1, 2, 0) - 1, "Phi, Gamma"))

    def n_states(self) -> int:
        return network_state_size(1, 2, 0)

    def pack_params(self) -> np.ndarray:
        return self.network.pack(self.params.step_s * self.rate)

    def initial_state(self) -> np.ndarray:
        return self.network.initial_state([self.params.initial_temp_k], self.params.step_s * self.rate, [])

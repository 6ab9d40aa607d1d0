"""Gearbox thermic model: five storages (report 4.4, gearbox system, eqs 4.38-4.45).

Storages: mesh m, oil mixture o (the sump), housing h, slow-shaft bearing ssb,
fast-shaft bearing fsb; surrounding s = nacelle interior::

    C_m   dtheta_m/dt   = Q_m,loss - Q_mo                                              (4.38)
    C_o   dtheta_o/dt   = Q_mo - Q_oh - Q_phio + Q_ssb,o + Q_fsb,o
    C_h   dtheta_h/dt   = Q_oh - Q_hs + Q_ssb,h + Q_fsb,h
    C_ssb dtheta_ssb/dt = Q_ssb,loss - Q_ssb,o - Q_ssb,h - Q_ssb,s   (fsb alike)
    Q_mo = G_mo (theta_m - theta_o), Q_oh = G_oh (theta_o - theta_h),
    Q_hs = G_hs (theta_h - theta_s), Q_b,x = G_b,x (theta_b - theta_x)                 (4.39-4.41)
    Q_phio = W_oil (theta_o - theta_oil,in),  W_oil = rho c phi_oil

The transcription of eq 4.38 omits the bearing-to-oil and bearing-to-housing
heat in the oil and housing balances although the bearing equations subtract
it; they are added so that the network conserves energy.  The oil flow heat is
a flow term with the capacity rate W_oil from the circulation model.

Parameters from the rated equilibrium (4.42-4.44): with the rated losses from the
gearbox loss model (:func:`wtsim.devices.gearbox.derive_gearbox_losses` at rated
torque and speed), the rated oil flow and inlet temperature and the rated
temperatures,
G_mo = Q_m / (theta_m - theta_o), Q_oh = Q_m + Q_ssb,o + Q_fsb,o - Q_phio,
G_oh = Q_oh / (theta_o - theta_h), G_hs = (Q_oh + Q_ssb,h + Q_fsb,h) / (theta_h - theta_s),
G_b,x = f_b,x Q_b,loss / (theta_b - theta_x) with f_b,s = 1 - f_b,o - f_b,h.
(The printed 4.43 drops the bearing terms, consistent with its 4.38.)
Capacities C = c m (4.45).  Held at rated losses, flow and boundary
temperatures the network settles exactly to the rated temperatures.

References: report 4.4 (gearbox); ISO/TR 14179-2 (thermal capacity of gear
units: heat dissipation through housing and oil).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit
from pydantic import Field

from wtsim.devices.gearbox import derive_gearbox_losses, gearbox_losses
from wtsim.devices.params import FluidSpec, GearboxLossSpec, GearboxThermalSpec
from wtsim.numerics.thermal_network import BuiltNetwork, ThermalNetwork, network_block_update, network_state_size
from wtsim.sim.block import Block, Params, Signal

NODES = ["mesh", "oil", "housing", "ssb", "fsb"]
INPUTS = ["q_mesh", "q_ssb", "q_fsb", "oil_in", "surrounding"]
COEFS = ["oil_rate"]
OUTPUTS = ["to_surrounding", "oil_heat"]


@dataclass(frozen=True)
class GearboxThermalConstants:
    network: BuiltNetwork
    rated_inputs: np.ndarray       # v at rated
    rated_coefs: np.ndarray        # w at rated
    rated_temps_k: np.ndarray      # theta at rated (what the network was parameterised from)
    conductances_w_k: dict


def derive_gearbox_thermal(spec: GearboxThermalSpec, losses: GearboxLossSpec, oil: FluidSpec,
                           rated_oil_flow_m3_s: float) -> GearboxThermalConstants:
    """Eqs 4.42-4.45 from the rated losses, flow and temperatures."""
    lc = derive_gearbox_losses(losses)
    out = np.zeros(6)
    gearbox_losses(lc.omega_rat, lc.t_rat, lc.array(), out)
    q_m, q_ssb, q_fsb = out[1], out[2], out[3]
    w = oil.density_kg_m3 * oil.specific_heat_j_kg_k * rated_oil_flow_m3_s
    tm, to, th = spec.rated_mesh_temp_k, spec.rated_oil_temp_k, spec.rated_housing_temp_k
    tb = {"ssb": spec.rated_ssb_temp_k, "fsb": spec.rated_fsb_temp_k}
    ts, tin = spec.rated_surrounding_temp_k, spec.rated_oil_in_temp_k
    qb = {"ssb": q_ssb, "fsb": q_fsb}
    frac = {b: {"oil": getattr(spec, f"{b}_to_oil_fraction"), "housing": getattr(spec, f"{b}_to_housing_fraction")}
            for b in ("ssb", "fsb")}
    for b in frac:
        frac[b]["surrounding"] = 1.0 - frac[b]["oil"] - frac[b]["housing"]
    temp = {"oil": to, "housing": th, "surrounding": ts}

    def cond(q, dt, what):
        if q == 0:
            return 0.0
        if not dt > 0:
            raise ValueError(f"gearbox thermal: {what} needs a positive rated temperature difference, got {dt:.3f} K")
        g = q / dt
        return g

    g = {"mo": cond(q_m, tm - to, "mesh -> oil")}
    q_phio = w * (to - tin)
    gb = {}
    for b in ("ssb", "fsb"):
        for x in ("oil", "housing", "surrounding"):
            gb[(b, x)] = cond(frac[b][x] * qb[b], tb[b] - temp[x], f"{b} -> {x}")
    q_oh = q_m + frac["ssb"]["oil"] * q_ssb + frac["fsb"]["oil"] * q_fsb - q_phio
    if not q_oh > 0:
        raise ValueError(f"gearbox thermal: the rated oil flow removes more heat ({q_phio:.0f} W) than the "
                         "mesh and bearings give the oil; raise the rated oil inlet temperature")
    g["oh"] = cond(q_oh, to - th, "oil -> housing")
    q_hs = q_oh + frac["ssb"]["housing"] * q_ssb + frac["fsb"]["housing"] * q_fsb
    g["hs"] = cond(q_hs, th - ts, "housing -> surrounding")

    net = ThermalNetwork(NODES, INPUTS, COEFS, OUTPUTS)
    for node in NODES:
        ms = getattr(spec, node)
        net.capacity_of(node, ms.mass_kg * ms.specific_heat_j_kg_k)                  # (4.45)
    net.heat("mesh", {"q_mesh": 1.0})
    net.heat("ssb", {"q_ssb": 1.0})
    net.heat("fsb", {"q_fsb": 1.0})
    net.conductance("mesh", "oil", g["mo"])
    net.conductance("oil", "housing", g["oh"])
    hs = net.conductance("housing", "surrounding", g["hs"])
    to_s = dict(hs)
    for (b, x), gg in gb.items():
        t = net.conductance(b, x, gg)
        if x == "surrounding":
            for k, v in t.items():
                to_s[k] = to_s.get(k, 0.0) + v
    net.heat("oil", {"oil": -1.0, "oil_in": 1.0}, coef="oil_rate")
    net.output("to_surrounding", to_s)
    net.output("oil_heat", {"oil": 1.0, "oil_in": -1.0}, coef="oil_rate")
    g_all = dict(g)
    g_all.update({f"{b}_{x}": v for (b, x), v in gb.items()})
    return GearboxThermalConstants(net.build(), np.array([q_m, q_ssb, q_fsb, tin, ts]), np.array([w]),
                                   np.array([tm, to, th, tb["ssb"], tb["fsb"]]), g_all)


class GearboxThermalParams(Params):
    spec: GearboxThermalSpec
    losses: GearboxLossSpec
    oil: FluidSpec
    rated_oil_flow_m3_s: float = Field(gt=0, description="rated oil flow of the circulation [m^3/s]")
    step_s: float = Field(gt=0, description="base step [s]")


_NS = network_state_size(5, 5, 1)


@njit(cache=True)
def gearbox_thermal_update(t, dt, x, u, p):
    v = np.empty(5)
    v[0] = u[0]
    v[1] = u[1]
    v[2] = u[2]
    v[3] = u[4]
    v[4] = u[5]
    w = np.empty(1)
    w[0] = u[3]
    network_block_update(x, dt, v, w, p)


@njit(cache=True)
def gearbox_thermal_output(t, x, u, y, p):
    for i in range(5):
        y[i] = x[i]
    y[5] = x[_NS]
    y[6] = x[_NS + 1]


class GearboxThermal(Block):
    """Temperatures of mesh, oil, housing and bearings (eqs 4.38-4.45)."""

    inputs = (
        Signal("gbx_mesh_loss_w", "W", 1, "mesh power loss"),
        Signal("gbx_ssb_loss_w", "W", 1, "slow-shaft bearing loss"),
        Signal("gbx_fsb_loss_w", "W", 1, "fast-shaft bearing loss"),
        Signal("gbx_oil_capacity_rate_w_k", "W/K", 1, "oil flow rho c phi"),
        Signal("gbx_oil_inlet_temp_k", "K", 1, "oil inlet temperature"),
        Signal("nacelle_temp_k", "K", 1, "nacelle interior temperature"),
    )
    outputs = (
        Signal("gbx_mesh_temp_k", "K", 1, "gear mesh temperature"),
        Signal("gbx_oil_sump_temp_k", "K", 1, "oil mixture (sump) temperature"),
        Signal("gbx_housing_temp_k", "K", 1, "gearbox housing temperature"),
        Signal("gbx_ssb_temp_k", "K", 1, "slow-shaft bearing temperature"),
        Signal("gbx_fsb_temp_k", "K", 1, "fast-shaft bearing temperature"),
        Signal("gbx_heat_to_nacelle_w", "W", 1, "heat from housing and bearings to the nacelle"),
        Signal("gbx_oil_heat_w", "W", 1, "heat carried off by the oil flow"),
    )
    Params = GearboxThermalParams
    output_kernel = gearbox_thermal_output
    update_kernel = gearbox_thermal_update

    @property
    def constants(self) -> GearboxThermalConstants:
        s = self.params
        return derive_gearbox_thermal(s.spec, s.losses, s.oil, s.rated_oil_flow_m3_s)

    @property
    def states(self):
        return (Signal("temperatures_k", "K", 5), Signal("cache", "-", _NS - 5),
                Signal("heat_outputs_w", "W", 2))

    def n_states(self) -> int:
        return _NS + 2

    def pack_params(self) -> np.ndarray:
        return self.constants.network.pack(self.params.step_s * self.rate)

    def initial_state(self) -> np.ndarray:
        c = self.constants
        t0 = self.params.spec.initial_temp_k or self.params.spec.rated_surrounding_temp_k
        th = np.full(5, t0)
        x = c.network.initial_state(th, self.params.step_s * self.rate, c.rated_coefs)
        v0 = c.rated_inputs.copy()
        v0[:3] = 0.0
        v0[3:] = t0
        return np.concatenate([x, c.network.heat_outputs(th, v0, c.rated_coefs)])

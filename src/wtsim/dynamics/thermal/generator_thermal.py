"""Generator thermic model: stator and rotor per phase section, air gap, cooling
water, housing and bearings (report 4.4, generator system, eqs 4.46-4.59).

Storages (17): rotor copper RCu_i and iron RFe_i, stator copper SCu_i and iron
SFe_i for the phase sections i = 1..3; air gap A (outlet temperature theta_Ay);
housing H; front and rear bearings Bfs, Brs; cooling water W (outlet theta_Wy).
Surrounding (sur) = nacelle interior, which is also the air-gap inlet theta_Au::

    C_RCu,i dtheta/dt = Q_RCu,i,loss - Q_RCuFe,i                                    (4.46)
    C_RFe,i dtheta/dt = Q_RCuFe,i - Q_RFeA,i - sum_j Q_RFe,ij
    C_SCu,i dtheta/dt = Q_SCu,i,loss - Q_SCuFe,i                                    (4.47)
    C_SFe,i dtheta/dt = Q_SCuFe,i - Q_SFeA,i - sum_j Q_SFe,ij - Q_SFeH,i - Q_SFeW,i
    C_A  dtheta_Ay/dt = sum_i (Q_SFeA,i + Q_RFeA,i) - Q_ASur                        (4.48)
    C_H  dtheta_H/dt  = sum_i Q_SFeH,i + Q_BfsH + Q_BrsH - Q_HSur
    C_B  dtheta_B/dt  = Q_B,loss - Q_BH - Q_BSur          (B = Bfs, Brs)
    C_W  dtheta_Wy/dt = sum_i Q_SFeW,i - Q_Wphi,  Q_Wphi = W_w (theta_Wy - theta_Wu)
    Q_xFeA,i = G_xFeA,i (theta_xFe,i - theta_A),  theta_A = (theta_Ay + theta_Au)/2   (4.49, 4.50)
    Q_ASur   = K_ASur Omega_g (theta_Ay - theta_Au)        air-gap self-ventilation

(The transcription of the housing equation 4.48 omits the loss to the
surrounding Q_HSur, which eq 4.49 defines; it is included.  Per-section air-gap
exchange with the mean air temperature is equivalent to the printed mean-iron form.)

Parameters from the rated equilibrium (4.51-4.58), all rated temperatures known:
G_RCuFe,i = Q_RCu,i / (theta_RCu - theta_RFe); G_RFe,ij = f_RFe Q_RCu,i / 2 per K;
G_RFeA = sum Q_RCu / (theta_RFe - theta_A); the stator in the same way with
Q_SFeA,i = f Q_SCu,i, Q_SFeW,i = W_w,rat (theta_Wy - theta_Wu) / 3,
Q_SFeH,i = Q_SCu,i - Q_SFeA,i - Q_SFeW,i; G_ASur = (Q_SFeA + Q_RFeA)/(theta_Ay - theta_Au),
K_ASur = G_ASur / Omega_rat; bearings with the housing fraction f_BH,
G_BH = f Q_B / (theta_B - theta_H), G_BSur = (1 - f) Q_B / (theta_B - theta_sur);
G_HSur = (Q_SFeH + Q_BfsH + Q_BrsH) / (theta_H - theta_sur).  Capacities C = c m
(4.59; the copper and iron masses given for all three phases are split equally).
The rated losses come from the generator loss model
(:func:`wtsim.devices.generator_cooling.generator_rated_losses`), so the network
held at rated losses, flow and speed settles exactly at the rated temperatures.

References: report 4.4 (generator); J. Pyrhonen, T. Jokinen, V. Hrabovcova,
"Design of Rotating Electrical Machines", 2nd ed., 2014, ch. 10 (heat transfer,
thermal networks of electrical machines).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit
from pydantic import Field

from wtsim.devices.generator_cooling import GeneratorRatedLosses, generator_rated_losses
from wtsim.devices.params import FluidSpec, GeneratorLossSpec, GeneratorThermalSpec
from wtsim.numerics.thermal_network import BuiltNetwork, ThermalNetwork, network_block_update, network_state_size
from wtsim.sim.block import Block, Params, Signal

PH = (1, 2, 3)
NODES = ([f"rcu{i}" for i in PH] + [f"rfe{i}" for i in PH] + [f"scu{i}" for i in PH]
         + [f"sfe{i}" for i in PH] + ["air", "housing", "bfs", "brs", "water"])
INPUTS = [f"q_scu{i}" for i in PH] + [f"q_rcu{i}" for i in PH] + ["q_bfs", "q_brs", "water_in", "sur"]
COEFS = ["water_rate", "gen_speed"]
OUTPUTS = ["to_surrounding", "water_heat"]
N_NODES, N_INPUTS = len(NODES), len(INPUTS)


@dataclass(frozen=True)
class GeneratorThermalConstants:
    network: BuiltNetwork
    rated_inputs: np.ndarray
    rated_coefs: np.ndarray
    rated_temps_k: np.ndarray
    conductances_w_k: dict


def _g(q, dt, what):
    if q == 0:
        return 0.0
    if not dt > 0:
        raise ValueError(f"generator thermal: {what} needs a positive rated temperature difference, "
                         f"got {dt:.3f} K")
    return q / dt


def derive_generator_thermal(spec: GeneratorThermalSpec, rated: GeneratorRatedLosses,
                             water: FluidSpec, rated_water_flow_m3_s: float) -> GeneratorThermalConstants:
    """Eqs 4.51-4.59 from the rated losses, water flow, speed and temperatures."""
    s = spec
    q_s, q_r = rated.stator_cu_per_phase_w, rated.rotor_cu_per_phase_w
    ta = 0.5 * (s.rated_air_out_temp_k + s.rated_surrounding_temp_k)
    w = water.density_kg_m3 * water.specific_heat_j_kg_k * rated_water_flow_m3_s
    g = {}
    g["rcufe"] = _g(q_r, s.rated_rotor_cu_temp_k - s.rated_rotor_fe_temp_k, "rotor Cu -> Fe")
    g["rfe_ij"] = 0.5 * s.rotor_section_coupling * q_r
    g["rfea"] = _g(3 * q_r, s.rated_rotor_fe_temp_k - ta, "rotor Fe -> air gap")
    g["scufe"] = _g(q_s, s.rated_stator_cu_temp_k - s.rated_stator_fe_temp_k, "stator Cu -> Fe")
    g["sfe_ij"] = 0.5 * s.stator_section_coupling * q_s
    q_sfea = s.stator_to_air_fraction * q_s
    q_sfew = w * (s.rated_water_out_temp_k - s.rated_water_in_temp_k) / 3.0
    q_sfeh = q_s - q_sfea - q_sfew
    if not q_sfeh > 0 or not q_sfew > 0:
        raise ValueError(f"generator thermal: the rated water heat {3 * q_sfew:.0f} W and air-gap heat "
                         f"{3 * q_sfea:.0f} W leave {3 * q_sfeh:.0f} W for the housing (must be > 0)")
    g["sfeh"] = _g(3 * q_sfeh, s.rated_stator_fe_temp_k - s.rated_housing_temp_k, "stator -> housing")
    g["sfew"] = _g(3 * q_sfew, s.rated_stator_fe_temp_k - s.rated_water_out_temp_k, "stator -> water")
    g["sfea"] = _g(3 * q_sfea, s.rated_stator_fe_temp_k - ta, "stator -> air gap")
    q_asur = 3 * (q_sfea + q_r)
    g_asur = _g(q_asur, s.rated_air_out_temp_k - s.rated_surrounding_temp_k, "air-gap ventilation")
    k_asur = g_asur / rated.speed_rad_s
    bear = {}
    for b, q, f, tb in (("bfs", rated.front_bearing_w, s.front_bearing_to_housing_fraction, s.rated_front_bearing_temp_k),
                        ("brs", rated.rear_bearing_w, s.rear_bearing_to_housing_fraction, s.rated_rear_bearing_temp_k)):
        bear[b] = (_g(f * q, tb - s.rated_housing_temp_k, f"{b} -> housing"),
                   _g((1 - f) * q, tb - s.rated_surrounding_temp_k, f"{b} -> surrounding"), f * q)
    q_hsur = 3 * q_sfeh + bear["bfs"][2] + bear["brs"][2]
    g["hsur"] = _g(q_hsur, s.rated_housing_temp_k - s.rated_surrounding_temp_k, "housing -> surrounding")

    net = ThermalNetwork(NODES, INPUTS, COEFS, OUTPUTS)
    for name, ms, k in (("rcu", s.rotor_cu, 3), ("rfe", s.rotor_fe, 3), ("scu", s.stator_cu, 3),
                        ("sfe", s.stator_fe, 3)):
        for i in PH:
            net.capacity_of(f"{name}{i}", ms.mass_kg * ms.specific_heat_j_kg_k / k)
    for name, ms in (("air", s.air), ("housing", s.housing), ("bfs", s.front_bearing),
                     ("brs", s.rear_bearing), ("water", s.water)):
        net.capacity_of(name, ms.mass_kg * ms.specific_heat_j_kg_k)
    for i in PH:
        net.heat(f"rcu{i}", {f"q_rcu{i}": 1.0})
        net.heat(f"scu{i}", {f"q_scu{i}": 1.0})
        net.conductance(f"rcu{i}", f"rfe{i}", g["rcufe"])
        net.conductance(f"scu{i}", f"sfe{i}", g["scufe"])
        net.conductance(f"rfe{i}", "air", g["rfea"] / 3, mean_b="sur")
        net.conductance(f"sfe{i}", "air", g["sfea"] / 3, mean_b="sur")
        net.conductance(f"sfe{i}", "housing", g["sfeh"] / 3)
        net.conductance(f"sfe{i}", "water", g["sfew"] / 3)
    for i, j in ((1, 2), (1, 3), (2, 3)):
        net.conductance(f"rfe{i}", f"rfe{j}", g["rfe_ij"])
        net.conductance(f"sfe{i}", f"sfe{j}", g["sfe_ij"])
    t_vent = net.conductance("air", "sur", k_asur, coef="gen_speed")
    t_h = net.conductance("housing", "sur", g["hsur"])
    to_sur = dict(t_h)
    for b in ("bfs", "brs"):
        net.heat(b, {f"q_{b}": 1.0})
        net.conductance(b, "housing", bear[b][0])
        t_b = net.conductance(b, "sur", bear[b][1])
        for k, v in t_b.items():
            to_sur[k] = to_sur.get(k, 0.0) + v
    net.heat("water", {"water_in": 1.0, "water": -1.0}, coef="water_rate")
    net.output("to_surrounding", to_sur)
    net.output("to_surrounding", t_vent, coef="gen_speed")
    net.output("water_heat", {"water": 1.0, "water_in": -1.0}, coef="water_rate")

    v = np.array([q_s] * 3 + [q_r] * 3 + [rated.front_bearing_w, rated.rear_bearing_w,
                                          s.rated_water_in_temp_k, s.rated_surrounding_temp_k])
    temps = np.array([s.rated_rotor_cu_temp_k] * 3 + [s.rated_rotor_fe_temp_k] * 3
                     + [s.rated_stator_cu_temp_k] * 3 + [s.rated_stator_fe_temp_k] * 3
                     + [s.rated_air_out_temp_k, s.rated_housing_temp_k, s.rated_front_bearing_temp_k,
                        s.rated_rear_bearing_temp_k, s.rated_water_out_temp_k])
    g.update({"asur_per_speed": k_asur, "bfsh": bear["bfs"][0], "bfssur": bear["bfs"][1],
              "brsh": bear["brs"][0], "brssur": bear["brs"][1]})
    return GeneratorThermalConstants(net.build(), v, np.array([w, rated.speed_rad_s]), temps, g)


class GeneratorThermalParams(Params):
    spec: GeneratorThermalSpec
    losses: GeneratorLossSpec
    water: FluidSpec
    rated_water_flow_m3_s: float = Field(gt=0, description="rated cooling-water flow [m^3/s]")
    step_s: float = Field(gt=0, description="base step [s]")


_NS = network_state_size(N_NODES, N_INPUTS, 2)


@njit(cache=True)
def generator_thermal_update(t, dt, x, u, p):
    # u: q_scu[3], q_rcu[3], q_bf, q_br, water rate, water in, gen speed, nacelle
    v = np.empty(10)
    for i in range(8):
        v[i] = u[i]
    v[8] = u[9]
    v[9] = u[11]
    w = np.empty(2)
    w[0] = u[8]
    w[1] = abs(u[10])
    network_block_update(x, dt, v, w, p)


@njit(cache=True)
def generator_thermal_output(t, x, u, y, p):
    for i in range(3):
        y[i] = x[6 + i]          # stator copper
        y[3 + i] = x[i]          # rotor copper
        y[6 + i] = x[9 + i]      # stator iron
    y[9] = x[12]                 # air-gap outlet
    y[10] = x[13]                # housing
    y[11] = x[14]
    y[12] = x[15]
    y[13] = x[16]                # water outlet
    y[14] = x[_NS]
    y[15] = x[_NS + 1]


class GeneratorThermal(Block):
    """Winding, iron, air-gap, housing, bearing and water temperatures (4.46-4.59)."""

    inputs = (
        Signal("gen_stator_cu_loss_w", "W", 3, "stator copper loss per phase"),
        Signal("gen_rotor_cu_loss_w", "W", 3, "rotor copper loss per phase"),
        Signal("gen_front_bearing_loss_w", "W", 1, "front bearing loss"),
        Signal("gen_rear_bearing_loss_w", "W", 1, "rear bearing loss"),
        Signal("gen_water_capacity_rate_w_k", "W/K", 1, "cooling water rho c phi"),
        Signal("hex_water_out_temp_k", "K", 1, "cooling water inlet (HEX water outlet)"),
        Signal("gen_speed_rad_s", "rad/s", 1, "generator speed (air-gap ventilation)"),
        Signal("nacelle_temp_k", "K", 1, "nacelle interior (surrounding and air inlet)"),
    )
    outputs = (
        Signal("gen_stator_winding_temp_k", "K", 3, "stator winding temperature per phase"),
        Signal("gen_rotor_winding_temp_k", "K", 3, "rotor winding temperature per phase"),
        Signal("gen_stator_iron_temp_k", "K", 3, "stator iron temperature per phase section"),
        Signal("gen_air_gap_temp_k", "K", 1, "air-gap outlet air temperature"),
        Signal("gen_housing_temp_k", "K", 1, "generator housing temperature"),
        Signal("gen_front_bearing_temp_k", "K", 1, "front (drive-end) bearing temperature"),
        Signal("gen_rear_bearing_temp_k", "K", 1, "rear bearing temperature"),
        Signal("gen_water_out_temp_k", "K", 1, "cooling water outlet temperature"),
        Signal("gen_heat_to_nacelle_w", "W", 1, "housing, bearings and ventilation air to the nacelle"),
        Signal("gen_water_heat_w", "W", 1, "heat carried off by the cooling water"),
    )
    Params = GeneratorThermalParams
    output_kernel = generator_thermal_output
    update_kernel = generator_thermal_update

    @property
    def constants(self) -> GeneratorThermalConstants:
        s = self.params
        return derive_generator_thermal(s.spec, generator_rated_losses(s.losses), s.water,
                                        s.rated_water_flow_m3_s)

    @property
    def states(self):
        return (Signal("temperatures_k", "K", N_NODES), Signal("cache", "-", _NS - N_NODES),
                Signal("heat_outputs_w", "W", 2))

    def n_states(self) -> int:
        return _NS + 2

    def pack_params(self) -> np.ndarray:
        return self.constants.network.pack(self.params.step_s * self.rate)

    def initial_state(self) -> np.ndarray:
        c = self.constants
        t0 = self.params.spec.initial_temp_k or self.params.spec.rated_surrounding_temp_k
        th = np.full(N_NODES, t0)
        x = c.network.initial_state(th, self.params.step_s * self.rate, c.rated_coefs)
        v0 = np.zeros(N_INPUTS)
        v0[8:] = t0
        return np.concatenate([x, c.network.heat_outputs(th, v0, c.rated_coefs)])

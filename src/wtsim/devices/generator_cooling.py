"""Generator system (report section 3.3): losses, water pump drive, water
circulation and the roof radiator.

**Losses** (eqs 3.37-3.39)::

    Q_SCu,i = I_s,i^2 R_s^ph,  Q_RCu,i = I_r,i^2 R_r^ph        per phase i (3.37; the
                                 printed 3 I^2 R is the three-phase total)
    T_BrgF = C_BrgF Omega,  T_BrgR = C_BrgR Omega,  Q_Brg = T_Brg Omega
    T_vent = C_vent Omega |Omega| / Omega_rat                 (3.38, centrifugal)
    T_gen,loss = T_BrgF + T_BrgR + T_vent                      (to the drive train)

The windage (ventilation) loss heats no storage: it drives the air-gap air flow
(the generator thermal model's ventilation conductance K Omega).  Constants from
the rated efficiency (3.39): Q_loss,rat = Q_mech,rat (1 - eta_rat); the mechanical
part Q_mloss = Q_loss - Q_SCu,rat - Q_RCu,rat is split into the bearing fractions
and the ventilation rest, C_x = T_x,rat / Omega_rat.  Without an electrical model
the phase currents come from the electrical power, I_s = |P_el| / (3 U_ph cos phi),
and I_r = (I_r/I_s) I_s with a stated rotor/stator current ratio (an assumption,
replaced by the DFIG's dq currents when the electrical issue lands:
:func:`generator_losses_from_currents`).

**Water circulation** (eqs 3.40-3.44): a single-speed induction motor
(:mod:`~wtsim.devices.motor`) drives the centrifugal water pump
(:mod:`~wtsim.devices.pump`) into R_sys = R_hex + R_rad + R_gen with the large
capacity of the pressure holder (C = tau/R_sys,rat), pre-pressure leakage as in
:mod:`~wtsim.devices.hydraulics`.

**Roof radiator** (eqs 3.45-3.50): one storage (outlet temperature theta_1y),
charged by the water flow Q_1phi = W (theta_1u - theta_1y) and cooled to the
outside air, Q_1s = (G_1s + K_1s V_w,roof)(theta_1 - theta_s) on the mean water
temperature; from the rated equilibrium with the still-air (radiation and
natural convection) fraction f:
G_1s = f Q_rat / (theta_1 - theta_s),
K_1s = (1 - f) Q_rat / ((theta_1 - theta_s) V_w,roof,rat), C_1 = rho c V_1.  The roof
wind speed is the hub wind speed times a stated roof factor.

**Faults** (scenario files), each from a given time on (block parameters compared
with ``t`` in the kernels): *pump failure* (broken coupling: the pump stands still
and delivers no flow while its motor, commanded on, runs unloaded with its
no-load current) and *motor failure* (supply lost: no torque, no current; the
pump coasts down).  Without flow the pressure decays with the circuit's time
constant and the generator and the HEX are no longer cooled.

References: report 3.3; I. Boldea, "The Electric Generators Handbook: Variable
Speed Generators", 2nd ed., 2015, ch. 2-3 (DFIG losses and cooling).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit
from pydantic import Field

from wtsim.devices.hydraulics import CircuitConstants, circuit_pressure_step, derive_circuit
from wtsim.devices.motor import MOTOR_NP, MotorConstants, derive_motor, drive_speed_step, motor_operating_point
from wtsim.devices.params import FluidSpec, GeneratorCoolingSpec, GeneratorLossSpec, RadiatorSpec, SupplySpec
from wtsim.devices.pump import PUMP_NP, PumpConstants, derive_pump, pump_load_torque
from wtsim.numerics.thermal_network import BuiltNetwork, ThermalNetwork, network_block_update, network_state_size
from wtsim.sim.block import Block, Params, Signal

# --------------------------------------------------------------------------- losses


@dataclass(frozen=True)
class GeneratorLossConstants:
    r_s: float
    r_r: float
    u_phase_v: float
    cos_phi: float
    current_ratio: float
    c_brg_front: float
    c_brg_rear: float
    c_vent: float
    omega_rat: float
    rated_stator_current_a: float

    def array(self) -> np.ndarray:
        return np.array([self.r_s, self.r_r, self.u_phase_v, self.cos_phi, self.current_ratio,
                         self.c_brg_front, self.c_brg_rear, self.c_vent, self.omega_rat])


@dataclass(frozen=True)
class GeneratorRatedLosses:
    """Per-phase copper losses and bearing losses at rated (input of the thermal model)."""

    stator_cu_per_phase_w: float
    rotor_cu_per_phase_w: float
    front_bearing_w: float
    rear_bearing_w: float
    ventilation_w: float
    speed_rad_s: float


def derive_generator_losses(spec: GeneratorLossSpec) -> GeneratorLossConstants:
    """Eq 3.39 from the rated efficiency and the known resistances."""
    u_ph = spec.stator_voltage_v / np.sqrt(3.0)
    i_s = spec.rated_elec_power_w / (3.0 * u_ph * spec.stator_cos_phi)
    i_r = spec.rotor_stator_current_ratio * i_s
    q_cu = 3.0 * (i_s ** 2 * spec.stator_resistance_ohm + i_r ** 2 * spec.rotor_resistance_ohm)
    q_loss = spec.rated_mech_power_w * (1.0 - spec.rated_efficiency)
    q_mloss = q_loss - q_cu
    if not q_mloss > 0:
        raise ValueError(f"generator: rated copper losses {q_cu:.0f} W exceed the rated losses "
                         f"{q_loss:.0f} W of eta = {spec.rated_efficiency}")
    om = spec.rated_speed_rad_s
    t_f = q_mloss / om * spec.front_bearing_fraction
    t_r = q_mloss / om * spec.rear_bearing_fraction
    t_v = q_mloss / om - t_f - t_r
    return GeneratorLossConstants(spec.stator_resistance_ohm, spec.rotor_resistance_ohm, u_ph,
                                  spec.stator_cos_phi, spec.rotor_stator_current_ratio,
                                  t_f / om, t_r / om, t_v / om, om, i_s)


def generator_rated_losses(spec: GeneratorLossSpec) -> GeneratorRatedLosses:
    c = derive_generator_losses(spec)
    out = np.zeros(12)
    generator_losses(spec.rated_speed_rad_s, spec.rated_elec_power_w, c.array(), out)
    om = spec.rated_speed_rad_s
    return GeneratorRatedLosses(out[0], out[3], out[6], out[7], c.c_vent * om * om, om)


@njit(cache=True)
def generator_losses_from_currents(i_s1, i_s2, i_s3, i_r1, i_r2, i_r3, omega, p, out):
    """Eqs 3.37/3.38 from phase currents.  ``out`` = [Q_SCu 1..3, Q_RCu 1..3,
    Q_BrgF, Q_BrgR, T_loss (signed), I_s 1..3]."""
    rs, rr = p[0], p[1]
    out[0] = i_s1 * i_s1 * rs
    out[1] = i_s2 * i_s2 * rs
    out[2] = i_s3 * i_s3 * rs
    out[3] = i_r1 * i_r1 * rr
    out[4] = i_r2 * i_r2 * rr
    out[5] = i_r3 * i_r3 * rr
    cf, cr, cv, om_rat = p[5], p[6], p[7], p[8]
    out[6] = cf * omega * omega
    out[7] = cr * omega * omega
    out[8] = cf * omega + cr * omega + cv * omega * abs(omega) / om_rat
    out[9] = i_s1
    out[10] = i_s2
    out[11] = i_s3


@njit(cache=True)
def generator_losses(omega, p_el, p, out):
    """Losses with the phase currents from the electrical power (no electrical model)."""
    i_s = abs(p_el) / (3.0 * p[2] * p[3])
    i_r = p[4] * i_s
    generator_losses_from_currents(i_s, i_s, i_s, i_r, i_r, i_r, omega, p, out)


class GeneratorLossParams(Params):
    spec: GeneratorLossSpec


@njit(cache=True)
def generator_losses_output(t, x, u, y, p):
    generator_losses(u[0], u[1], p, y)


class GeneratorLosses(Block):
    """Copper, bearing and ventilation losses of the generator (eqs 3.37-3.39)."""

    inputs = (
        Signal("gen_speed_rad_s", "rad/s", 1, "generator speed"),
        Signal("elec_power_w", "W", 1, "electrical power (phase currents from power)"),
    )
    outputs = (
        Signal("gen_stator_cu_loss_w", "W", 3, "stator copper loss per phase"),
        Signal("gen_rotor_cu_loss_w", "W", 3, "rotor copper loss per phase"),
        Signal("gen_front_bearing_loss_w", "W", 1, "front bearing loss"),
        Signal("gen_rear_bearing_loss_w", "W", 1, "rear bearing loss"),
        Signal("gen_loss_torque_n_m", "N*m", 1, "generator mechanical loss torque (HSS), sign of rotation"),
        Signal("gen_stator_current_a", "A", 3, "stator phase currents (rms)"),
    )
    feedthrough = frozenset({"gen_speed_rad_s", "elec_power_w"})
    Params = GeneratorLossParams
    output_kernel = generator_losses_output

    def pack_params(self) -> np.ndarray:
        return derive_generator_losses(self.params.spec).array()


# --------------------------------------------------------------------------- radiator (3.45-3.50)


@dataclass(frozen=True)
class RadiatorConstants:
    network: BuiltNetwork
    g1s_w_k: float
    k1s_w_k_m_s: float
    rated_heat_w: float
    rated_inputs: np.ndarray
    rated_coefs: np.ndarray


def derive_radiator(spec: RadiatorSpec, water: FluidSpec, rated_flow_m3_s: float) -> RadiatorConstants:
    w = water.density_kg_m3 * water.specific_heat_j_kg_k * rated_flow_m3_s
    q = w * (spec.rated_in_temp_k - spec.rated_out_temp_k)
    dt = 0.5 * (spec.rated_in_temp_k + spec.rated_out_temp_k) - spec.rated_ambient_temp_k
    if not (q > 0 and dt > 0):
        raise ValueError("radiator: rated water must cool down and stay above the ambient")
    g1s = spec.still_air_fraction * q / dt                                               # (3.48)
    k1s = (1.0 - spec.still_air_fraction) * q / (dt * spec.rated_roof_wind_m_s)
    c1 = water.density_kg_m3 * water.specific_heat_j_kg_k * spec.water_volume_m3         # (3.49)
    net = ThermalNetwork(["radiator"], ["rad_in", "ambient"], ["water_rate", "roof_wind"], ["q_out"])
    net.capacity_of("radiator", c1)
    net.heat("radiator", {"rad_in": 1.0, "radiator": -1.0}, coef="water_rate")
    t1 = net.conductance("radiator", "ambient", g1s, mean_a="rad_in")
    t2 = net.conductance("radiator", "ambient", k1s, coef="roof_wind", mean_a="rad_in")
    net.output("q_out", t1)
    net.output("q_out", t2, coef="roof_wind")
    return RadiatorConstants(net.build(), g1s, k1s, q,
                             np.array([spec.rated_in_temp_k, spec.rated_ambient_temp_k]),
                             np.array([w, spec.rated_roof_wind_m_s]))


# --------------------------------------------------------------------------- water circuit block


@dataclass(frozen=True)
class WaterCircuitConstants:
    motor: MotorConstants
    pump: PumpConstants
    circuit: CircuitConstants
    r_hex: float
    r_rad: float
    r_gen: float
    inertia_kg_m2: float
    rate_per_flow: float


def derive_water_circuit(spec: GeneratorCoolingSpec, supply: SupplySpec) -> WaterCircuitConstants:
    """Eqs 3.42-3.44 with the pump drive (3.11, 3.12)."""
    m = derive_motor(spec.motor)
    pump = derive_pump(spec.pump, m, supply.voltage_v, supply.frequency_hz)
    circ = derive_circuit(spec.circuit, pump)
    r = circ.resistance_rat_pa_s_m3
    rh, rr = spec.hex_resistance_fraction * r, spec.radiator_resistance_fraction * r
    return WaterCircuitConstants(m, pump, circ, rh, rr, r - rh - rr,
                                 spec.motor.rotor_inertia_kg_m2 + spec.circuit.pipe_inertia_kg_m2,
                                 spec.water.density_kg_m3 * spec.water.specific_heat_j_kg_k)


(W_U, W_W, W_J, W_NSUB, W_R, W_C, W_LEAK, W_P0, W_RHOC, W_ROOF, W_PUMP_FAIL, W_MOTOR_FAIL) = range(12)
W_NS = 12
W_MOT = W_NS
W_PUMP = W_MOT + MOTOR_NP
W_RAD = W_PUMP + PUMP_NP
Y_OMEGA, Y_P = 0, 1
Y_RAD = 2
_RAD_NS = network_state_size(1, 2, 2)


@njit(cache=True)
def cooling_update(t, dt, x, u, p):
    on, th_in, th_amb, v_hub = u[0], u[1], u[2], u[3]
    if t >= p[W_MOTOR_FAIL]:             # fault: motor supply lost
        on = 0.0
    coupled = t < p[W_PUMP_FAIL]         # fault: pump coupling broken
    pump = p[W_PUMP:W_PUMP + PUMP_NP]
    mot = p[W_MOT:W_MOT + MOTOR_NP]
    n_sub = int(p[W_NSUB])
    h = dt / n_sub
    pr = x[Y_P]
    u_s = p[W_U] if on >= 0.5 else 0.0
    d = 1.0 if on >= 0.5 else 0.0
    for _ in range(n_sub):
        om = x[Y_OMEGA]
        tm = motor_operating_point(u_s, p[W_W], om, d, mot)[0]
        d_om = 1e-4 * pump[2]
        tm2 = motor_operating_point(u_s, p[W_W], om + d_om, d, mot)[0]
        tl, dtl = pump_load_torque(pr, om, pump) if coupled else (0.0, 0.0)
        x[Y_OMEGA] = drive_speed_step(om, h, tm, (tm2 - tm) / d_om, tl, dtl, p[W_J], on)
    om_pump = x[Y_OMEGA] if coupled else 0.0
    x[Y_P] = circuit_pressure_step(pr, dt, p[W_C], p[W_R], p[W_LEAK], p[W_P0], om_pump, pump)
    v = np.empty(2)
    v[0] = th_in
    v[1] = th_amb
    w = np.empty(2)
    w[0] = p[W_RHOC] * x[Y_P] / p[W_R]
    w[1] = p[W_ROOF] * abs(v_hub)
    network_block_update(x[Y_RAD:], dt, v, w, p[W_RAD:])


@njit(cache=True)
def cooling_output(t, x, u, y, p):
    on = u[0] if t < p[W_MOTOR_FAIL] else 0.0
    mot = p[W_MOT:W_MOT + MOTOR_NP]
    pump = p[W_PUMP:W_PUMP + PUMP_NP]
    om = x[Y_OMEGA] if t < p[W_PUMP_FAIL] else 0.0
    u_s = p[W_U] if on >= 0.5 else 0.0
    tq, cur, cphi, pe, loss = motor_operating_point(u_s, p[W_W], x[Y_OMEGA], 1.0 if on >= 0.5 else 0.0, mot)
    phi = x[Y_P] / p[W_R]
    y[0] = om
    y[1] = cur
    y[2] = loss + pump[3] * om * om
    y[3] = x[Y_P]
    y[4] = phi
    y[5] = p[W_RHOC] * phi
    y[6] = x[Y_RAD]
    y[7] = x[Y_RAD + _RAD_NS]


class GeneratorCoolingParams(Params):
    spec: GeneratorCoolingSpec
    supply: SupplySpec
    step_s: float = Field(gt=0, description="block step [s]")
    initial_temp_k: float = Field(gt=200, lt=450, description="initial radiator temperature [K]")
    initial_running: bool = True
    pump_failure_at_s: float = Field(float("inf"), ge=0, description="fault: water pump coupling broken from [s]")
    motor_failure_at_s: float = Field(float("inf"), ge=0, description="fault: water pump motor supply lost from [s]")


class GeneratorCooling(Block):
    """Water pump drive, water circulation and roof radiator (eqs 3.40-3.50)."""

    inputs = (
        Signal("gen_water_pump_on", "-", 1, "water pump contactor (0/1)"),
        Signal("gen_water_out_temp_k", "K", 1, "generator water outlet = radiator inlet"),
        Signal("ambient_temp_k", "K", 1, "outside air temperature"),
        Signal("hub_wind_speed_m_s", "m/s", 1, "hub-height wind speed (roof wind = factor x)"),
    )
    outputs = (
        Signal("gen_water_pump_speed_rad_s", "rad/s", 1, "water pump speed"),
        Signal("gen_water_pump_current_a", "A", 1, "water pump motor current"),
        Signal("gen_water_pump_loss_w", "W", 1, "water pump motor and drive losses"),
        Signal("gen_water_pressure_pa", "Pa", 1, "water pressure at the pump outlet"),
        Signal("gen_water_flow_m3_s", "m^3/s", 1, "cooling water flow"),
        Signal("gen_water_capacity_rate_w_k", "W/K", 1, "cooling water rho c phi"),
        Signal("radiator_out_temp_k", "K", 1, "radiator outlet water (to the gearbox HEX)"),
        Signal("radiator_heat_w", "W", 1, "heat released by the radiator to the outside"),
    )
    feedthrough = frozenset({"gen_water_pump_on"})
    Params = GeneratorCoolingParams
    output_kernel = cooling_output
    update_kernel = cooling_update

    @property
    def constants(self) -> WaterCircuitConstants:
        return derive_water_circuit(self.params.spec, self.params.supply)

    @property
    def radiator(self) -> RadiatorConstants:
        s = self.params.spec
        return derive_radiator(s.radiator, s.water, s.pump.rated_flow_m3_s)

    @property
    def states(self):
        return (Signal("gen_water_pump_speed_rad_s", "rad/s"), Signal("gen_water_pressure_pa", "Pa"),
                Signal("radiator_state", "-", self.n_states() - 2, "radiator temperature, cache, heat"))

    def n_states(self) -> int:
        return Y_RAD + _RAD_NS + 1

    def pack_params(self) -> np.ndarray:
        c, s = self.constants, self.params.spec
        sc = np.zeros(W_NS)
        sc[W_U], sc[W_W] = self.params.supply.voltage_v, 2 * np.pi * self.params.supply.frequency_hz
        sc[W_J], sc[W_NSUB] = c.inertia_kg_m2, s.motor_substeps
        sc[W_R] = c.circuit.resistance_rat_pa_s_m3
        sc[W_C], sc[W_LEAK], sc[W_P0] = c.circuit.capacity_m3_pa, c.circuit.leak_flow_m3_s, c.circuit.pre_pressure_pa
        sc[W_RHOC] = c.rate_per_flow
        sc[W_ROOF] = s.radiator.roof_wind_factor
        sc[W_PUMP_FAIL], sc[W_MOTOR_FAIL] = self.params.pump_failure_at_s, self.params.motor_failure_at_s
        return np.concatenate([sc, c.motor.array(), c.pump.array(),
                               self.radiator.network.pack(self.params.step_s * self.rate)])

    def initial_state(self) -> np.ndarray:
        c, r = self.constants, self.radiator
        run = self.params.initial_running
        t0 = self.params.initial_temp_k
        xr = r.network.initial_state([t0], self.params.step_s * self.rate, r.rated_coefs)
        return np.concatenate([[c.pump.omega_rat_rad_s if run else 0.0,
                                c.pump.rated_pressure_pa if run else 0.0], xr, [0.0]])

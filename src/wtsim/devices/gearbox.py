"""Gearbox system (report section 3.2): losses, oil pump drive, oil circulation with
filter pollution, pre-pressure leakage and thermostatic bypass, oil/water heat
exchanger.

**Losses** (eqs 3.13-3.19), slow-shaft (LSS) equivalents::

    T_loss,rat        = C_T T_rat + C_Omega Omega_rat = (1 - eta_rat) T_rat          (3.13, 3.18)
    T_loss(Omega, T)  = F_loss(Omega_rel, T_rel) (C_T T_rat + C_Omega |Omega|)       (3.14)
    T_loss            = T_mesh + T_ssb + T_fsb,  T_ssb = C_ssb |Omega|, T_fsb = C_fsb |Omega|  (3.17)
    C_ssb = f_ssb (1 - eta_rat) T_rat / Omega_rat  (same for fsb)                      (3.19)

F_loss is the part-load table of Anderson & Loewenthal (the report's Fig. 3.9:
power loss at part load relative to the full-load loss at the same speed), over
speed and torque relative to the gearbox *design* speed and torque (1.5 and 1.25
times rated in the report's example), scaled so that F_loss = 1 at rated turbine
speed and torque -- hence the efficiency at rated equals eta_rat exactly.  The
figure's digits are not in the transcription: :func:`default_loss_table` builds
the table from the breakdown the report describes (load-dependent sliding and
rolling loss dominate at low speed, load-independent windage/churning and bearing
losses grow with speed), stated as an assumption; a measured table can be given
in the process file instead.  The loss torque opposes the rotation (sign smoothed
over 0.1 % of rated speed at standstill); the heat is T Omega per component.

**Oil circulation** (eqs 3.20-3.26): a two-speed induction motor (two
:mod:`~wtsim.devices.motor` models and a switch) drives the centrifugal pump
(:mod:`~wtsim.devices.pump`, T_sys = p phi / omega, eq 3.20) into the circuit of
:mod:`~wtsim.devices.hydraulics` with::

    R_sys = R_filt (1 + mu_filt) + R_vlv + R_hex x_hex + R_gbx                       (3.21)
    R_filt, R_vlv, R_hex = f R_sys,rat;  R_gbx = R_sys,rat - R_filt - R_vlv - R_hex    (3.24)

x_hex = (1 + S_vlv)/2 in [0, 1] is the share of the flow through the heat
exchanger.  The thermostatic bypass valve (3.26): a temperature hysteresis on the
valve inlet (sump) temperature drives an output-limited integrator
S_vlv in [-1 (bypass), +1 (through the HEX)] with travel rate 1/tau_vlv; the
valve outlet temperature is the flow-weighted mix
theta_vlv,out = x_hex theta_hex,out + (1 - x_hex) theta_vlv,in (the printed eq 3.26
weights with S itself, which with S in [-1, 1] is not a mix; the weight x_hex is
used).  The gearbox inlet pressure is p_gbx = phi_sys R_gbx.

**Heat exchanger** (eqs 3.27-3.36): two storages (oil outlet theta_1y, water
outlet theta_2y) with flow heat Q_1phi = W_1 (theta_1u - theta_1y),
Q_2phi = W_2 (theta_2y - theta_2u), W = rho c phi, exchange
Q_12 = G_12 (theta_1 - theta_2) and leakage Q_xs = G_xs (theta_x - theta_s) on the
inlet/outlet mean temperatures; conductances from the rated equilibrium with the
leak fractions (3.30-3.35), the water outlet temperature from eq 3.32, the
capacities from the volumes (3.36).  It is a :mod:`~wtsim.numerics.thermal_network`
network with the two capacity rates as coefficients (exact ZOH).

**Faults** (scenario files), each from a given time on (block parameters compared
with ``t`` in the kernels): *pump failure* (broken coupling: the pump stands
still and delivers no flow while its motor, commanded on, runs unloaded with its
no-load current), *motor failure* (supply lost: no torque, no current; the pump
coasts down) and *filter pollution* (mu_filt steps to a new value, eq. 3.21).
Without flow the pressure decays with the circuit's time constant, the gearbox
gets no cooled oil and the HEX no oil heat.

References: report 3.2; N.E. Anderson, S.H. Loewenthal, "Spur-gear-system
efficiency at part and full load", NASA TP-1622, 1980 (report ref. [6]); ISO/TR
14179-1 (gearbox thermal capacity, load-dependent and no-load losses).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit
from pydantic import Field

from wtsim.devices.hydraulics import CircuitConstants, circuit_pressure_step, derive_circuit
from wtsim.devices.motor import MOTOR_NP, MotorConstants, derive_motor, drive_speed_step, two_speed_motor
from wtsim.devices.params import (FluidSpec, GearboxLossSpec, GearboxOilSpec, HeatExchangerSpec,
                                  SupplySpec)
from wtsim.devices.pump import PUMP_NP, PumpConstants, derive_pump, pump_flow, pump_load_torque
from wtsim.numerics.thermal_network import (BuiltNetwork, ThermalNetwork, network_outputs, network_state_size,
                                            network_update)
from wtsim.sim.block import Block, Params, Signal

# --------------------------------------------------------------------------- losses (3.13-3.19)


def default_loss_table() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Part-load loss table F(speed/design, torque/design), stated assumption.

    At a given speed the full-load loss splits into a load-proportional share
    s(w) (tooth sliding and rolling under load) and a load-independent rest
    (windage, churning, bearing drag): F = (1 - s) + s tau.  The load share falls
    with speed, s(w) = 0.45 + 0.40 exp(-2 w) (85 % at crawl speed, ~50 % at design
    speed), following the breakdown of Anderson & Loewenthal's Fig. 3.5 / 3.9.
    """
    w = np.linspace(0.0, 2.0, 17)
    tau = np.linspace(0.0, 2.0, 17)
    share = 0.45 + 0.40 * np.exp(-2.0 * w)
    table = (1.0 - share)[:, None] + share[:, None] * tau[None, :]
    return w, tau, table


@dataclass(frozen=True)
class GearboxLossConstants:
    t_rat: float
    omega_rat: float
    c_t: float                  # N m (C_T T_rat)
    c_omega: float              # N m s
    c_ssb: float
    c_fsb: float
    speed_axis: np.ndarray      # relative to rated (table axis / design ratio folded in)
    torque_axis: np.ndarray
    table: np.ndarray           # scaled: 1 at rated

    def array(self) -> np.ndarray:
        ns, nt = self.speed_axis.size, self.torque_axis.size
        return np.concatenate([[self.t_rat, self.omega_rat, self.c_t, self.c_omega, self.c_ssb, self.c_fsb,
                                ns, nt], self.speed_axis, self.torque_axis, self.table.ravel()])


def derive_gearbox_losses(spec: GearboxLossSpec) -> GearboxLossConstants:
    """Eqs 3.13, 3.18, 3.19 and the table scaling to the rated efficiency."""
    t, om, eta = spec.rated_torque_n_m, spec.rated_speed_rad_s, spec.rated_efficiency
    c_t = spec.torque_loss_fraction * t
    c_omega = t / om * (1.0 - eta - spec.torque_loss_fraction)                      # (3.18)
    c_ssb = (1.0 - eta) * t / om * spec.ssb_loss_fraction                           # (3.19)
    c_fsb = (1.0 - eta) * t / om * spec.fsb_loss_fraction
    if spec.loss_table is None:
        ws, ts, tab = default_loss_table()
    else:
        ws, ts = np.asarray(spec.loss_table_speed, float), np.asarray(spec.loss_table_torque, float)
        tab = np.asarray(spec.loss_table, float)
    if np.any(np.diff(ws) <= 0) or np.any(np.diff(ts) <= 0) or np.any(tab < 0):
        raise ValueError("loss table axes must increase and its entries be >= 0")
    # axes relative to the rated point: Omega/Omega_rat = (Omega/Omega_dsgn) * ratio
    sp = ws * spec.design_speed_ratio
    tq = ts * spec.design_torque_ratio
    f_rat = _bilinear(1.0, 1.0, sp, tq, tab)
    if not f_rat > 0:
        raise ValueError("loss table is zero at the rated point")
    return GearboxLossConstants(t, om, c_t, c_omega, c_ssb, c_fsb, sp, tq, tab / f_rat)


def _bilinear(x, y, xs, ys, tab):
    return float(gearbox_table_lookup(x, y, np.asarray(xs, float), np.asarray(ys, float),
                                      np.ascontiguousarray(tab, dtype=float).ravel()))


@njit(cache=True)
def _interval(x, axis):
    n = axis.shape[0]
    if x <= axis[0]:
        return 0, 0.0
    if x >= axis[n - 1]:
        return n - 2, 1.0
    i = 0
    while axis[i + 1] < x:
        i += 1
    return i, (x - axis[i]) / (axis[i + 1] - axis[i])


@njit(cache=True)
def gearbox_table_lookup(x, y, xs, ys, flat):
    """Bilinear interpolation in F_loss[speed][torque], held at the edges."""
    ny = ys.shape[0]
    i, a = _interval(x, xs)
    j, b = _interval(y, ys)
    f00 = flat[i * ny + j]
    f01 = flat[i * ny + j + 1]
    f10 = flat[(i + 1) * ny + j]
    f11 = flat[(i + 1) * ny + j + 1]
    return (1 - a) * ((1 - b) * f00 + b * f01) + a * ((1 - b) * f10 + b * f11)


@njit(cache=True)
def gearbox_losses(omega, torque, p, out):
    """Eqs 3.14-3.17.  ``out`` = [T_loss (signed, against rotation), Q_mesh, Q_ssb,
    Q_fsb, Q_total, efficiency]."""
    t_rat, om_rat, c_t, c_om, c_ssb, c_fsb = p[0], p[1], p[2], p[3], p[4], p[5]
    ns, nt = int(p[6]), int(p[7])
    xs = p[8:8 + ns]
    ys = p[8 + ns:8 + ns + nt]
    flat = p[8 + ns + nt:8 + ns + nt + ns * nt]
    a = abs(omega)
    f = gearbox_table_lookup(a / om_rat, abs(torque) / t_rat, xs, ys, flat)
    t_loss = f * (c_t + c_om * a)
    t_ssb = c_ssb * a
    t_fsb = c_fsb * a
    t_mesh = t_loss - t_ssb - t_fsb
    if t_mesh < 0.0:
        t_mesh = 0.0
        t_loss = t_ssb + t_fsb
    eps = 1e-3 * om_rat
    sgn = omega / eps if a < eps else (1.0 if omega > 0 else -1.0)
    out[0] = t_loss * sgn
    out[1] = t_mesh * a
    out[2] = t_ssb * a
    out[3] = t_fsb * a
    out[4] = t_loss * a
    out[5] = 1.0 - t_loss / abs(torque) if abs(torque) > t_loss else 0.0


class GearboxLossParams(Params):
    spec: GearboxLossSpec


@njit(cache=True)
def gearbox_losses_output(t, x, u, y, p):
    gearbox_losses(u[1], u[0], p, y)


class GearboxLosses(Block):
    """Speed- and torque-dependent gearbox losses (eqs 3.13-3.19).

    The loss torque (LSS equivalent, sign of the rotation) is for the drive train
    to subtract from the shaft torque; the heat powers feed the gearbox thermal
    network."""

    inputs = (
        Signal("lss_torque_n_m", "N*m", 1, "low-speed shaft torque into the gearbox"),
        Signal("rotor_speed_rad_s", "rad/s", 1, "low-speed shaft speed"),
    )
    outputs = (
        Signal("gbx_loss_torque_n_m", "N*m", 1, "gearbox loss torque, LSS equivalent"),
        Signal("gbx_mesh_loss_w", "W", 1, "mesh (gear) power loss"),
        Signal("gbx_ssb_loss_w", "W", 1, "slow-shaft bearing power loss"),
        Signal("gbx_fsb_loss_w", "W", 1, "fast-shaft bearing power loss"),
        Signal("gbx_loss_w", "W", 1, "total gearbox power loss"),
        Signal("gbx_efficiency", "-", 1, "gearbox efficiency 1 - T_loss/T"),
    )
    feedthrough = frozenset({"lss_torque_n_m", "rotor_speed_rad_s"})
    Params = GearboxLossParams
    output_kernel = gearbox_losses_output

    def pack_params(self) -> np.ndarray:
        return derive_gearbox_losses(self.params.spec).array()


# --------------------------------------------------------------------------- heat exchanger (3.27-3.36)


@dataclass(frozen=True)
class HeatExchangerConstants:
    network: BuiltNetwork
    g12_w_k: float
    g1s_w_k: float
    g2s_w_k: float
    rated_oil_rate_w_k: float
    rated_water_rate_w_k: float
    rated_heat_w: float               # Q_1phi,rat
    rated_water_out_temp_k: float     # theta_2y,rat (eq 3.32)
    rated_inputs: np.ndarray          # [theta_1u, theta_2u, theta_s] at rated

    @property
    def rated_coefs(self) -> np.ndarray:
        return np.array([self.rated_oil_rate_w_k, self.rated_water_rate_w_k])


def heat_exchanger_network(g12: float, g1s: float, g2s: float, c1: float, c2: float) -> BuiltNetwork:
    net = ThermalNetwork(["oil", "water"], ["oil_in", "water_in", "surrounding"],
                         coefs=["oil_rate", "water_rate"],
                         outputs=["q12", "q_leak", "q_oil", "q_water"])
    net.capacity_of("oil", c1)
    net.capacity_of("water", c2)
    net.heat("oil", {"oil_in": 1.0, "oil": -1.0}, coef="oil_rate")            # Q_1phi
    net.heat("water", {"water_in": 1.0, "water": -1.0}, coef="water_rate")    # -Q_2phi
    q12 = net.conductance("oil", "water", g12, mean_a="oil_in", mean_b="water_in")
    q1s = net.conductance("oil", "surrounding", g1s, mean_a="oil_in")
    q2s = net.conductance("water", "surrounding", g2s, mean_a="water_in")
    net.output("q12", q12)
    leak = dict(q1s)
    for k, v in q2s.items():
        leak[k] = leak.get(k, 0.0) + v
    net.output("q_leak", leak)
    net.output("q_oil", {"oil_in": 1.0, "oil": -1.0}, coef="oil_rate")
    net.output("q_water", {"water": 1.0, "water_in": -1.0}, coef="water_rate")
    return net.build()


def derive_heat_exchanger(spec: HeatExchangerSpec, oil: FluidSpec, oil_flow_m3_s: float,
                          water: FluidSpec, water_flow_m3_s: float) -> HeatExchangerConstants:
    """Eqs 3.30-3.36 from the rated temperatures, flows and leak fractions."""
    w1 = oil.density_kg_m3 * oil.specific_heat_j_kg_k * oil_flow_m3_s
    w2 = water.density_kg_m3 * water.specific_heat_j_kg_k * water_flow_m3_s
    t1u, t1y, t2u, ts = (spec.rated_oil_in_temp_k, spec.rated_oil_out_temp_k,
                         spec.rated_water_in_temp_k, spec.rated_surrounding_temp_k)
    q1 = w1 * (t1u - t1y)
    if not q1 > 0:
        raise ValueError("heat exchanger: rated oil outlet must be colder than its inlet")
    q12 = q1 * (1.0 - spec.oil_leak_fraction)
    q2 = q12 / (1.0 + spec.water_leak_fraction)
    t2y = t2u + q2 / w2                                                              # (3.32)
    m1, m2 = 0.5 * (t1u + t1y), 0.5 * (t2u + t2y)
    if not m1 > m2:
        raise ValueError("heat exchanger: rated mean oil temperature must exceed the water's")
    g12 = q12 / (m1 - m2)                                                            # (3.33)
    g1s = spec.oil_leak_fraction * q1 / (m1 - ts) if spec.oil_leak_fraction > 0 else 0.0   # (3.34)
    g2s = spec.water_leak_fraction * q2 / (m2 - ts) if spec.water_leak_fraction > 0 else 0.0  # (3.35)
    if g1s < 0 or g2s < 0:
        raise ValueError("heat exchanger: leak to a surrounding hotter than the medium")
    c1 = oil.density_kg_m3 * oil.specific_heat_j_kg_k * spec.oil_volume_m3                 # (3.36)
    c2 = water.density_kg_m3 * water.specific_heat_j_kg_k * spec.water_volume_m3
    return HeatExchangerConstants(heat_exchanger_network(g12, g1s, g2s, c1, c2), g12, g1s, g2s,
                                  w1, w2, q1, t2y, np.array([t1u, t2u, ts]))


# --------------------------------------------------------------------------- oil circulation (3.20-3.26)


@dataclass(frozen=True)
class OilCircuitConstants:
    motor_high: MotorConstants
    motor_low: MotorConstants
    pump: PumpConstants
    circuit: CircuitConstants
    r_filt: float
    r_vlv: float
    r_hex: float
    r_gbx: float
    inertia_kg_m2: float
    oil_rate_per_flow: float          # rho c [J/(m^3 K)]

    @property
    def rated_flow_m3_s(self) -> float:
        return self.pump.rated_flow_m3_s

    def resistance(self, pollution: float, hex_share: float) -> float:
        return self.r_filt * (1.0 + pollution) + self.r_vlv + self.r_hex * hex_share + self.r_gbx


def derive_oil_circuit(spec: GearboxOilSpec, supply: SupplySpec) -> OilCircuitConstants:
    """Pump-drive and circuit constants (eqs 3.11, 3.12, 3.23-3.25)."""
    mh, ml = derive_motor(spec.motor_high), derive_motor(spec.motor_low)
    pump = derive_pump(spec.pump, mh, supply.voltage_v, supply.frequency_hz)
    circ = derive_circuit(spec.circuit, pump)
    r = circ.resistance_rat_pa_s_m3
    rf, rv, rh = (spec.filter_resistance_fraction * r, spec.valve_resistance_fraction * r,
                  spec.hex_resistance_fraction * r)
    rg = r - rf - rv - rh                                                           # (3.24)
    j = spec.motor_high.rotor_inertia_kg_m2 + spec.circuit.pipe_inertia_kg_m2
    return OilCircuitConstants(mh, ml, pump, circ, rf, rv, rh, rg, j,
                               spec.oil.density_kg_m3 * spec.oil.specific_heat_j_kg_k)


# packed scalar layout of the lubrication block
(L_U, L_W, L_J, L_NSUB, L_RF, L_RV, L_RH, L_RG, L_C, L_LEAK, L_P0, L_RHOC, L_TSW, L_THYS, L_TVLV,
 L_POLL, L_PUMP_FAIL, L_MOTOR_FAIL, L_POLL_AT, L_POLL_NEW) = range(20)
L_NS = 20
L_ML = L_NS
L_MH = L_ML + MOTOR_NP
L_PUMP = L_MH + MOTOR_NP
L_HEX = L_PUMP + PUMP_NP
# state layout
X_OMEGA, X_P, X_S, X_DELTA = range(4)
X_HEX = 4


@njit(cache=True)
def _lub_motor(u_s, w_s, omega, on, high, p):
    t, i, c, pe, loss = two_speed_motor(u_s, w_s, omega, on, high, p[L_ML:L_ML + MOTOR_NP],
                                        p[L_MH:L_MH + MOTOR_NP])
    return t, i, loss


@njit(cache=True)
def _pollution(t, p):
    """mu_filt at time ``t``: the configured value, or the fault's from its time on."""
    return p[L_POLL] if t < p[L_POLL_AT] else p[L_POLL_NEW]


@njit(cache=True)
def lubrication_update(t, dt, x, u, p):
    on, high, th_sump, th_w_in, w_water, th_nac = u[0], u[1], u[2], u[3], u[4], u[5]
    if t >= p[L_MOTOR_FAIL]:             # fault: motor supply lost
        on = 0.0
    coupled = t < p[L_PUMP_FAIL]         # fault: pump coupling broken
    pump = p[L_PUMP:L_PUMP + PUMP_NP]
    n_sub = int(p[L_NSUB])
    h = dt / n_sub
    pr = x[X_P]
    u_s = p[L_U] if on >= 0.5 else 0.0
    for _ in range(n_sub):
        om = x[X_OMEGA]
        tm, _, _ = _lub_motor(u_s, p[L_W], om, on, high, p)
        d_om = 1e-4 * pump[2]
        tm2, _, _ = _lub_motor(u_s, p[L_W], om + d_om, on, high, p)
        tl, dtl = pump_load_torque(pr, om, pump) if coupled else (0.0, 0.0)
        x[X_OMEGA] = drive_speed_step(om, h, tm, (tm2 - tm) / d_om, tl, dtl, p[L_J], on)
    x_hex = 0.5 * (1.0 + x[X_S])
    r_sys = p[L_RF] * (1.0 + _pollution(t, p)) + p[L_RV] + p[L_RH] * x_hex + p[L_RG]
    om_pump = x[X_OMEGA] if coupled else 0.0
    x[X_P] = circuit_pressure_step(pr, dt, p[L_C], r_sys, p[L_LEAK], p[L_P0], om_pump, pump)
    # thermostatic valve (3.26): hysteresis on the inlet (sump) temperature, limited integrator
    if th_sump > p[L_TSW] + p[L_THYS]:
        x[X_DELTA] = 1.0
    elif th_sump < p[L_TSW] - p[L_THYS]:
        x[X_DELTA] = -1.0
    s = x[X_S] + x[X_DELTA] * dt / p[L_TVLV]
    x[X_S] = min(1.0, max(-1.0, s))
    # heat exchanger: oil share through it, water from the generator circuit
    phi = x[X_P] / r_sys
    v = np.empty(3)
    v[0] = th_sump
    v[1] = th_w_in
    v[2] = th_nac
    w = np.empty(2)
    w[0] = p[L_RHOC] * phi * x_hex
    w[1] = w_water
    network_update(x[X_HEX:], dt, v, w, p[L_HEX:])


@njit(cache=True)
def lubrication_output(t, x, u, y, p):
    on, high, th_sump, th_w_in, w_water, th_nac = u[0], u[1], u[2], u[3], u[4], u[5]
    if t >= p[L_MOTOR_FAIL]:
        on = 0.0
    pump = p[L_PUMP:L_PUMP + PUMP_NP]
    om_motor = x[X_OMEGA]
    om = om_motor if t < p[L_PUMP_FAIL] else 0.0
    u_s = p[L_U] if on >= 0.5 else 0.0
    tm, cur, loss = _lub_motor(u_s, p[L_W], om_motor, on, high, p)
    poll = _pollution(t, p)
    x_hex = 0.5 * (1.0 + x[X_S])
    r_sys = p[L_RF] * (1.0 + poll) + p[L_RV] + p[L_RH] * x_hex + p[L_RG]
    pr = x[X_P]
    phi = pr / r_sys
    th_hex = x[X_HEX]
    y[0] = om
    y[1] = cur
    y[2] = loss + pump[3] * om * om
    y[3] = pr
    y[4] = phi * p[L_RG]
    y[5] = phi
    y[6] = p[L_RHOC] * phi
    y[7] = x_hex * th_hex + (1.0 - x_hex) * th_sump
    y[8] = x[X_S]
    y[9] = th_hex
    y[10] = x[X_HEX + 1]
    v = np.empty(3)
    v[0] = th_sump
    v[1] = th_w_in
    v[2] = th_nac
    w = np.empty(2)
    w[0] = p[L_RHOC] * phi * x_hex
    w[1] = w_water
    q = np.empty(4)
    network_outputs(x[X_HEX:], v, w, p[L_HEX:], q)
    y[11] = q[0]
    y[12] = q[1]
    y[13] = phi * p[L_RF] * (1.0 + poll)
    y[14] = pump_flow(pr, om, pump)


class GearboxLubricationParams(Params):
    spec: GearboxOilSpec
    supply: SupplySpec
    water: FluidSpec = Field(description="cooling water of the HEX secondary side")
    rated_water_flow_m3_s: float = Field(gt=0, description="generator cooling rated flow (HEX rating) [m^3/s]")
    step_s: float = Field(gt=0, description="block step [s]")
    initial_temp_k: float = Field(gt=200, lt=450, description="initial HEX temperatures [K]")
    initial_running: bool = Field(True, description="start with the pump at its rated working point")
    pump_failure_at_s: float = Field(float("inf"), ge=0, description="fault: oil pump coupling broken from [s]")
    motor_failure_at_s: float = Field(float("inf"), ge=0, description="fault: oil pump motor supply lost from [s]")
    pollution_at_s: float = Field(float("inf"), ge=0, description="fault: filter pollution changes at [s]")
    pollution_value: float = Field(0.0, ge=0, le=10, description="fault: mu_filt from pollution_at_s on [-]")


class GearboxLubrication(Block):
    """Two-speed oil pump drive, oil circulation with filter and thermostatic
    bypass, and the oil/water heat exchanger (report 3.2, eqs 3.20-3.36)."""

    inputs = (
        Signal("gbx_oil_pump_on", "-", 1, "oil pump main contactor (0/1)"),
        Signal("gbx_oil_pump_high", "-", 1, "oil pump speed select: 1 high, 0 low"),
        Signal("gbx_oil_sump_temp_k", "K", 1, "gearbox oil (sump) temperature = valve inlet"),
        Signal("radiator_out_temp_k", "K", 1, "cooling water into the HEX (radiator outlet)"),
        Signal("gen_water_capacity_rate_w_k", "W/K", 1, "cooling water rho c phi"),
        Signal("nacelle_temp_k", "K", 1, "nacelle interior temperature"),
    )
    outputs = (
        Signal("gbx_oil_pump_speed_rad_s", "rad/s", 1, "oil pump shaft speed"),
        Signal("gbx_oil_pump_current_a", "A", 1, "oil pump motor current"),
        Signal("gbx_oil_pump_loss_w", "W", 1, "oil pump motor and drive losses (to the nacelle)"),
        Signal("gbx_oil_pressure_pa", "Pa", 1, "oil pressure at the pump outlet"),
        Signal("gbx_oil_inlet_pressure_pa", "Pa", 1, "oil pressure at the gearbox inlet"),
        Signal("gbx_oil_flow_m3_s", "m^3/s", 1, "oil flow to the gearbox"),
        Signal("gbx_oil_capacity_rate_w_k", "W/K", 1, "oil flow rho c phi"),
        Signal("gbx_oil_inlet_temp_k", "K", 1, "oil temperature at the gearbox inlet (valve outlet)"),
        Signal("gbx_thermo_valve_position", "-", 1, "bypass valve S: -1 bypass .. +1 through the HEX"),
        Signal("hex_oil_out_temp_k", "K", 1, "HEX oil outlet temperature"),
        Signal("hex_water_out_temp_k", "K", 1, "HEX water outlet (generator water inlet)"),
        Signal("hex_heat_w", "W", 1, "heat from oil to water"),
        Signal("hex_heat_loss_w", "W", 1, "HEX heat leakage to the nacelle"),
        Signal("gbx_oil_filter_dp_pa", "Pa", 1, "pressure drop over the oil filter"),
        Signal("gbx_oil_pump_flow_m3_s", "m^3/s", 1, "oil pump flow (incl. pre-pressure leakage)"),
    )
    feedthrough = frozenset({"gbx_oil_pump_on", "gbx_oil_pump_high", "gbx_oil_sump_temp_k",
                             "radiator_out_temp_k", "gen_water_capacity_rate_w_k", "nacelle_temp_k"})
    Params = GearboxLubricationParams
    output_kernel = lubrication_output
    update_kernel = lubrication_update

    @property
    def constants(self) -> OilCircuitConstants:
        return derive_oil_circuit(self.params.spec, self.params.supply)

    @property
    def heat_exchanger(self) -> HeatExchangerConstants:
        s = self.params
        return derive_heat_exchanger(s.spec.heat_exchanger, s.spec.oil, s.spec.pump.rated_flow_m3_s,
                                     s.water, s.rated_water_flow_m3_s)

    @property
    def states(self):
        return (Signal("gbx_oil_pump_speed_rad_s", "rad/s"), Signal("gbx_oil_pressure_pa", "Pa"),
                Signal("gbx_thermo_valve_position", "-"), Signal("thermo_valve_hysteresis", "-"),
                Signal("hex_state", "-", self.n_states() - X_HEX, "HEX temperatures and discretisation cache"))

    def n_states(self) -> int:
        return X_HEX + network_state_size(2, 3, 2)

    def pack_params(self) -> np.ndarray:
        s, c = self.params.spec, self.constants
        sc = np.zeros(L_NS)
        sc[L_U], sc[L_W] = self.params.supply.voltage_v, 2 * np.pi * self.params.supply.frequency_hz
        sc[L_J], sc[L_NSUB] = c.inertia_kg_m2, s.motor_substeps
        sc[L_RF], sc[L_RV], sc[L_RH], sc[L_RG] = c.r_filt, c.r_vlv, c.r_hex, c.r_gbx
        sc[L_C], sc[L_LEAK], sc[L_P0] = c.circuit.capacity_m3_pa, c.circuit.leak_flow_m3_s, c.circuit.pre_pressure_pa
        sc[L_RHOC] = c.oil_rate_per_flow
        tv = s.thermo_valve
        sc[L_TSW], sc[L_THYS], sc[L_TVLV] = tv.switch_temp_k, tv.hysteresis_k, tv.travel_time_s
        sc[L_POLL] = s.filter_pollution
        pr = self.params
        sc[L_PUMP_FAIL], sc[L_MOTOR_FAIL] = pr.pump_failure_at_s, pr.motor_failure_at_s
        sc[L_POLL_AT], sc[L_POLL_NEW] = pr.pollution_at_s, pr.pollution_value
        hx = self.heat_exchanger
        return np.concatenate([sc, c.motor_low.array(), c.motor_high.array(), c.pump.array(),
                               hx.network.pack(self.params.step_s * self.rate)])

    def initial_state(self) -> np.ndarray:
        c, hx = self.constants, self.heat_exchanger
        run = self.params.initial_running
        t0 = self.params.initial_temp_k
        x = np.zeros(self.n_states())
        x[X_OMEGA] = c.pump.omega_rat_rad_s if run else 0.0
        x[X_P] = c.pump.rated_pressure_pa if run else 0.0
        hot = 1.0 if t0 > self.params.spec.thermo_valve.switch_temp_k else -1.0
        x[X_S] = hot
        x[X_DELTA] = hot
        x[X_HEX:] = hx.network.initial_state([t0, t0], self.params.step_s * self.rate, hx.rated_coefs)
        return x

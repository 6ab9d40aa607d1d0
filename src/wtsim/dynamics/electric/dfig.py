"""Doubly-fed induction generator with back-to-back converter, transformer and cable
(electric conversion system ECS, report section 4.5, eqs 4.77-4.140).

What is modelled
----------------
A DFIG whose stator is connected to the LV1 winding of a three-winding transformer
and whose rotor is fed by a back-to-back voltage-source converter: the rotor-side
converter (RSC, the report's "rectifier") controls the rotor currents, the grid-side
converter (GSC, "inverter") feeds the LV2 winding through a filter inductance and
holds the DC-link voltage.  The HV winding connects through a cable to the grid
(an ideal voltage source given by the grid block: magnitude, frequency, phase).
Balanced conditions: the zero-sequence equations of the report (4.130c, 4.131c,
4.137-4.140) are identically zero and not integrated.

Modules
-------
:mod:`.dfig_machine` holds the machine in dq0 and the layouts of the state and parameter
vectors, :mod:`.dfig_network` the state equations of machine, transformer, cable and
grid and their discretisation, :mod:`.dfig_control` the converter controls, protection
and the controlled steady state; this module the block (parameters, kernels over a base
step, outputs).  Parameter derivation from rated data: :mod:`.dfig_params`; benchmark:
:mod:`.dfig_bench`.

Integration (multi-rate, full and reduced)
------------------------------------------
``update_kernel`` advances one base step in n = round(dt f_sub) control periods
h = dt/n.  Over a base step the network is linear time-invariant (omega and omega_m
held), so it is discretised exactly for a zero-order hold of the converter and grid
voltages: Phi = exp(A h) (scaling and squaring with a (6,6) Pade approximant, in
per-unit-like variables), Gam = A^-1 (Phi - I) B.  This is stable at any f_sub and
exact between control instants (the fastest network mode, the cable capacitance
against the transformer, is near 17 kHz).  The controllers run once per period (ideal
sampling, no computation delay); the DC link advances with the trapezoidal rule on the
converter powers.

* full (``reduced = False``): all 14 network states (stator and rotor flux, LV
  capacitor, winding currents, cable capacitor and current); default 5 kHz.
* reduced (``reduced = True``): stator and network transients neglected (singular
  perturbation: their derivatives set to zero in the grid-synchronous frame, the
  classical third-order DFIG model, e.g. Slootweg 2003, Ekanayake et al. 2003), only
  rotor flux and GSC current remain dynamic; default 1 kHz.  Same steady state; it
  has no stator natural flux, so the 50 Hz torque oscillation of a dip is absent.

Outputs are averages over the last base step for torque, powers and losses (so a
50 Hz transient does not alias into the 100 Hz mechanics) and instantaneous values
at the sample for currents, voltages and the DC-link voltage.  The outputs are
functions of the state only (no direct feedthrough: no algebraic loop with the drive
train).  Losses per phase are a third of the three-phase loss (balanced model).
The initial state is the controlled steady state at the initial torque and speed
(:func:`wtsim.dynamics.electric.dfig_control.steady_state`).

References: ECN report section 4.5; Pena, Clare & Asher 1996 (IEE Proc. EPA 143(3));
Petersson 2005 (PhD thesis, Chalmers); Abad, Lopez, Rodriguez, Marroyo & Iwanski 2011
("Doubly Fed Induction Machine", Wiley-IEEE); Slootweg, Polinder & Kling 2001 (IEEE PES
SM); Morren & de Haan 2005.  Parameter derivation: ``dfig_params.py``.
"""
from __future__ import annotations

import numpy as np
from numba import njit
from pydantic import Field, model_validator

from wtsim.dynamics.electric.dfig_control import (F_CHOPPER, F_NOSYNC, control_step, disconnect,
                                                  disconnected_state, steady_state, synchronise)
from wtsim.dynamics.electric.dfig_machine import (CACHE_SIZE, IX_AVG, IX_CACHE, IX_CB, IX_CH, IX_CONN,
                                                  IX_FLAG, IX_OMG, IX_OMM, IX_TH, IX_VF, IX_VR, IX_W, NQ,
                                                  N_NET, N_P, P_C1, P_CBTMIN, P_CDC, P_CH, P_FSUB, P_IGMAX,
                                                  P_IREL, P_IRMAX, P_ITRIP, P_K1DC, P_K2DC, P_KIG, P_KIR,
                                                  P_KPG, P_KPR, P_L1, P_L2, P_L3, P_LC, P_LG, P_LM, P_LRR,
                                                  P_LSS, P_MMAX, P_NP, P_PSIMIN, P_QG, P_QS, P_R1, P_R2, P_R3,
                                                  P_RC, P_RCB, P_RCHOP, P_RED, P_RF, P_RR, P_RS, P_RT2,
                                                  P_SLIPTOL, P_SLRR, P_TAUC, P_TAUQ, P_TAUT, P_TMAX, P_U,
                                                  P_VMIN, P_VNOM, P_WCB, P_WCHOFF, P_WCHON, P_WN, P_WREF,
                                                  Q_IDC, Q_LC, Q_LF, Q_LP, Q_LR, Q_LS, Q_LT, Q_PG, Q_PGRID,
                                                  Q_PR, Q_PRDC, Q_PS, Q_QG, Q_QGRID, Q_QS, Q_TE, TWO_PI,
                                                  flux_frame, machine_currents, quantities, voltage_frame)
from wtsim.dynamics.electric.dfig_network import SLOW, _discretised, _set_fast
from wtsim.sim.block import Block, Params, Signal


# ======================================================================== kernels
@njit(cache=True)
def dfig_update(t, dt, x, u, p):
    """Advance the DFIG, converters, DC link and network from t to t + dt."""
    nsub = int(p[P_FSUB] * dt + 0.5)
    if nsub < 1:
        nsub = 1
    h = dt / nsub
    om_m = u[1]
    om = TWO_PI * u[4]
    om_slip = om - p[P_NP] * om_m
    vg = u[3] * p[P_VNOM]
    delta = u[5] - x[IX_TH]
    if u[2] < 0.5 or x[IX_CONN] < 0.5:
        flags = 0
        if u[2] < 0.5:
            if x[IX_CONN] > 0.5:
                disconnect(p, x)
        elif synchronise(p, x, om, om_m, 0.0, vg, delta) != 0:
            flags = F_NOSYNC
        if x[IX_CONN] < 0.5:
            th = x[IX_TH] + (om - p[P_WN]) * dt
            x[IX_TH] = (th + np.pi) % TWO_PI - np.pi
            x[IX_OMM] = om_m
            x[IX_OMG] = om
            x[IX_FLAG] = flags
            return
    tref = min(max(u[0], 0.0), p[P_TMAX])
    uv = np.empty(6)
    uv[0] = x[IX_VR]
    uv[1] = x[IX_VR + 1]
    uv[2] = x[IX_VF]
    uv[3] = x[IX_VF + 1]
    uv[4] = vg * np.cos(delta)
    uv[5] = vg * np.sin(delta)
    reduced = p[P_RED] > 0.5
    Phi, Gam, Kx, Ku = _discretised(p, x, om, om_slip, h, reduced)
    if reduced:
        _set_fast(x, Kx, Ku, uv)      # the grid voltage may have changed
    # first-order correction for the slip frequency moved since the cached discretisation:
    # the rotor-flux rows carry -j om_slip psi_r (eq. 4.77 c,d), so the stale part adds
    # -j d_slip psi_r h per sub-step
    dsl_h = (om_slip - x[IX_CACHE + 2]) * h
    ipr = 0 if reduced else 2
    ns = Phi.shape[0]
    xs = np.empty(ns)
    xn = np.empty(ns)
    qs = np.empty(NQ)
    qe = np.empty(NQ)
    acc = np.zeros(NQ)
    flags = 0
    c2 = 2.0 * h / p[P_CDC]
    for _ in range(nsub):
        flags |= control_step(p, x, om, om_slip, tref, h)
        uv[0] = x[IX_VR]
        uv[1] = x[IX_VR + 1]
        uv[2] = x[IX_VF]
        uv[3] = x[IX_VF + 1]
        cb = x[IX_CB] > 0.5
        if reduced:
            _set_fast(x, Kx, Ku, uv)
        W = x[IX_W]
        quantities(p, x, uv, cb, W, qs)
        if reduced:
            for a in range(ns):
                xs[a] = x[SLOW[a]]
        else:
            for a in range(ns):
                xs[a] = x[a]
        for a in range(ns):
            v = 0.0
            for b in range(ns):
                v += Phi[a, b] * xs[b]
            for b in range(6):
                v += Gam[a, b] * uv[b]
            xn[a] = v
        xn[ipr] += dsl_h * xs[ipr + 1]
        xn[ipr + 1] -= dsl_h * xs[ipr]
        if reduced:
            for a in range(ns):
                x[SLOW[a]] = xn[a]
            _set_fast(x, Kx, Ku, uv)
        else:
            for a in range(ns):
                x[a] = xn[a]
        quantities(p, x, uv, cb, W, qe)
        pch = 0.0
        if x[IX_CH] > 0.5:
            pch = W / p[P_RCHOP]
            flags |= F_CHOPPER
        W += c2 * (0.5 * (qs[Q_PRDC] + qe[Q_PRDC]) - 0.5 * (qs[Q_PG] + qe[Q_PG]) - pch)
        if W < 1e-4 * p[P_WREF]:
            W = 1e-4 * p[P_WREF]
        x[IX_W] = W
        if W > p[P_WCHON]:
            x[IX_CH] = 1.0
        elif W < p[P_WCHOFF]:
            x[IX_CH] = 0.0
        for k in range(NQ):
            acc[k] += 0.5 * (qs[k] + qe[k])
        acc[Q_LP] += pch
    th = x[IX_TH] + (om - p[P_WN]) * dt
    x[IX_TH] = (th + np.pi) % TWO_PI - np.pi
    for k in range(NQ):
        x[IX_AVG + k] = acc[k] / nsub
    x[IX_OMM] = om_m
    x[IX_OMG] = om
    x[IX_FLAG] = flags


@njit(cache=True)
def dfig_output(t, x, u, y, p):
    a = IX_AVG
    y[0] = x[a + Q_TE]
    y[1] = x[a + Q_PGRID]
    y[2] = x[a + Q_QGRID]
    y[3] = x[a + Q_PS]
    y[4] = x[a + Q_QS]
    y[5] = x[a + Q_PR]
    y[6] = x[a + Q_PG]
    y[7] = x[a + Q_QG]
    y[8] = np.sqrt(max(x[IX_W], 0.0))
    y[9] = x[a + Q_IDC]
    isd, isq, ird, irq = machine_currents(p, x)
    c, s, psm = flux_frame(x)
    y[10] = c * isd + s * isq
    y[11] = -s * isd + c * isq
    y[12] = c * x[4] + s * x[5]
    y[13] = -s * x[4] + c * x[5]
    u_r = p[P_U]
    y[14] = (c * ird + s * irq) / u_r
    y[15] = (-s * ird + c * irq) / u_r
    y[16] = (c * x[IX_VR] + s * x[IX_VR + 1]) * u_r
    y[17] = (-s * x[IX_VR] + c * x[IX_VR + 1]) * u_r
    cg, sg, vm = voltage_frame(x)
    y[18] = cg * x[8] + sg * x[9]
    y[19] = -sg * x[8] + cg * x[9]
    y[20] = psm
    om = x[IX_OMG]
    y[21] = (om - p[P_NP] * x[IX_OMM]) / om if om > 0 else 0.0
    for k in range(3):
        y[22 + k] = x[a + Q_LS] / 3.0
        y[25 + k] = x[a + Q_LR] / 3.0
        y[28 + k] = x[a + Q_LF] / 3.0
        y[31 + k] = x[a + Q_LT] / 3.0
        y[34 + k] = x[a + Q_LC] / 3.0
    y[37] = x[a + Q_LP]
    y[38] = x[a + Q_LS] + x[a + Q_LR] + x[a + Q_LF] + x[a + Q_LT] + x[a + Q_LC] + x[a + Q_LP]
    y[39] = x[IX_FLAG]
    y[40] = x[IX_CONN]


@njit(cache=True)
def dfig_output_with_losses(t, x, u, y, p):
    """:func:`dfig_output` plus the generator losses the electrical model does not
    compute (iron, friction and windage, stray load), taken from the power to the
    grid while the stator is connected; sized from the deck's rated efficiency
    (ServoDyn GenEff), see :func:`wtsim.dynamics.electric.dfig_params.derive_dfig_params`."""
    dfig_output(t, x, u, y, p)
    n = p.shape[0]
    if y[40] > 0.5:
        v = u[3]
        w = u[1] / p[n - 2]
        q = y[0] / p[n - 1]
        loss = p[n - 5] * v * v + p[n - 4] * w * w + p[n - 3] * q * q
        y[1] -= loss
        y[38] += loss


# ======================================================================== block
class DFIGParams(Params):
    """Physical (SI) parameters of the DFIG block, referred to the stator (LV1) side.
    Derived from the process file's ``electrical:`` section by
    :func:`wtsim.dynamics.electric.dfig_params.derive_dfig_params`."""

    reduced: bool = Field(False, description="neglect stator and network transients (third-order model)")
    rediscretise_slip_tol_rad_s: float = Field(
        0.2, ge=0.0, le=5.0, description="re-discretise the network when the slip frequency has moved by more "
        "than this since the last discretisation [rad/s electrical]; 0: every base step")
    substep_hz: float = Field(gt=100.0, le=1e5, description="control / integration rate [Hz]")
    pole_pairs: int = Field(ge=1, le=20, description="pole pairs [-]")
    nominal_frequency_hz: float = Field(ge=40.0, le=70.0, description="nominal grid frequency [Hz]")
    stator_voltage_v: float = Field(gt=100.0, le=2e4, description="rated stator line-to-line RMS voltage [V]")
    stator_resistance_ohm: float = Field(gt=0.0, le=10.0, description="R_s [ohm]")
    rotor_resistance_ohm: float = Field(gt=0.0, le=10.0, description="R_r referred to the stator [ohm]")
    stator_leakage_inductance_h: float = Field(gt=0.0, le=1.0, description="L_s (leakage) [H]")
    rotor_leakage_inductance_h: float = Field(gt=0.0, le=1.0, description="L_r (leakage, referred) [H]")
    magnetizing_inductance_h: float = Field(gt=0.0, le=10.0, description="L_m [H]")
    rotor_turns_ratio: float = Field(gt=0.1, le=20.0, description="rotor/stator effective turns ratio [-]")
    filter_resistance_ohm: float = Field(gt=0.0, le=10.0, description="GSC filter resistance [ohm]")
    filter_inductance_h: float = Field(gt=0.0, le=1.0, description="GSC filter inductance [H]")
    transformer_resistance_ohm: tuple[float, float, float] = Field(
        description="winding resistances (stator, converter, HV winding), LV-referred [ohm]")
    transformer_leakage_inductance_h: tuple[float, float, float] = Field(
        description="winding leakage inductances (stator, converter, HV winding), LV-referred [H]")
    transformer_capacitance_f: float = Field(gt=0.0, le=1.0, description="LV1 terminal capacitance [F]")
    cable_resistance_ohm: float = Field(gt=0.0, le=10.0, description="cable series resistance, LV-referred [ohm]")
    cable_inductance_h: float = Field(gt=0.0, le=1.0, description="cable series inductance, LV-referred [H]")
    cable_capacitance_f: float = Field(gt=0.0, le=10.0, description="cable shunt capacitance, LV-referred [F]")
    dc_link_capacitance_f: float = Field(gt=0.0, le=10.0, description="DC-link capacitance [F]")
    dc_link_voltage_v: float = Field(gt=0.0, le=2e4, description="DC-link voltage reference [V]")
    rsc_current_limit_a: float = Field(gt=0.0, description="rotor current limit, referred, dq magnitude [A]")
    gsc_current_limit_a: float = Field(gt=0.0, description="GSC current limit, dq magnitude [A]")
    max_modulation_index: float = Field(gt=0.1, le=1.15, description="|v_ac| <= m v_dc/sqrt(2) [-]")
    rsc_current_time_constant_s: float = Field(gt=0.0, le=1.0, description="tau_c of the rotor current loops [s]")
    torque_loop_time_constant_s: float = Field(gt=0.0, le=10.0, description="torque loop closed-loop time constant [s]")
    reactive_loop_time_constant_s: float = Field(gt=0.0, le=10.0, description="stator Q loop time constant [s]")
    gsc_current_time_constant_s: float = Field(gt=0.0, le=1.0, description="tau_c of the GSC current loops [s]")
    dc_link_bandwidth_rad_s: float = Field(gt=0.0, le=1e4, description="alpha_d of eqs 4.127-4.129 [rad/s]")
    stator_reactive_power_setpoint_var: float = Field(0.0, description="stator reactive power set-point [var]")
    gsc_reactive_power_setpoint_var: float = Field(0.0, description="GSC reactive power set-point [var]")
    crowbar_resistance_ohm: float = Field(gt=0.0, le=10.0, description="crowbar resistance, referred [ohm]")
    crowbar_trip_current_a: float = Field(gt=0.0, description="crowbar trip rotor current, referred [A]")
    crowbar_release_current_a: float = Field(gt=0.0, description="crowbar release rotor current, referred [A]")
    crowbar_min_time_s: float = Field(ge=0.0, le=5.0, description="minimum crowbar on-time [s]")
    crowbar_trip_dc_voltage_v: float = Field(gt=0.0, description="crowbar trip DC voltage [V]")
    chopper_on_voltage_v: float = Field(gt=0.0, description="DC chopper switch-on voltage [V]")
    chopper_off_voltage_v: float = Field(gt=0.0, description="DC chopper switch-off voltage [V]")
    chopper_resistance_ohm: float = Field(gt=0.0, le=100.0, description="DC chopper resistance [ohm]")
    max_torque_n_m: float = Field(gt=0.0, description="torque set-point limit (HSS) [N m]")
    initial_torque_n_m: float = Field(0.0, ge=0.0, description="steady torque at t = 0 (HSS) [N m]")
    initial_gen_speed_rad_s: float = Field(ge=0.0, le=1000.0, description="generator speed at t = 0 [rad/s]")
    initial_grid_voltage_pu: float = Field(1.0, gt=0.5, le=1.5, description="grid voltage at t = 0 [pu]")
    core_loss_w: float = Field(0.0, ge=0.0, description="iron (core) loss at nominal voltage, scaled by V^2 [W]")
    friction_windage_loss_w: float = Field(0.0, ge=0.0,
                                           description="friction and windage loss at rated speed, scaled by speed^2 [W]")
    stray_load_loss_w: float = Field(0.0, ge=0.0, description="stray load loss at rated torque, scaled by torque^2 [W]")
    rated_gen_speed_rad_s: float = Field(1.0, gt=0.0, description="speed the friction/windage loss refers to [rad/s]")
    rated_torque_n_m: float = Field(1.0, gt=0.0, description="torque the stray load loss refers to [N m]")
    initial_connected: bool = Field(True, description="stator connected at t = 0 (contactor closed) [-]")

    @model_validator(mode="after")
    def _consistent(self):
        h = 1.0 / self.substep_hz
        if self.rsc_current_time_constant_s < 4 * h or self.gsc_current_time_constant_s < 2 * h:
            raise ValueError(f"current-loop time constants must be >= 4 (RSC) / 2 (GSC) control "
                             f"periods of {h:.2e} s")
        if min(self.torque_loop_time_constant_s, self.reactive_loop_time_constant_s) \
                < 2 * self.rsc_current_time_constant_s:
            raise ValueError("outer loops must be at least twice as slow as the rotor current loop")
        if self.dc_link_bandwidth_rad_s * self.gsc_current_time_constant_s > 0.5:
            raise ValueError("DC-link bandwidth must be below 0.5 / gsc_current_time_constant_s")
        if not self.chopper_off_voltage_v < self.chopper_on_voltage_v:
            raise ValueError("chopper_off_voltage_v must be below chopper_on_voltage_v")
        if not self.dc_link_voltage_v < self.chopper_off_voltage_v:
            raise ValueError("the chopper must switch above the DC-link voltage reference")
        if not self.crowbar_release_current_a < self.rsc_current_limit_a < self.crowbar_trip_current_a:
            raise ValueError("need crowbar release current < RSC current limit < crowbar trip current")
        if self.initial_torque_n_m > self.max_torque_n_m:
            raise ValueError("initial_torque_n_m exceeds max_torque_n_m")
        if min(self.transformer_resistance_ohm) <= 0 or min(self.transformer_leakage_inductance_h) <= 0:
            raise ValueError("transformer resistances and inductances must be > 0")
        return self


class DFIGenerator(Block):
    """Doubly-fed induction generator, back-to-back converter, transformer, cable."""

    inputs = (
        Signal("gen_torque_demand_n_m", "N*m", 1, "demanded generator torque (HSS)"),
        Signal("gen_speed_rad_s", "rad/s", 1, "generator speed"),
        Signal("gen_contactor", "-", 1, "generator contactor command (0/1)"),
        Signal("grid_voltage_pu", "-", 1, "grid voltage magnitude, per unit of nominal"),
        Signal("grid_frequency_hz", "Hz", 1, "grid frequency"),
        Signal("grid_phase_rad", "rad", 1, "grid voltage phase against the nominal-frequency reference"),
    )
    outputs = (
        Signal("gen_torque_n_m", "N*m", 1, "electromagnetic torque (HSS), step mean (GenTq)"),
        Signal("elec_power_w", "W", 1, "active power to the grid at the cable end, step mean (GenPwr)"),
        Signal("gen_reactive_power_var", "var", 1, "reactive power to the grid, step mean (GenQ)"),
        Signal("stator_power_w", "W", 1, "stator active power, step mean"),
        Signal("stator_reactive_power_var", "var", 1, "stator reactive power, step mean"),
        Signal("rotor_power_w", "W", 1, "rotor terminal power into the RSC, step mean"),
        Signal("gsc_power_w", "W", 1, "GSC AC power from the DC link, step mean"),
        Signal("gsc_reactive_power_var", "var", 1, "GSC reactive power at the LV voltage, step mean"),
        Signal("dc_link_voltage_v", "V", 1, "DC-link voltage (Udc)"),
        Signal("dc_link_current_a", "A", 1, "DC current at the GSC, step mean"),
        Signal("stator_current_d_a", "A", 1, "stator current d, stator-flux frame"),
        Signal("stator_current_q_a", "A", 1, "stator current q, stator-flux frame"),
        Signal("stator_voltage_d_v", "V", 1, "stator voltage d, stator-flux frame"),
        Signal("stator_voltage_q_v", "V", 1, "stator voltage q, stator-flux frame"),
        Signal("rotor_current_d_a", "A", 1, "rotor current d (rotor side), stator-flux frame"),
        Signal("rotor_current_q_a", "A", 1, "rotor current q (rotor side), stator-flux frame"),
        Signal("rotor_voltage_d_v", "V", 1, "rotor voltage d (rotor side), stator-flux frame"),
        Signal("rotor_voltage_q_v", "V", 1, "rotor voltage q (rotor side), stator-flux frame"),
        Signal("gsc_current_d_a", "A", 1, "GSC current d, LV-voltage frame"),
        Signal("gsc_current_q_a", "A", 1, "GSC current q, LV-voltage frame"),
        Signal("stator_flux_wb", "Wb", 1, "stator flux magnitude (dq)"),
        Signal("gen_slip", "-", 1, "slip (omega - p omega_m)/omega"),
        Signal("stator_copper_loss_w", "W", 3, "stator copper loss per phase, step mean"),
        Signal("rotor_copper_loss_w", "W", 3, "rotor copper loss per phase, step mean"),
        Signal("gsc_filter_loss_w", "W", 3, "GSC filter loss per phase, step mean"),
        Signal("transformer_loss_w", "W", 3, "transformer copper loss per phase, step mean"),
        Signal("cable_loss_w", "W", 3, "cable loss per phase, step mean"),
        Signal("protection_loss_w", "W", 1, "crowbar + DC chopper dissipation, step mean"),
        Signal("electrical_loss_w", "W", 1, "all electrical losses, step mean"),
        Signal("converter_limit_flag", "-", 1,
               "limits hit in the last step: 1 RSC I, 2 RSC V, 4 GSC I, 8 GSC V, 16 crowbar, "
               "32 chopper, 64 cannot synchronise"),
        Signal("gen_connected", "-", 1, "stator connected and synchronised (0/1)"),
    )
    states = (
        Signal("network_state", "Wb|V|A", N_NET, "psi_s, psi_r, v_S, i_1, i_2, v_H, i_c (d, q)"),
        Signal("frame_angle_rad", "rad", 1, "frame angle vs the grid's nominal-frequency reference"),
        Signal("dc_link_w_v2", "V^2", 1, "W = v_dc^2"),
        Signal("controller_integrators", "-", 7, "torque, Q, rotor i_d, i_q, DC link, GSC i_d, i_q"),
        Signal("converter_voltages_v", "V", 4, "applied rotor and GSC voltages (frame)"),
        Signal("protection_state", "-", 3, "crowbar on, crowbar timer, chopper on"),
        Signal("last_inputs", "rad/s", 2, "generator speed and grid angular frequency of the last step"),
        Signal("limit_flags", "-", 1, "flags of the last step"),
        Signal("connected", "-", 1, "stator connected and synchronised (0/1)"),
        Signal("step_means", "-", NQ, "step averages of torque, powers, losses"),
        Signal("network_cache", "-", CACHE_SIZE, "discretised network (valid, grid and slip frequency, step, "
               "Phi, Gamma, fast-state gains), recomputed when they change"),
    )
    # the outputs are state functions except the speed- and voltage-dependent
    # non-electrical losses
    feedthrough = frozenset({"gen_speed_rad_s", "grid_voltage_pu"})
    Params = DFIGParams
    output_kernel = dfig_output_with_losses
    update_kernel = dfig_update

    def pack_params(self) -> np.ndarray:
        pr = self.params
        return np.concatenate([pack_dfig_params(pr), [pr.core_loss_w, pr.friction_windage_loss_w,
                                                      pr.stray_load_loss_w, pr.rated_gen_speed_rad_s,
                                                      pr.rated_torque_n_m]])

    def initial_state(self) -> np.ndarray:
        pr = self.params
        if not pr.initial_connected:
            return disconnected_state(self.pack_params(), pr.initial_gen_speed_rad_s)
        return steady_state(self.pack_params(), pr.initial_torque_n_m, pr.initial_gen_speed_rad_s,
                            pr.initial_grid_voltage_pu)


def pack_dfig_params(pr: DFIGParams) -> np.ndarray:
    p = np.zeros(N_P)
    wn = TWO_PI * pr.nominal_frequency_hz
    Ls, Lr, Lm = pr.stator_leakage_inductance_h, pr.rotor_leakage_inductance_h, pr.magnetizing_inductance_h
    Lss, Lrr = Ls + Lm, Lr + Lm
    R1, Rt2, R3 = pr.transformer_resistance_ohm
    L1, Lt2, L3 = pr.transformer_leakage_inductance_h
    vdc, C = pr.dc_link_voltage_v, pr.dc_link_capacitance_f
    ad = pr.dc_link_bandwidth_rad_s
    tc, tg = pr.rsc_current_time_constant_s, pr.gsc_current_time_constant_s
    p[P_NP] = pr.pole_pairs
    p[P_WN] = wn
    p[P_VNOM] = pr.stator_voltage_v
    p[P_RS], p[P_RR], p[P_LSS], p[P_LRR], p[P_LM] = (pr.stator_resistance_ohm, pr.rotor_resistance_ohm,
                                                     Lss, Lrr, Lm)
    p[P_U] = pr.rotor_turns_ratio
    p[P_C1] = pr.transformer_capacitance_f
    p[P_R1], p[P_L1] = R1, L1
    p[P_R2], p[P_L2] = pr.filter_resistance_ohm + Rt2, pr.filter_inductance_h + Lt2
    p[P_R3], p[P_L3] = R3, L3
    p[P_CH], p[P_RC], p[P_LC] = pr.cable_capacitance_f, pr.cable_resistance_ohm, pr.cable_inductance_h
    p[P_CDC], p[P_WREF] = C, vdc * vdc
    p[P_IRMAX], p[P_IGMAX], p[P_MMAX] = pr.rsc_current_limit_a, pr.gsc_current_limit_a, pr.max_modulation_index
    sigma_lrr = Lrr - Lm * Lm / Lss
    p[P_SLRR] = sigma_lrr
    p[P_KPR] = sigma_lrr / tc                         # eq. 4.105 with sigma L_rr
    p[P_KIR] = pr.rotor_resistance_ohm / tc
    p[P_TAUC], p[P_TAUT], p[P_TAUQ] = tc, pr.torque_loop_time_constant_s, pr.reactive_loop_time_constant_s
    p[P_LG] = p[P_L2]
    p[P_KPG] = p[P_L2] / tg                           # eq. 4.117
    p[P_KIG] = p[P_R2] / tg
    p[P_K1DC] = ad * C                                # (G_a + k_p) v_d, eqs 4.128-4.129
    p[P_K2DC] = ad * ad * C / 2.0                     # k_i v_d
    p[P_QS], p[P_QG] = pr.stator_reactive_power_setpoint_var, pr.gsc_reactive_power_setpoint_var
    p[P_RCB] = pr.crowbar_resistance_ohm
    p[P_ITRIP], p[P_IREL] = pr.crowbar_trip_current_a, pr.crowbar_release_current_a
    p[P_CBTMIN] = pr.crowbar_min_time_s
    p[P_WCB] = pr.crowbar_trip_dc_voltage_v ** 2
    p[P_WCHON], p[P_WCHOFF] = pr.chopper_on_voltage_v ** 2, pr.chopper_off_voltage_v ** 2
    p[P_RCHOP] = pr.chopper_resistance_ohm
    p[P_TMAX] = pr.max_torque_n_m
    p[P_FSUB] = pr.substep_hz
    p[P_RED] = 1.0 if pr.reduced else 0.0
    p[P_RF], p[P_RT2] = pr.filter_resistance_ohm, Rt2
    p[P_PSIMIN] = 0.1 * pr.stator_voltage_v / wn
    p[P_VMIN] = 0.05 * pr.stator_voltage_v
    p[P_SLIPTOL] = pr.rediscretise_slip_tol_rad_s
    return p

"""Rigid rotor on a two-mass drive train (reduced SDS model).

The reduced structural dynamic system of the foundation issue (report section
4.1.2, drive-train component, with the rotor and tower rigid): a rotor inertia
J_r (blades + hub about the shaft) and a generator inertia J_g (HSS) coupled by a
torsional spring k and damper c on the low-speed side, through an ideal gearbox
of ratio N (ElastoDyn's GBoxEff = 100 % for the NREL 5-MW)::

    d psi / dt      = Omega_r
    J_r dOmega_r/dt = Q_aero - Q_s
    J_g dOmega_g/dt = (Q_s - Q_loss) / N - Q_gen - T_b
    d phi / dt      = Omega_r - Omega_g / N
    Q_s             = k phi + c (Omega_r - Omega_g / N)

phi is the shaft twist; Q_loss the gearbox loss torque (devices issue; 0 for
OpenFAST's 100 % gearbox).  ElastoDyn's DTTorSpr/DTTorDmp give k and c.  Integrated with
classical RK4 over each step, inputs held.

The shaft brake T_b acts on the generator side as Coulomb friction with stiction, of
capacity Q_brake (the input's magnitude), solved exactly for the step: the system is
linear, so RK4's step is affine in a brake torque held over the step,
x(T_b) = x(0) + T_b s (s: the step's response to a unit brake torque from rest).  The
torque that stops the generator at the end of the step is T* = -Omega_g(0) / s_g; if the
brake can give it (|T*| <= Q_brake) the disc sticks and the generator stands still,
otherwise it slips with Q_brake against the motion (as the flexible structure's brake).
With the devices in the plant Q_brake is the hydraulic brake's available Coulomb torque
(:mod:`wtsim.devices.brake`).
A braked, feathered rotor holds under its aerodynamic torque instead of creeping (the
friction regularised over 1 rad/s crept at a fraction of that).

The linear state-space structure of the structural issue replaces this block.
Reference: OpenFAST ElastoDyn (drivetrain DOF), Jonkman et al. 2009 (data).
"""
from __future__ import annotations

import numpy as np
from numba import njit
from pydantic import Field

from wtsim.sim.block import Block, Params, Signal


class DrivetrainParams(Params):
    rotor_inertia_kg_m2: float = Field(gt=0, description="rotor inertia about the shaft [kg m^2]")
    gen_inertia_kg_m2: float = Field(gt=0, description="generator inertia about the HSS [kg m^2]")
    gearbox_ratio: float = Field(ge=1, le=500)
    shaft_stiffness_n_m_rad: float = Field(gt=0, description="LSS torsional stiffness [N m/rad]")
    shaft_damping_n_m_s_rad: float = Field(ge=0, description="LSS torsional damping [N m s/rad]")
    initial_rotor_speed_rad_s: float = Field(ge=0, le=10)
    initial_shaft_torque_n_m: float = Field(ge=-1e9, le=1e9)
    initial_azimuth_rad: float = 0.0


@njit(cache=True)
def _rates(x, u, p, tb, dx):
    """State derivatives with the brake torque ``tb`` (against positive generator speed)."""
    Jr, Jg, N, k, c = p[0], p[1], p[2], p[3], p[4]
    om_r = x[1]
    om_g = x[2]
    qs = k * x[3] + c * (om_r - om_g / N)
    dx[0] = om_r
    dx[1] = (u[0] - qs) / Jr
    dx[2] = ((qs - u[3]) / N - u[1] - tb) / Jg
    dx[3] = om_r - om_g / N


@njit(cache=True)
def _rk4(x, u, p, tb, dt, out):
    """One classical RK4 step of the (linear) drive train from ``x`` into ``out`` (which may
    be ``x`` itself: each element is read before it is written)."""
    n = x.shape[0]
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    xt = np.empty(n)
    _rates(x, u, p, tb, k1)
    for i in range(n):
        xt[i] = x[i] + 0.5 * dt * k1[i]
    _rates(xt, u, p, tb, k2)
    for i in range(n):
        xt[i] = x[i] + 0.5 * dt * k2[i]
    _rates(xt, u, p, tb, k3)
    for i in range(n):
        xt[i] = x[i] + dt * k3[i]
    _rates(xt, u, p, tb, k4)
    for i in range(n):
        out[i] = x[i] + dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i])


@njit(cache=True)
def drivetrain_update(t, dt, x, u, p):
    n = x.shape[0]
    _rk4(x, u, p, 0.0, dt, x)
    t_cap = abs(u[2])
    if t_cap > 0.0:
        # response to a unit brake torque held over the step, from rest and without inputs
        z = np.zeros(n)
        zu = np.zeros(4)
        sn = np.empty(n)
        _rk4(z, zu, p, 1.0, dt, sn)
        tq = -x[2] / sn[2]                     # stops the generator at the end of the step
        if tq > t_cap:
            tq = t_cap
        elif tq < -t_cap:
            tq = -t_cap
        for i in range(n):
            x[i] += tq * sn[i]
        if tq > -t_cap and tq < t_cap:
            x[2] = 0.0                         # stuck (exact up to rounding)
    x[0] = x[0] % (2 * np.pi)


@njit(cache=True)
def drivetrain_output(t, x, u, y, p):
    N, k, c = p[2], p[3], p[4]
    qs = k * x[3] + c * (x[1] - x[2] / N)
    y[0] = x[1]
    y[1] = x[2]
    y[2] = x[0]
    y[3] = qs
    y[4] = qs * x[1]


class TwoMassDrivetrain(Block):
    """Rigid rotor, torsionally flexible shaft, gearbox and generator inertia."""

    inputs = (
        Signal("aero_torque_n_m", "N*m", 1, "aerodynamic rotor torque"),
        Signal("gen_torque_n_m", "N*m", 1, "generator air-gap torque (HSS)"),
        Signal("hss_brake_torque_n_m", "N*m", 1, "shaft brake torque (HSS, magnitude)"),
        Signal("gbx_loss_torque_n_m", "N*m", 1, "gearbox loss torque (LSS side, in the sense of rotation)"),
    )
    outputs = (
        Signal("rotor_speed_rad_s", "rad/s", 1, "rotor (LSS) speed"),
        Signal("gen_speed_rad_s", "rad/s", 1, "generator (HSS) speed"),
        Signal("rotor_azimuth_rad", "rad", 1, "azimuth of blade 1, 0..2pi"),
        Signal("lss_torque_n_m", "N*m", 1, "low-speed shaft torque"),
        Signal("shaft_power_w", "W", 1, "low-speed shaft power"),
    )
    states = (
        Signal("rotor_azimuth_rad", "rad", 1, "azimuth"),
        Signal("rotor_speed_rad_s", "rad/s", 1, "rotor speed"),
        Signal("gen_speed_rad_s", "rad/s", 1, "generator speed (HSS)"),
        Signal("shaft_twist_rad", "rad", 1, "LSS torsional deflection"),
    )
    Params = DrivetrainParams
    output_kernel = drivetrain_output
    update_kernel = drivetrain_update

    def pack_params(self) -> np.ndarray:
        p = self.params
        return np.array([p.rotor_inertia_kg_m2, p.gen_inertia_kg_m2, p.gearbox_ratio,
                         p.shaft_stiffness_n_m_rad, p.shaft_damping_n_m_s_rad])

    def initial_state(self) -> np.ndarray:
        p = self.params
        w = p.initial_rotor_speed_rad_s
        return np.array([p.initial_azimuth_rad, w, w * p.gearbox_ratio,
                         p.initial_shaft_torque_n_m / p.shaft_stiffness_n_m_rad])

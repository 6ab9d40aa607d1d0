"""Scheduled linear structural dynamic system (SDS) block (report section 4.1, eqs. 4.21-4.27).

:class:`LinearStructure` runs the discrete fixed-frame models of a
:class:`~.working_points.WorkingPointSet` in deviation variables around the two
working points that surround the actual rotor speed and pitch, and replaces the
rigid two-mass drive train (:mod:`.drivetrain`) in closed loop.  Per step
(eqs. 4.21 and 4.24):

    v_k      = aerodynamic element loads, HSS torque = generator torque (+ the
               brake: Coulomb friction with stiction, solved exactly for the linear
               step, :func:`_brake_step`), blade pitch angles
    eps_k    = T_v^-1(psi_k) v_k                     (demodulation, 3-term series)
    q^W_k+1  = F^W q^W_k + Gamma^W (eps_k - epsbar^W)       W = W_dn, W_up
    eta^W_k  = etabar^W + C^W q^W_k (+ D^W on the pitch inputs)
    y_k      = T_y(psi_k) (w_dn eta^W_dn + w_up eta^W_up)    (remodulation, blending)

with the state re-initialisation of eq. 4.24 when the pair changes (see
:mod:`.working_points`).  The blade weight needs no input: in multi-blade
coordinates it is a constant load whose response is part of the working
point's mean etabar (its cosine and sine parts), and the remodulation turns it
into the 1P gravity loads of each blade.  At the start both models are set to
the same physical state, the equilibrium interpolated at the initial rotor
speed and pitch (q^W_dn = w q^W_dn_(up,dn), q^W_up = (1 - w) q^W_up_(dn,up),
eq. 4.23's deviations); the report initialises both with 0, which puts the two
models at different rotor speeds and lets the blended speed -- the scheduling
variable -- drift.  The rotor azimuth is a non-linear state integrated
alongside (trapezoidal rule on the blended rotor speed), so large rotations are
exact while the linear models carry the small deviations (shaft twist, rotor
and generator speed deviations, tower, blades).  Outputs that depend directly on
the loads (the accelerations) are evaluated at the end of each update with the
step's held input and held until the next one (the value at t_k+1^- of the
zero-order-hold solution), so the block has no feedthrough of the loads and no
algebraic loop with the aerodynamics; only ``blade_pitch_rad`` feeds through
(setting angles and the blending weights).

Inputs: ``elem_normal_force_n_m``, ``elem_lead_force_n_m`` (per unit span,
downwind / in the direction of rotation) and ``elem_pitch_moment_n`` (per unit
span, nose-down), 3 N each, blade-major, on the BEM's ``structural`` element
layout with the same N (:func:`wtsim.dynamics.aero.blade.element_layout`);
``aero_torque_n_m`` (used only with ``torque_source="input"``; by default the
rotor torque follows from the element lead forces), ``gen_torque_n_m`` and
``hss_brake_torque_n_m`` (HSS), ``blade_pitch_rad`` (3; the prescribed pitch DOF
and, its mean, the scheduling variable together with the block's own rotor speed),
``gbx_loss_torque_n_m`` (gearbox loss, LSS side; acts at the HSS as Q_loss / N, as in
the rigid drive train), ``tower_aero_force_fa_n`` / ``_ss_n`` (M - 2 each, horizontal
forces [N] at the tower element centres: the tower's aerodynamic drag of
:mod:`wtsim.dynamics.aero.tower_drag`) and, with a substructure (a monopile,
:mod:`.substructure`) only, ``tower_elem_force_fa_n`` / ``_ss_n`` (the same, the
hydrodynamic loads of :mod:`wtsim.dynamics.hydro`); the two are summed.

Outputs: ``elem_normal_speed_m_s``, ``elem_lead_speed_m_s`` (structural velocity
of the element load points along the out-of-plane and the motion direction,
rigid rotor rotation excluded) and ``elem_setting_angle_rad`` (pitch + elastic
torsion, to feather; the BEM's theta = twist + setting angle) and
``elem_cone_angle_rad`` (the element's elastic out-of-plane slope, downwind: the BEM
cones the element by precone + this angle) for the aerodynamics; ``rotor_speed_rad_s``, ``gen_speed_rad_s``, ``rotor_azimuth_rad``,
``lss_torque_n_m``, ``shaft_power_w`` (names of :mod:`.drivetrain`);
``tower_top_disp_fa_m`` / ``_ss_m`` (TTDspFA/SS), ``tower_top_acc_fa_m_s2`` /
``_ss_m_s2`` (YawBrTAxp/Ayp), ``blade_tip_oop_m`` / ``blade_tip_ip_m`` (3,
OoPDefl/IPDefl), ``blade_root_myc_n_m`` / ``blade_root_mxc_n_m`` (3, RootMyc/Mxc in
cone coordinates), ``tower_base_my_n_m`` / ``_mx_n_m`` (TwrBsMyt/Mxt),
``yaw_defl_rad``, ``yaw_defl_rate_rad_s`` (the yaw DOF: elastic deflection of the yaw
bearing and drive, a spring, on top of the nacelle yaw set by the yaw devices), tower element speeds and accelerations
(fore-aft and side-side, M - 2 each, for the hydrodynamics) and
``sds_working_point`` (the fractional working-point index xi).  With a substructure the
tower chain starts at the mudline (the M - 2 elements include the pile's),
``tower_base_m*_n_m`` are the moments at the tower-base flange and ``mudline_my_n_m`` /
``mudline_mx_n_m`` the pile's at the mudline.

States: azimuth, index of the lower working point, the blending weight, the
blended rotor and generator speeds (the scheduling variable and the brake's
slip speed), the two reduced model state vectors (fixed frame, 53 each by
default: 26 positions -- 6 tower modes, yaw, shaft twist, 3 x 6 blade modes in
multi-blade coordinates -- and 27 rates incl. the generator's) and the held
accelerations of both models.  The output order is: the direct linear outputs
in the working-point set's order, the held accelerations, then
``rotor_azimuth_rad``, ``shaft_power_w``, ``sds_working_point`` (connect by name).

:func:`bench_structure_update` times one output + update (both models,
demodulation, remodulation).

References: report section 4.1.4; OpenFAST ElastoDyn output conventions
(TTDspFA, OoPDefl1, RootMyc1, TwrBsMyt, LSShftTq); Bir 2008.
"""
from __future__ import annotations

import math
import time
from typing import Literal

import numpy as np
from numba import njit
from pydantic import Field

from wtsim.dynamics.structure.working_points import (HELD_OUTPUTS, WorkingPointSet, build_working_points,
                                                     schedule_coordinate, schedule_pair)
from wtsim.sim.block import Block, Params, Signal

__all__ = ["LinearStructureParams", "LinearStructure", "bench_structure_update"]

# header of the packed parameter vector
(H_L, H_N, H_M, H_ND, H_NH, H_NEL, H_NT, H_NTI, H_NTO, H_DT, H_GEAR, H_SEL, H_NSU, H_NPA, H_NFU,
 H_IRS, H_IGS, H_ILSS, H_NOUT, H_OFF_WPOM, H_OFF_WPTH, H_OFF_TRI, H_OFF_TRO, H_OFF_PCOL, H_OFF_WP,
 H_WPSIZE, H_HYD) = range(27)
HEADER = 32

# block output names (in order) and the linear output they come from
_ELEM_OUT = (("elem_normal_speed_m_s", "elem_normal_speed", "m/s", "structural out-of-plane speed of the element load point, downwind"),
             ("elem_lead_speed_m_s", "elem_lead_speed", "m/s", "structural speed of the element load point in the direction of rotation"),
             ("elem_setting_angle_rad", "elem_setting_angle", "rad", "pitch + elastic torsion at the element (to feather)"),
             ("elem_cone_angle_rad", "elem_cone_angle", "rad", "elastic cone of the element: its bending slope out of plane, downwind"))
_SCALAR_OUT = (("rotor_speed_rad_s", "rotor_speed", "rad/s", "rotor (LSS) speed"),
               ("gen_speed_rad_s", "gen_speed", "rad/s", "generator (HSS) speed"),
               ("rotor_azimuth_rad", None, "rad", "azimuth of blade 1, 0..2pi (0 = up)"),
               ("lss_torque_n_m", "lss_torque", "N*m", "low-speed shaft torque (LSShftTq)"),
               ("shaft_power_w", None, "W", "low-speed shaft power"),
               ("tower_top_disp_fa_m", "tower_top_disp_fa", "m", "tower-top fore-aft displacement (TTDspFA)"),
               ("tower_top_disp_ss_m", "tower_top_disp_ss", "m", "tower-top side-side displacement (TTDspSS)"),
               ("tower_top_acc_fa_m_s2", "tower_top_acc_fa", "m/s^2", "tower-top fore-aft acceleration (YawBrTAxp)"),
               ("tower_top_acc_ss_m_s2", "tower_top_acc_ss", "m/s^2", "tower-top side-side acceleration (YawBrTAyp)"))
_BLADE_OUT = (("blade_tip_oop_m", "blade_tip_oop", "m", "out-of-plane tip deflection (OoPDefl)"),
              ("blade_tip_ip_m", "blade_tip_ip", "m", "in-plane tip deflection (IPDefl)"),
              ("blade_root_myc_n_m", "blade_root_myc", "N*m", "blade root out-of-plane moment (RootMyc)"),
              ("blade_root_mxc_n_m", "blade_root_mxc", "N*m", "blade root in-plane moment (RootMxc)"))
_FIXED_OUT = (("tower_base_my_n_m", "tower_base_my", "N*m", "tower base fore-aft moment (TwrBsMyt)"),
              ("tower_base_mx_n_m", "tower_base_mx", "N*m", "tower base side-side moment (TwrBsMxt)"),
              ("yaw_defl_rad", "yaw_angle", "rad", "elastic yaw deflection of the yaw bearing / drive"),
              ("yaw_defl_rate_rad_s", "yaw_rate", "rad/s", "elastic yaw deflection rate"))
_TOWER_OUT = (("tower_elem_speed_fa_m_s", "tower_elem_speed_fa", "m/s", "tower element fore-aft speeds"),
              ("tower_elem_speed_ss_m_s", "tower_elem_speed_ss", "m/s", "tower element side-side speeds"),
              ("tower_elem_acc_fa_m_s2", "tower_elem_acc_fa", "m/s^2", "tower element fore-aft accelerations"),
              ("tower_elem_acc_ss_m_s2", "tower_elem_acc_ss", "m/s^2", "tower element side-side accelerations"))
# with a substructure (monopile) only
_SUB_OUT = (("mudline_my_n_m", "mudline_my", "N*m", "fore-aft reaction moment of the pile at the mudline"),
            ("mudline_mx_n_m", "mudline_mx", "N*m", "side-side reaction moment of the pile at the mudline"))


class LinearStructureParams(Params):
    working_points: WorkingPointSet
    initial_rotor_speed_rad_s: float = Field(1.2671, ge=0, le=10)
    initial_pitch_rad: float = Field(0.0, ge=-0.5, le=1.7)
    initial_azimuth_rad: float = 0.0
    selection: Literal["continuous", "report"] = "continuous"


# ------------------------------------------------------------------ kernels
# Per working point, the packed block holds (row-major):  FG = [F Gamma] (n x (n+m)),
# Cd (nd x n), Dp (nd x 3, pitch feedthrough), CH = [C D] of the held outputs (nh x (n+m)),
# epsbar (m), etabar_direct (nd), etabar_held - D_held epsbar (nh), q_(i-1,i) (n), q_(i+1,i) (n),
# Gamma epsbar (n).  The kernels address them by offset (no array views: cheaper).
X0 = 5          # state: psi, i_dn, w_up, Omega, omega_gen, q_dn, q_up, held_dn, held_up


@njit(cache=True)
def _offsets(p, i):
    n, m = int(p[H_N]), int(p[H_M])
    nd, nh = int(p[H_ND]), int(p[H_NH])
    o_fg = int(p[H_OFF_WP]) + i * int(p[H_WPSIZE])
    o_cd = o_fg + n * (n + m)
    o_dp = o_cd + nd * n
    o_ch = o_dp + nd * 3
    o_eb = o_ch + nh * (n + m)
    o_etd = o_eb + m
    o_eth = o_etd + nd
    o_ddn = o_eth + nh
    o_dup = o_ddn + n
    o_gb = o_dup + n
    return o_fg, o_cd, o_dp, o_ch, o_eb, o_etd, o_eth, o_ddn, o_dup, o_gb


@njit(cache=True, fastmath=True)
def _gemv(p, off, rows, cols, x, out, w, add):
    """out = (out if add else 0) + w A x, A = p[off:off + rows cols] row-major (four rows at a time)."""
    A = p[off:off + rows * cols].reshape((rows, cols))
    r = 0
    while r + 4 <= rows:
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        a3 = 0.0
        for j in range(cols):
            xj = x[j]
            a0 += A[r, j] * xj
            a1 += A[r + 1, j] * xj
            a2 += A[r + 2, j] * xj
            a3 += A[r + 3, j] * xj
        if add:
            out[r] += w * a0
            out[r + 1] += w * a1
            out[r + 2] += w * a2
            out[r + 3] += w * a3
        else:
            out[r] = w * a0
            out[r + 1] = w * a1
            out[r + 2] = w * a2
            out[r + 3] = w * a3
        r += 4
    while r < rows:
        acc = 0.0
        for j in range(cols):
            acc += A[r, j] * x[j]
        if add:
            out[r] += w * acc
        else:
            out[r] = w * acc
        r += 1


@njit(cache=True, fastmath=True)
def _row_dot(p, off, x, n):
    a = p[off:off + n]
    acc = 0.0
    for j in range(n):
        acc += a[j] * x[j]
    return acc


@njit(cache=True)
def _speed(x, p, w_up):
    """Blended rotor speed and generator speed from the state."""
    n = int(p[H_N])
    i0 = int(x[1])
    irs, igs = int(p[H_IRS]), int(p[H_IGS])
    o0 = _offsets(p, i0)
    o1 = _offsets(p, i0 + 1)
    q0 = x[X0:X0 + n]
    q1 = x[X0 + n:X0 + 2 * n]
    om = ((1 - w_up) * (p[o0[5] + irs] + _row_dot(p, o0[1] + irs * n, q0, n))
          + w_up * (p[o1[5] + irs] + _row_dot(p, o1[1] + irs * n, q1, n)))
    og = ((1 - w_up) * (p[o0[5] + igs] + _row_dot(p, o0[1] + igs * n, q0, n))
          + w_up * (p[o1[5] + igs] + _row_dot(p, o1[1] + igs * n, q1, n)))
    return om, og


@njit(cache=True)
def _mean_pitch(u, p):
    o = 9 * int(p[H_NEL]) + 3
    return (u[o] + u[o + 1] + u[o + 2]) / 3.0


@njit(cache=True)
def _xi(om, u, p):
    L = int(p[H_L])
    a, b = int(p[H_OFF_WPOM]), int(p[H_OFF_WPTH])
    return schedule_coordinate(om, _mean_pitch(u, p), p[a:a + L], p[b:b + L], int(p[H_NSU]),
                               int(p[H_NPA]), int(p[H_SEL]))


@njit(cache=True)
def structure_output(t, x, u, y, p):
    n, nd, nh = int(p[H_N]), int(p[H_ND]), int(p[H_NH])
    xi = _xi(x[3], u, p)
    i0 = int(x[1])
    w = min(max(xi - i0, 0.0), 1.0)
    psi = x[0]
    # demodulated pitch (the only feedthrough)
    o = 9 * int(p[H_NEL]) + 3
    pc = int(p[H_OFF_PCOL])
    a, b_, c = u[o], u[o + 1], u[o + 2]
    c0, s0 = math.cos(psi), math.sin(psi)
    c1, s1 = math.cos(psi + 2.0943951023931953), math.sin(psi + 2.0943951023931953)
    c2, s2 = math.cos(psi + 4.1887902047863905), math.sin(psi + 4.1887902047863905)
    ep0 = (a + b_ + c) / 3.0
    ep1 = 2.0 / 3.0 * (a * c0 + b_ * c1 + c * c2)
    ep2 = 2.0 / 3.0 * (a * s0 + b_ * s1 + c * s2)
    # the direct outputs occupy y[0:nd] in the linear order: eta is computed in place
    eta = y[:nd]
    for r in range(nd):
        eta[r] = 0.0
    dp = np.empty(3)
    for side in range(2):
        ww = (1.0 - w) if side == 0 else w
        of = _offsets(p, i0 + side)
        q = x[X0 + side * n:X0 + (side + 1) * n]
        dp[0] = ep0 - p[of[4] + int(p[pc])]
        dp[1] = ep1 - p[of[4] + int(p[pc + 1])]
        dp[2] = ep2 - p[of[4] + int(p[pc + 2])]
        _gemv(p, of[1], nd, n, q, eta, ww, True)
        _gemv(p, of[2], nd, 3, dp, eta, ww, True)
        et = p[of[5]:of[5] + nd]
        for r in range(nd):
            eta[r] += ww * et[r]
    lss = eta[int(p[H_ILSS])]
    om = eta[int(p[H_IRS])]
    # remodulation y = T_y(psi) eta of the per-blade triples, in place
    ot = int(p[H_OFF_TRO])
    for k in range(int(p[H_NTO])):
        i_a, i_b, i_c = int(p[ot + 3 * k]), int(p[ot + 3 * k + 1]), int(p[ot + 3 * k + 2])
        x0, xc, xs = eta[i_a], eta[i_b], eta[i_c]
        eta[i_a] = x0 + xc * c0 + xs * s0
        eta[i_b] = x0 + xc * c1 + xs * s1
        eta[i_c] = x0 + xc * c2 + xs * s2
    h0 = X0 + 2 * n
    for r in range(nh):
        y[nd + r] = (1.0 - w) * x[h0 + r] + w * x[h0 + nh + r]
    y[nd + nh] = psi
    y[nd + nh + 1] = lss * om
    y[nd + nh + 2] = xi


@njit(cache=True)
def structure_update(t, dt, x, u, p):
    n, m, nh = int(p[H_N]), int(p[H_M]), int(p[H_NH])
    L = int(p[H_L])
    om0 = x[3]
    xi = _xi(om0, u, p)
    i_new, w_new = schedule_pair(xi, L)
    i_old = int(x[1])
    q_dn = x[X0:X0 + n]
    q_up = x[X0 + n:X0 + 2 * n]
    if i_new != i_old:
        # eq. 4.24 in single steps (as working_points.reinitialise)
        i = i_old
        while i < i_new:
            od = _offsets(p, i + 1)[8]
            for k in range(n):
                q_dn[k] = q_up[k]
                q_up[k] = q_dn[k] - p[od + k]
            i += 1
        while i > i_new:
            od = _offsets(p, i)[7]
            for k in range(n):
                q_up[k] = q_dn[k]
                q_dn[k] = q_up[k] - p[od + k]
            i -= 1
        x[1] = float(i_new)
    # inputs (physical -> demodulated, eq. 4.21): element loads, pitch, HSS torque
    # (generator and gearbox loss; the brake follows in _brake_step), aerodynamic torque
    z = np.empty(n + m)
    ne = int(p[H_NEL])
    o = 9 * ne
    for k in range(o):
        z[n + k] = u[k]
    z[n + o] = u[o + 3]
    z[n + o + 1] = u[o + 4]
    z[n + o + 2] = u[o + 5]
    # HSS torque: generator + the gearbox loss torque (LSS side, in the sense of rotation, as
    # the rigid drive train's (Q_s - Q_loss)/N); the brake is added after the step (below)
    col = n + o + 3
    z[col] = u[o + 1] + u[o + 6] / p[H_GEAR]
    t_brake = abs(u[o + 2])
    z[n + o + 4] = u[o]
    nf = m - o - 5                     # tower element forces (fixed frame): aero drag (+ hydro)
    hyd = p[H_HYD] > 0.5
    for k in range(nf):
        z[n + o + 5 + k] = u[o + 7 + k] + (u[o + 7 + nf + k] if hyd else 0.0)
    ot = int(p[H_OFF_TRI])
    psi = x[0]
    c0, s0 = math.cos(psi), math.sin(psi)
    c1, s1 = math.cos(psi + 2.0943951023931953), math.sin(psi + 2.0943951023931953)
    c2, s2 = math.cos(psi + 4.1887902047863905), math.sin(psi + 4.1887902047863905)
    for k in range(int(p[H_NTI])):
        i_a, i_b, i_c = n + int(p[ot + 3 * k]), n + int(p[ot + 3 * k + 1]), n + int(p[ot + 3 * k + 2])
        a, b_, c = z[i_a], z[i_b], z[i_c]
        z[i_a] = (a + b_ + c) / 3.0
        z[i_b] = 2.0 / 3.0 * (a * c0 + b_ * c1 + c * c2)
        z[i_c] = 2.0 / 3.0 * (a * s0 + b_ * s1 + c * s2)
    h0 = X0 + 2 * n
    qn = np.empty(n)
    for side in range(2):
        of = _offsets(p, i_new + side)
        q = x[X0 + side * n:X0 + (side + 1) * n]
        for j in range(n):
            z[j] = q[j]
        _gemv(p, of[0], n, n + m, z, qn, 1.0, False)      # F q + Gamma eps
        og = of[9]
        for j in range(n):
            q[j] = qn[j] - p[og + j]                       # - Gamma epsbar
            z[j] = q[j]
        hx = x[h0 + side * nh:h0 + (side + 1) * nh]
        _gemv(p, of[3], nh, n + m, z, hx, 1.0, False)
        oe = of[6]
        for r in range(nh):
            hx[r] += p[oe + r]
    x[2] = w_new
    if t_brake > 0.0:
        _brake_step(x, p, i_new, w_new, col, t_brake)
    om1, og1 = _speed(x, p, w_new)
    x[3] = om1
    x[4] = og1
    x[0] = (x[0] + 0.5 * dt * (om0 + om1)) % (2.0 * np.pi)


@njit(cache=True)
def _brake_step(x, p, i0, w, col, t_brake):
    """The shaft brake as Coulomb friction with stiction, exact for the linear step: the
    generator speed at the end of the step without the brake, og, and its sensitivity to an
    HSS torque held over the step, s = d og / d T (both models, blended), give the torque
    that stops the generator within the step, T = -og / s.  If the brake can give it
    (|T| <= T_brake) the disc sticks and the generator stands still; otherwise it slips with
    T_brake against the motion.  The torque is then added to both models' states and held
    outputs (all linear in the input)."""
    n, m, nh = int(p[H_N]), int(p[H_M]), int(p[H_NH])
    igs = int(p[H_IGS])
    nz = n + m
    h0 = X0 + 2 * n
    og = _speed(x, p, w)[1]
    sens = 0.0
    for side in range(2):
        of = _offsets(p, i0 + side)
        c_row = of[1] + igs * n
        ds = 0.0
        for j in range(n):
            ds += p[c_row + j] * p[of[0] + j * nz + col]
        sens += ((1.0 - w) if side == 0 else w) * ds
    if sens == 0.0:
        return
    tq = -og / sens
    if tq > t_brake:
        tq = t_brake
    elif tq < -t_brake:
        tq = -t_brake
    for side in range(2):
        of = _offsets(p, i0 + side)
        q = x[X0 + side * n:X0 + (side + 1) * n]
        hx = x[h0 + side * nh:h0 + (side + 1) * nh]
        for r in range(nh):
            row = of[3] + r * nz
            acc = p[row + col]
            for j in range(n):
                acc += p[row + j] * p[of[0] + j * nz + col]
            hx[r] += acc * tq
        for j in range(n):
            q[j] += p[of[0] + j * nz + col] * tq


# ------------------------------------------------------------------ block
class LinearStructure(Block):
    """Scheduled linear structural model (rotor, drive train, tower) in multi-blade coordinates."""

    Params = LinearStructureParams
    feedthrough = frozenset({"blade_pitch_rad"})
    output_kernel = structure_output
    update_kernel = structure_update

    def __init__(self, name: str, params: LinearStructureParams, rate: int = 1,
                 connect: dict | None = None) -> None:
        # the signal sizes depend on the parameters: make them known before the base class checks
        if isinstance(params, LinearStructureParams):
            object.__setattr__(self, "params", params)
        super().__init__(name, params, rate, connect)

    # ------------------------------------------------------------- signals
    @property
    def _n_el(self) -> int:
        return int(self.params.working_points.meta["n_blade_elements"])

    @property
    def _n_tw(self) -> int:
        return int(self.params.working_points.meta["n_tower_elements"]) - 2

    @property
    def inputs(self):
        n3 = 3 * self._n_el
        return (
            Signal("elem_normal_force_n_m", "N/m", n3, "aerodynamic normal force per unit span, downwind"),
            Signal("elem_lead_force_n_m", "N/m", n3, "aerodynamic lead force per unit span, direction of rotation"),
            Signal("elem_pitch_moment_n", "N*m/m", n3, "aerodynamic pitching moment per unit span, nose-down"),
            Signal("aero_torque_n_m", "N*m", 1, "aerodynamic rotor torque (used with torque_source='input')"),
            Signal("gen_torque_n_m", "N*m", 1, "generator air-gap torque (HSS)"),
            Signal("hss_brake_torque_n_m", "N*m", 1, "shaft brake torque (HSS, magnitude)"),
            Signal("blade_pitch_rad", "rad", 3, "blade pitch angles (prescribed pitch DOF, scheduling)"),
            Signal("gbx_loss_torque_n_m", "N*m", 1, "gearbox loss torque (LSS side, in the sense of rotation)"),
        ) + self._force_inputs()

    @property
    def _has_hydro(self) -> bool:
        return bool(self.params.working_points.meta.get("has_substructure", False))

    def _force_inputs(self):
        """Horizontal forces at the tower element centres: the tower's aerodynamic drag and,
        with a substructure, the hydrodynamic loads (summed into the model's tower force
        inputs)."""
        nt = self._n_tw
        sig = (Signal("tower_aero_force_fa_n", "N", nt, "aerodynamic drag on each tower element, fore-aft"),
               Signal("tower_aero_force_ss_n", "N", nt, "aerodynamic drag on each tower element, side-side"))
        if self._has_hydro:
            sig += (Signal("tower_elem_force_fa_n", "N", nt, "hydrodynamic fore-aft force on each tower element"),
                    Signal("tower_elem_force_ss_n", "N", nt, "hydrodynamic side-side force on each tower element"))
        return sig

    @property
    def outputs(self):
        """Direct linear outputs first (in the working-point set's order), then the held
        accelerations, then azimuth, shaft power and the working-point coordinate."""
        wps = self.params.working_points
        table = {lin: (nm, unit, desc) for nm, lin, unit, desc in
                 _ELEM_OUT + _SCALAR_OUT + _BLADE_OUT + _FIXED_OUT + _TOWER_OUT + _SUB_OUT if lin is not None}
        order, count = [], {}
        for nm in wps.output_names:
            if nm not in count:
                order.append(nm)
            count[nm] = count.get(nm, 0) + 1
        direct = [nm for nm in order if nm not in HELD_OUTPUTS]
        held = [nm for nm in order if nm in HELD_OUTPUTS]
        out = [Signal(table[nm][0], table[nm][1], count[nm], table[nm][2]) for nm in direct + held]
        out += [Signal("rotor_azimuth_rad", "rad", 1, "azimuth of blade 1, 0..2pi (0 = up)"),
                Signal("shaft_power_w", "W", 1, "low-speed shaft power"),
                Signal("sds_working_point", "-", 1, "fractional working-point index of the blending")]
        return tuple(out)

    @property
    def states(self):
        n = self.params.working_points.n_states
        nh = len(self._held_rows())
        return (Signal("rotor_azimuth_rad", "rad", 1, "azimuth (non-linear state)"),
                Signal("sds_pair_index", "-", 1, "index of the lower working point"),
                Signal("sds_weight", "-", 1, "blending weight of the upper working point"),
                Signal("sds_rotor_speed_rad_s", "rad/s", 1, "blended rotor speed (scheduling variable)"),
                Signal("sds_gen_speed_rad_s", "rad/s", 1, "blended generator speed (brake)"),
                Signal("sds_state_dn", "-", n, "state deviations of the lower model"),
                Signal("sds_state_up", "-", n, "state deviations of the upper model"),
                Signal("sds_held_dn", "-", nh, "held accelerations of the lower model"),
                Signal("sds_held_up", "-", nh, "held accelerations of the upper model"))

    def n_inputs(self) -> int:
        return int(sum(s.size for s in self.inputs))

    def n_outputs(self) -> int:
        return int(sum(s.size for s in self.outputs))

    def n_states(self) -> int:
        return int(sum(s.size for s in self.states))

    # ------------------------------------------------------------- layout
    def _held_rows(self):
        wps = self.params.working_points
        return [i for i, nm in enumerate(wps.output_names) if nm in HELD_OUTPUTS]

    def _direct_rows(self):
        wps = self.params.working_points
        return [i for i, nm in enumerate(wps.output_names) if nm not in HELD_OUTPUTS]

    def output_offsets(self) -> dict:
        pos, out = 0, {}
        for s in self.outputs:
            out[s.name] = (pos, s.size)
            pos += s.size
        return out

    def _output_map(self):
        """Block output index of each linear output row."""
        wps = self.params.working_points
        offs = self.output_offsets()
        lin2blk = {}
        table = [(nm, lin) for nm, lin, _, _ in _ELEM_OUT + _SCALAR_OUT + _BLADE_OUT + _FIXED_OUT + _TOWER_OUT
                 + _SUB_OUT]
        blade_slot = {}
        for i, nm in enumerate(wps.output_names):
            blade_slot.setdefault(nm, []).append(i)
        for blk, lin in table:
            if lin is None or (blk not in offs and lin not in blade_slot):
                continue
            rows = blade_slot.get(lin, [])
            start, size = offs[blk]
            if len(rows) != size:
                raise ValueError(f"output {blk}: {len(rows)} linear rows, {size} expected")
            for k, r in enumerate(rows):
                lin2blk[r] = start + k
        return lin2blk

    def pack_params(self) -> np.ndarray:
        wps = self.params.working_points
        pr = self.params
        L, n = wps.n_points, wps.n_states
        m = len(wps.input_names)
        direct, held = self._direct_rows(), self._held_rows()
        nd, nh = len(direct), len(held)
        lin2blk = self._output_map()
        if ([lin2blk[r] for r in direct] != list(range(nd))
                or [lin2blk[r] for r in held] != list(range(nd, nd + nh))):
            raise RuntimeError("block outputs are not in the linear order")
        ne = self._n_el
        # triples of the direct outputs, in the direct-output numbering
        pos = {r: k for k, r in enumerate(direct)}
        tro = np.array([[pos[a], pos[b], pos[c]] for a, b, c in wps.output_triples], dtype=float)
        pitch_in = wps.input_index("pitch")
        # pitch inputs in MBC: the triple holding them (collective, cosine, sine positions)
        pt = [t for t in wps.input_triples if t[0] in pitch_in][0]
        head = np.zeros(HEADER)
        head[H_L], head[H_N], head[H_M], head[H_ND], head[H_NH] = L, n, m, nd, nh
        head[H_NEL], head[H_NT] = ne, self._n_tw
        head[H_NTI], head[H_NTO] = len(wps.input_triples), len(tro)
        head[H_DT] = wps.dt
        head[H_GEAR] = wps.meta["gearbox_ratio"]
        head[H_SEL] = 0 if pr.selection == "continuous" else 1
        head[H_NSU], head[H_NPA], head[H_NFU] = wps.n_startup, wps.n_partial, wps.n_full
        head[H_IRS] = direct.index(int(wps.output_index("rotor_speed")[0]))
        head[H_IGS] = direct.index(int(wps.output_index("gen_speed")[0]))
        head[H_ILSS] = direct.index(int(wps.output_index("lss_torque")[0]))
        head[H_NOUT] = self.n_outputs()
        head[H_HYD] = 1.0 if self._has_hydro else 0.0
        parts = [head]
        cur = HEADER

        def push(a):
            nonlocal cur
            a = np.asarray(a, float).ravel()
            parts.append(a)
            start = cur
            cur += a.size
            return start

        head[H_OFF_WPOM] = push(wps.omega)
        head[H_OFF_WPTH] = push(wps.pitch)
        head[H_OFF_TRI] = push(np.asarray(wps.input_triples, float))
        head[H_OFF_TRO] = push(tro)
        head[H_OFF_PCOL] = push([pt[0], pt[1], pt[2]])
        head[H_OFF_WP] = cur
        size = n * (n + m) + nd * n + nd * 3 + nh * (n + m) + m + nd + nh + 3 * n
        head[H_WPSIZE] = size
        pcols = [pt[0], pt[1], pt[2]]
        for i in range(L):
            FG = np.hstack([wps.F[i], wps.G[i]])
            Cd = wps.C[i][direct]
            Dp = wps.D[i][direct][:, pcols]
            CH = np.hstack([wps.C[i][held], wps.D[i][held]])
            eth = wps.etabar[i][held] - wps.D[i][held] @ wps.ebar[i]
            blk = np.concatenate([FG.ravel(), Cd.ravel(), Dp.ravel(), CH.ravel(), wps.ebar[i],
                                  wps.etabar[i][direct], eth, wps.dev_dn[i], wps.dev_up[i],
                                  wps.G[i] @ wps.ebar[i]])
            assert blk.size == size
            push(blk)
        return np.ascontiguousarray(np.concatenate(parts))

    def initial_state(self) -> np.ndarray:
        pr = self.params
        wps = pr.working_points
        n = wps.n_states
        nh = len(self._held_rows())
        from wtsim.dynamics.structure.working_points import schedule_coordinate as sc
        xi = sc(pr.initial_rotor_speed_rad_s, pr.initial_pitch_rad, wps.omega, wps.pitch,
                wps.n_startup, wps.n_partial, 0 if pr.selection == "continuous" else 1)
        i, w = schedule_pair(xi, wps.n_points)
        held = [i for i, nm in enumerate(wps.output_names) if nm in HELD_OUTPUTS]
        x0 = 5
        x = np.zeros(x0 + 2 * n + 2 * nh)
        x[0] = pr.initial_azimuth_rad % (2 * np.pi)
        x[1] = i
        x[2] = w
        qd = w * wps.dev_up[i]
        qu = (1.0 - w) * wps.dev_dn[i + 1]
        x[x0:x0 + n] = qd
        x[x0 + n:x0 + 2 * n] = qu
        x[x0 + 2 * n:x0 + 2 * n + nh] = wps.etabar[i][held] + wps.C[i][held] @ qd
        x[x0 + 2 * n + nh:] = wps.etabar[i + 1][held] + wps.C[i + 1][held] @ qu
        for k, name in ((3, "rotor_speed"), (4, "gen_speed")):
            r = int(wps.output_index(name)[0])
            x[k] = ((1 - w) * (wps.etabar[i][r] + wps.C[i][r] @ qd)
                    + w * (wps.etabar[i + 1][r] + wps.C[i + 1][r] @ qu))
        return x

    # ------------------------------------------------------------- helpers
    def input_vector(self, loads: dict | None = None, gen_torque_n_m: float = 0.0, pitch_rad=0.0,
                     brake_n_m: float = 0.0, aero_torque_n_m: float = 0.0,
                     gbx_loss_n_m: float = 0.0, tower_force_fa_n=0.0, tower_force_ss_n=0.0) -> np.ndarray:
        """Block input vector from per-blade element loads ({"normal", "lead", "moment"}: (N,) or (3, N));
        the tower drag inputs are zero, the hydrodynamic ones (with a substructure) as given."""
        ne = self._n_el
        parts = []
        for k in ("normal", "lead", "moment"):
            a = np.zeros(ne) if loads is None else np.asarray(loads.get(k, np.zeros(ne)), float)
            parts.append(np.broadcast_to(a, (3, ne)).ravel())
        pitch = np.broadcast_to(np.asarray(pitch_rad, float), (3,))
        nt = self._n_tw
        extra = [np.zeros(2 * nt)]                   # tower aerodynamic drag
        if self._has_hydro:
            extra += [np.broadcast_to(np.asarray(tower_force_fa_n, float), (nt,)),
                      np.broadcast_to(np.asarray(tower_force_ss_n, float), (nt,))]
        return np.concatenate(parts + [[aero_torque_n_m, gen_torque_n_m, brake_n_m], pitch,
                                       [gbx_loss_n_m]] + extra).astype(float)

    def equilibrium_inputs(self, index: int) -> np.ndarray:
        """Block input vector in the equilibrium of working point ``index``."""
        wps = self.params.working_points
        ne = self._n_el
        eb = wps.ebar[index]
        normal = eb[wps.input_index("elem_normal")[:ne]]
        lead = eb[wps.input_index("elem_lead")[:ne]]
        mom = eb[wps.input_index("elem_moment")[:ne]]
        return self.input_vector({"normal": normal, "lead": lead, "moment": mom},
                                 float(eb[wps.input_index("hss_torque")[0]]), wps.points[index].pitch_rad,
                                 aero_torque_n_m=float(eb[wps.input_index("aero_torque")[0]]))

    # ------------------------------------------------------------- factory
    @classmethod
    def from_turbine(cls, turbine, name: str = "structure", initial_rotor_speed: float | None = None,
                     initial_pitch: float = 0.0, initial_azimuth: float = 0.0,
                     selection: str = "continuous", connect: dict | None = None,
                     working_points: WorkingPointSet | None = None, **build) -> "LinearStructure":
        """A block for ``turbine`` on ``working_points``, or on the set that ``build`` options (``points``,
        the working points, among them) make with :func:`.working_points.build_working_points`."""
        wps = working_points or build_working_points(turbine, **build)
        if initial_rotor_speed is None:
            op = turbine.process.operation
            initial_rotor_speed = op.rated_gen_speed_rad_s / turbine.deck.gearbox_ratio
        return cls(name, LinearStructureParams(working_points=wps, initial_rotor_speed_rad_s=initial_rotor_speed,
                                               initial_pitch_rad=initial_pitch, initial_azimuth_rad=initial_azimuth,
                                               selection=selection), connect=connect)


# ------------------------------------------------------------------ benchmark
def bench_structure_update(wps: WorkingPointSet, n: int = 20000) -> float:
    """Microseconds per step of :class:`LinearStructure` on the working-point set ``wps`` (output
    kernel + update kernel: demodulation, two reduced fixed-frame models, blending,
    remodulation) near rated (1.1 rad/s)."""
    blk = LinearStructure("structure", LinearStructureParams(working_points=wps, initial_rotor_speed_rad_s=1.1))
    p = blk.pack_params()
    x = blk.initial_state()
    i = int(x[1])
    u = blk.equilibrium_inputs(i)
    y = np.zeros(blk.n_outputs())
    dt = blk.params.working_points.dt
    for _ in range(10):
        structure_output(0.0, x, u, y, p)
        structure_update(0.0, dt, x, u, p)
    best = np.inf
    reps = 5
    mm = max(1, n // reps)
    for _ in range(reps):
        t0 = time.perf_counter()
        for _k in range(mm):
            structure_output(0.0, x, u, y, p)
            structure_update(0.0, dt, x, u, p)
        best = min(best, (time.perf_counter() - t0) / mm)
    return 1e6 * best

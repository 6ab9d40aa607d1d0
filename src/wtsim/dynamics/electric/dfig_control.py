"""The DFIG's converter controls, protection and controlled steady state (electric conversion
system ECS, report section 4.5, eqs 4.85-4.129).

One control period of the rotor-side and grid-side converter controls with their current
and voltage limits, the crowbar and the DC chopper (:func:`control_step`), and the
controlled steady state into which the stator is synchronised when the contactor closes
(:func:`synchronise`, :func:`steady_state`: the block's initial state).  The machine and
network they act on: :mod:`wtsim.dynamics.electric.dfig_machine`,
:mod:`wtsim.dynamics.electric.dfig_network`.

Converters (report 4.5.3): average models, i.e. controlled voltage sources equal to
their reference (switching-function model with the harmonics filtered), the reference
held over one control period (zero-order hold, the PWM period), limited to the
linear modulation range |v_ac| <= m v_dc / sqrt(2) (line RMS), rotor voltage referred
by the rotor/stator turns ratio.

Rotor-side control (stator-flux oriented, eqs 4.85-4.105)
--------------------------------------------------------
The d axis follows the measured stator flux psi_s.  With psi_qs = 0::

    v_r = -(R_r + sigma L_rr s) i_r - j omega_slip sigma L_rr i_r + j omega_slip (L_m/L_ss) psi_s
    T_e = -p (L_m/L_ss) psi_s i_qr ,   Q_s ~ -omega psi_s (psi_s + L_m i_dr)/L_ss   (4.85-4.89)

Inner loops: the cross-coupling terms are added to the PI outputs (4.100-4.102) and the
remaining plant i_r/v_r' = -1/(R_r + sigma L_rr s) is controlled by the IMC PI of
eqs 4.103-4.105, v_r' = -(kp e + ki int e), kp = sigma L_rr / tau_c, ki = R_r / tau_c
(closed loop 1/(1 + tau_c s), eq. 4.96).  The report writes L_r; the process
inductance of the rotor-current loop is the transient inductance sigma L_rr
(Petersson 2005, ch. 4; Abad et al. 2011, ch. 7), which is used.  Outer loops
(master-slave, report Figs 4.51-4.52) for torque and stator reactive power: IMC PI on
the closed inner loop K/(1 + tau_c s), i_ref = (tau_c/tau_o e + int e / tau_o) / K,
gain K scheduled with the stator-voltage flux estimate |v_s|/omega; the d loop adds
the magnetising feed-forward -|v_s|/(omega L_m).  The torque set-point is the
controller's demanded generator torque, limited to 0..max_torque.

Contactor: open, the stator breaker is open and machine and converters are
de-energised (torque and powers 0, DC link charged).  On closing, the stator is
synchronised ideally (in one step) into the controlled steady state at zero torque,
from which the torque loop takes over; outside the converter's slip range (about
|s| < 0.4 with the NREL 5-MW data) it stays open and flags 64.

Grid-side control (grid-voltage oriented, eqs 4.112-4.129)
---------------------------------------------------------
Frame along the LV voltage v_S.  Inner current loops with cross-coupling and voltage
feed-forward, IMC PI kp = L_2/tau_g, ki = R_2/tau_g (4.114-4.117; the transcription's
cross-term signs are garbled, those following from the frame convention are used).
DC link with the energy-like state W = v_dc^2 (4.119-4.121), (C/2) dW/dt = P_r - P_g.
Outer loop with active damping G_a and the IMC PI of eqs 4.124-4.129, written in power
(multiplied by v_d, identical at nominal voltage, independent of the voltage in a
dip): P_ref = P_r + alpha_d C (W - W_ref) + (alpha_d^2 C / 2) int (W - W_ref), i.e.
(G_a + kp) v_d = alpha_d C and ki v_d = alpha_d^2 C / 2, which places a double pole at
-alpha_d; the active-damping term acts on W - W_ref (the constant G_a W_ref would
otherwise be carried by the integrator).  The feed-forward is the rotor power P_r to
the d current (the transcription's "from P_s to i_q" is garbled).  i_d,ref = P_ref/|v|,
i_q,ref = -Q_g,ref/|v|.

Limits and fault ride-through
-----------------------------
Current references are limited (RSC |i_r| <= I_r,max with d priority; GSC
|i_g| <= I_g,max with d priority), voltages to the modulation limit; the PI
integrators stop while limited (conditional integration).  A crowbar (rotor shorted
through R_cb, RSC blocked; Morren & de Haan 2005, IEEE Trans. Energy Conv. 20(2))
fires when |i_r| exceeds the trip current or the DC link exceeds its trip voltage, and
releases after a minimum time once |i_r| is below the release current; a DC chopper
(resistor, hysteresis) limits the DC voltage.  ``converter_limit_flag`` is the OR of
the events during the last base step: 1 RSC current limit, 2 RSC voltage limit, 4
GSC current limit, 8 GSC voltage limit, 16 crowbar, 32 DC chopper, 64 cannot
synchronise.

References: ECN report section 4.5; Pena, Clare & Asher 1996 (IEE Proc. EPA 143(3));
Petersson 2005 (PhD thesis, Chalmers); Abad, Lopez, Rodriguez, Marroyo & Iwanski 2011
("Doubly Fed Induction Machine", Wiley-IEEE); Morren & de Haan 2005 (IEEE Trans. Energy
Conv. 20(2)).
"""
from __future__ import annotations

import numpy as np
from numba import njit

from wtsim.dynamics.electric.dfig_machine import (IX_AVG, IX_CB, IX_CBT, IX_CH, IX_CONN, IX_FLAG, IX_OMG,
                                                  IX_OMM, IX_TH, IX_VF, IX_VR, IX_W, IX_XDC, IX_XQ, IX_XT,
                                                  IX_YGD, IX_YGQ, IX_YRD, IX_YRQ, NQ, N_NET, N_STATES,
                                                  P_CBTMIN, P_IGMAX, P_IREL, P_IRMAX, P_ITRIP, P_K1DC, P_K2DC,
                                                  P_KIG, P_KIR, P_KPG, P_KPR, P_LG, P_LM, P_LSS, P_MMAX, P_NP,
                                                  P_PSIMIN, P_QG, P_QS, P_RCB, P_SLRR, P_TAUC, P_TAUQ, P_TAUT,
                                                  P_TMAX, P_U, P_VMIN, P_VNOM, P_WCB, P_WN, P_WREF, Q_PG,
                                                  Q_PRDC, Q_QS, Q_TE, SQRT2, flux_frame, machine_currents,
                                                  quantities, voltage_frame)
from wtsim.dynamics.electric.dfig_network import network_matrices
from wtsim.numerics.linalg import solve

F_RSC_I, F_RSC_V, F_GSC_I, F_GSC_V, F_CROWBAR, F_CHOPPER, F_NOSYNC = 1, 2, 4, 8, 16, 32, 64


@njit(cache=True, inline="always")
def limit_current(id_ref, iq_ref, imax):
    """Converter current limit with d priority: |i_d| <= imax, then |i_q| within the
    rest of the circle.  Returns (i_d, i_q, limited)."""
    lim = False
    if id_ref > imax:
        id_ref = imax
        lim = True
    elif id_ref < -imax:
        id_ref = -imax
        lim = True
    iql = np.sqrt(max(imax * imax - id_ref * id_ref, 0.0))
    if iq_ref > iql:
        iq_ref = iql
        lim = True
    elif iq_ref < -iql:
        iq_ref = -iql
        lim = True
    return id_ref, iq_ref, lim


@njit(cache=True, inline="always")
def outer_gains(p, om, vm):
    """Scheduled plant gains of the torque and reactive loops (4.85-4.89) and the
    flux estimate |v_s|/omega they use."""
    psi_v = max(vm / om, p[P_PSIMIN])
    kt = -p[P_NP] * p[P_LM] * psi_v / p[P_LSS]
    kq = -om * p[P_LM] * psi_v / p[P_LSS]
    return psi_v, kt, kq


@njit(cache=True, inline="always")
def control_step(p, x, om, om_slip, tref, h):
    """One control period of RSC, crowbar and GSC: writes the converter voltages
    x[IX_VR], x[IX_VF] and advances the controller integrators; returns flags."""
    flags = 0
    isd, isq, ird, irq = machine_currents(p, x)
    vsd, vsq = x[4], x[5]
    i2d, i2q = x[8], x[9]
    W = x[IX_W]
    vdc = np.sqrt(max(W, 0.0))
    Lm, Lss = p[P_LM], p[P_LSS]
    c, s, psm = flux_frame(x)
    cg, sg, vm = voltage_frame(x)
    irm = np.sqrt(ird * ird + irq * irq)
    # ---------------------------------------------------------- crowbar logic
    cb = x[IX_CB] > 0.5
    if cb:
        x[IX_CBT] += h
        if x[IX_CBT] >= p[P_CBTMIN] and irm < p[P_IREL] and W < p[P_WCB]:
            cb = False
            x[IX_CB] = 0.0
    elif irm > p[P_ITRIP] or W > p[P_WCB]:
        cb = True
        x[IX_CB] = 1.0
        x[IX_CBT] = 0.0
    # ---------------------------------------------------------- rotor side
    if cb:
        flags |= F_CROWBAR
        vrd = p[P_RCB] * ird
        vrq = p[P_RCB] * irq
    else:
        te = p[P_NP] * (x[0] * isq - x[1] * isd)
        qs = vsq * isd - vsd * isq
        psi_v, kt, kq = outer_gains(p, om, vm)
        et = tref - te
        eq = p[P_QS] - qs
        iq_ref = (p[P_TAUC] / p[P_TAUT] * et + x[IX_XT]) / kt
        id_ref = -psi_v / Lm + (p[P_TAUC] / p[P_TAUQ] * eq + x[IX_XQ]) / kq
        id_ref, iq_ref, lim = limit_current(id_ref, iq_ref, p[P_IRMAX])
        ird_f = c * ird + s * irq
        irq_f = -s * ird + c * irq
        ed = id_ref - ird_f
        eqr = iq_ref - irq_f
        kp, ki, sl = p[P_KPR], p[P_KIR], p[P_SLRR]
        vd = -(kp * ed + x[IX_YRD]) + om_slip * sl * irq_f
        vq = -(kp * eqr + x[IX_YRQ]) - om_slip * sl * ird_f + om_slip * (Lm / Lss) * psm
        vmax = p[P_MMAX] * vdc / SQRT2 / p[P_U]
        vmag = np.sqrt(vd * vd + vq * vq)
        sat = False
        if vmag > vmax:
            vd *= vmax / vmag
            vq *= vmax / vmag
            sat = True
            flags |= F_RSC_V
        if lim:
            flags |= F_RSC_I
        if not sat:
            x[IX_YRD] += ki * ed * h
            x[IX_YRQ] += ki * eqr * h
        if not (sat or lim):
            x[IX_XT] += et * h / p[P_TAUT]
            x[IX_XQ] += eq * h / p[P_TAUQ]
        vrd = c * vd - s * vq
        vrq = s * vd + c * vq
    x[IX_VR] = vrd
    x[IX_VR + 1] = vrq
    prdc = 0.0 if cb else vrd * ird + vrq * irq
    # ---------------------------------------------------------- grid side
    vmf = max(vm, p[P_VMIN])
    i2d_v = cg * i2d + sg * i2q
    i2q_v = -sg * i2d + cg * i2q
    ew = W - p[P_WREF]
    pref = prdc + p[P_K1DC] * ew + x[IX_XDC]
    id_ref = pref / vmf
    iq_ref = -p[P_QG] / vmf
    id_ref, iq_ref, lim = limit_current(id_ref, iq_ref, p[P_IGMAX])
    ed = id_ref - i2d_v
    eqg = iq_ref - i2q_v
    lg = p[P_LG]
    vd = p[P_KPG] * ed + x[IX_YGD] + vm - om * lg * i2q_v
    vq = p[P_KPG] * eqg + x[IX_YGQ] + om * lg * i2d_v
    vmax = p[P_MMAX] * vdc / SQRT2
    vmag = np.sqrt(vd * vd + vq * vq)
    sat = False
    if vmag > vmax:
        vd *= vmax / vmag
        vq *= vmax / vmag
        sat = True
        flags |= F_GSC_V
    if lim:
        flags |= F_GSC_I
    if not sat:
        x[IX_YGD] += p[P_KIG] * ed * h
        x[IX_YGQ] += p[P_KIG] * eqg * h
    if not (sat or lim):
        x[IX_XDC] += p[P_K2DC] * ew * h
    x[IX_VF] = cg * vd - sg * vq
    x[IX_VF + 1] = sg * vd + cg * vq
    return flags


# ======================================================================== steady state
@njit(cache=True)
def _steady_eval(p, A, B, om, tref, vg, z, x, q):
    """Network steady state for converter voltages z (grid voltage vg on the d axis),
    written into x; returns the residual of the controlled steady state (in A)."""
    uv = np.array([z[0], z[1], z[2], z[3], vg, 0.0])
    rhs = np.empty((N_NET, 1))
    for i in range(N_NET):
        v = 0.0
        for j in range(6):
            v -= B[i, j] * uv[j]
        rhs[i, 0] = v
    xs = solve(A, rhs)
    for i in range(N_NET):
        x[i] = xs[i, 0]
    quantities(p, x, uv, False, p[P_WREF], q)
    cg, sg, vm = voltage_frame(x)
    r = np.empty(4)
    r[0] = (q[Q_TE] - tref) * om / p[P_NP] / p[P_VNOM]
    r[1] = (q[Q_QS] - p[P_QS]) / p[P_VNOM]
    r[2] = (q[Q_PRDC] - q[Q_PG]) / p[P_VNOM]
    r[3] = -sg * x[8] + cg * x[9] + p[P_QG] / max(vm, p[P_VMIN])
    return r


@njit(cache=True)
def synchronise(p, x, om, om_m, tref, vg, delta):
    """Put x into the controlled steady state at torque tref, generator speed om_m and
    grid voltage vg at angle delta in the frame (stator connected).  Converter voltages
    by Newton's method so that T_e = T_ref, Q_s = Q_s,ref, the DC link is balanced and
    the GSC reactive current is at its set-point; the controller integrators are then
    set to hold these voltages at zero error.  Returns 0, or 1 (no convergence), 2
    (beyond the converter current limits), 3 (beyond its voltage limits); x is left
    unchanged unless 0."""
    om_slip = om - p[P_NP] * om_m
    A = np.empty((N_NET, N_NET))
    B = np.empty((N_NET, 6))
    network_matrices(p, om, om_slip, A, B)
    xt = np.zeros(N_STATES)
    q = np.empty(NQ)
    z = np.array([om_slip / om * vg * p[P_LM] / p[P_LSS], 0.0, vg, 0.0])
    J = np.empty((4, 4))
    tol = 1e-9 * max(1.0, p[P_IRMAX])
    ok = False
    for _ in range(60):
        r = _steady_eval(p, A, B, om, tref, vg, z, xt, q)
        if np.max(np.abs(r)) < tol:
            ok = True
            break
        for k in range(4):
            zp = z.copy()
            zm = z.copy()
            zp[k] += 1e-4
            zm[k] -= 1e-4
            rp = _steady_eval(p, A, B, om, tref, vg, zp, xt, q)
            rm = _steady_eval(p, A, B, om, tref, vg, zm, xt, q)
            for i in range(4):
                J[i, k] = (rp[i] - rm[i]) / 2e-4
        rhs = np.empty((4, 1))
        for i in range(4):
            rhs[i, 0] = -r[i]
        step = solve(J, rhs)[:, 0]
        big = np.max(np.abs(step))
        if big > 0.2 * vg:
            step *= 0.2 * vg / big
        z += step
    if not ok:
        return 1
    _steady_eval(p, A, B, om, tref, vg, z, xt, q)
    isd, isq, ird, irq = machine_currents(p, xt)
    vdc = np.sqrt(p[P_WREF])
    if np.sqrt(ird * ird + irq * irq) > p[P_IRMAX] or np.sqrt(xt[8] ** 2 + xt[9] ** 2) > p[P_IGMAX]:
        return 2
    if np.sqrt(z[0] ** 2 + z[1] ** 2) > p[P_MMAX] * vdc / SQRT2 / p[P_U] or \
            np.sqrt(z[2] ** 2 + z[3] ** 2) > p[P_MMAX] * vdc / SQRT2:
        return 3
    # controller states that hold these voltages at zero error (frame invariant)
    Lm, Lss = p[P_LM], p[P_LSS]
    c, s, psm = flux_frame(xt)
    cg, sg, vm = voltage_frame(xt)
    psi_v, kt, kq = outer_gains(p, om, vm)
    ird_f, irq_f = c * ird + s * irq, -s * ird + c * irq
    x[IX_XT] = kt * irq_f
    x[IX_XQ] = kq * (ird_f + psi_v / Lm)
    vd_f, vq_f = c * z[0] + s * z[1], -s * z[0] + c * z[1]
    x[IX_YRD] = om_slip * p[P_SLRR] * irq_f - vd_f
    x[IX_YRQ] = -om_slip * p[P_SLRR] * ird_f + om_slip * (Lm / Lss) * psm - vq_f
    i2d_v, i2q_v = cg * xt[8] + sg * xt[9], -sg * xt[8] + cg * xt[9]
    x[IX_XDC] = max(vm, p[P_VMIN]) * i2d_v - q[Q_PRDC]
    vfd, vfq = cg * z[2] + sg * z[3], -sg * z[2] + cg * z[3]
    x[IX_YGD] = vfd - vm + om * p[P_LG] * i2q_v
    x[IX_YGQ] = vfq - om * p[P_LG] * i2d_v
    # network and converter voltages turned to the grid voltage's angle in the frame
    cd, sd = np.cos(delta), np.sin(delta)
    for k in range(N_NET // 2):
        a, b = xt[2 * k], xt[2 * k + 1]
        x[2 * k] = cd * a - sd * b
        x[2 * k + 1] = sd * a + cd * b
    for k in range(2):
        a, b = z[2 * k], z[2 * k + 1]
        x[IX_VR + 2 * k] = cd * a - sd * b
        x[IX_VR + 2 * k + 1] = sd * a + cd * b
    x[IX_W] = p[P_WREF]
    x[IX_CB] = 0.0
    x[IX_CBT] = 0.0
    x[IX_CH] = 0.0
    x[IX_OMM] = om_m
    x[IX_OMG] = om
    x[IX_FLAG] = 0.0
    x[IX_CONN] = 1.0
    for k in range(NQ):
        x[IX_AVG + k] = q[k]          # powers and torque are frame invariant
    return 0


@njit(cache=True)
def disconnect(p, x):
    """Stator breaker open: machine and converters de-energised (the DC link stays
    charged), torque and powers zero."""
    for k in range(IX_AVG + NQ):
        if k != IX_TH and k != IX_OMM and k != IX_OMG:
            x[k] = 0.0
    x[IX_W] = p[P_WREF]
    x[IX_CONN] = 0.0


def steady_state(p: np.ndarray, torque_n_m: float, gen_speed_rad_s: float,
                 voltage_pu: float = 1.0) -> np.ndarray:
    """State vector of the controlled steady state at the given torque and speed, grid
    at nominal frequency, the given voltage and zero phase (see :func:`synchronise`);
    ValueError outside the converter's limits."""
    x = np.zeros(N_STATES)
    disconnect(p, x)
    tref = min(max(torque_n_m, 0.0), p[P_TMAX])
    code = synchronise(p, x, p[P_WN], gen_speed_rad_s, tref, voltage_pu * p[P_VNOM], 0.0)
    where = f"at torque {torque_n_m} N m, speed {gen_speed_rad_s} rad/s"
    if code == 1:
        raise ValueError(f"DFIG steady state not found {where}")
    if code == 2:
        raise ValueError(f"DFIG steady state {where} exceeds the converter current limits")
    if code == 3:
        raise ValueError(f"DFIG steady state {where} exceeds the converter voltage limits "
                         "(slip outside the operating range)")
    return x


def disconnected_state(p: np.ndarray, gen_speed_rad_s: float) -> np.ndarray:
    """State vector with the stator breaker open (synchronised when the contactor closes)."""
    x = np.zeros(N_STATES)
    disconnect(p, x)
    x[IX_OMM] = gen_speed_rad_s
    x[IX_OMG] = p[P_WN]
    return x

"""The DFIG machine in dq0 and the layouts of the DFIG block's state and parameter vectors
(electric conversion system ECS, report section 4.5, eqs 4.69-4.80).

The generator's flux-current relations and its instantaneous torque, powers and losses
(with those of the converter filter, transformer and cable, from the network currents of
:mod:`wtsim.dynamics.electric.dfig_network`), and the frames the converter controls of
:mod:`wtsim.dynamics.electric.dfig_control` orient along (stator flux, LV voltage).  The
state and parameter vectors are shared by every kernel of the block
(:mod:`wtsim.dynamics.electric.dfig`).

Frames and conventions
----------------------
Power-invariant dq0 transformation (``park.py``, eqs 4.69-4.76): |v_dq| is the
line-to-line RMS voltage, P = v_d i_d + v_q i_q, Q = v_q i_d - v_d i_q.  All network
states are integrated in a frame rotating at the grid's angular frequency omega
(the input, held over a base step); the grid voltage vector in that frame is
V exp(j (phase - theta_k)), where theta_k (a state) follows the frame relative to the
grid block's nominal-frequency reference.  Quantities are referred to the stator
(LV1) side; the converter winding LV2 has the stator's voltage rating.
Generator convention for stator AND rotor (currents flowing out of the windings;
report: "the currents are outputs"), as Slootweg, Polinder & Kling (2001, 2003).
Complex notation x = x_d + j x_q::

    psi_s = -(L_s + L_m) i_s - L_m i_r ,  psi_r = -(L_r + L_m) i_r - L_m i_s   (4.78)
    v_s = -R_s i_s + j omega psi_s + d psi_s/dt                                 (4.77)
    v_r = -R_r i_r + j omega_slip psi_r + d psi_r/dt ,  omega_slip = omega - p omega_m  (4.79)
    T_e = p (psi_ds i_qs - psi_qs i_ds)      (braking positive, HSS)           (4.80)

The transcription of 4.77/4.78 drops the signs; the fully generator-convention form
above is the one consistent with the report's remark at 4.105 ("equal to ... except
for the minus signs").  The transcription of 4.80 reads p (psi_dr i_qs - psi_qr i_ds),
which mixes rotor flux and stator current and is wrong by the factor L_rr/L_m; the
standard form p Im(psi_s* i_s) (Krause; Abad et al. 2011, ch. 3) is used.  In eq.
4.85 the denominator must be L_s + L_m (it follows from psi_qs = 0), not L_r + L_m.

References: ECN report section 4.5; Slootweg, Polinder & Kling 2001 (IEEE PES SM);
Abad, Lopez, Rodriguez, Marroyo & Iwanski 2011 ("Doubly Fed Induction Machine",
Wiley-IEEE), ch. 3.
"""
from __future__ import annotations

import numpy as np
from numba import njit

SQRT2 = np.sqrt(2.0)
TWO_PI = 2.0 * np.pi

# ---------------------------------------------------------------- state layout
N_NET = 14          # psi_s, psi_r, v_S, i_1, i_2, v_H, i_c (d, q each)
IX_TH = 14          # frame angle relative to the grid's nominal-frequency reference
IX_W = 15           # v_dc^2
IX_XT = 16          # torque-loop integrator [N m]
IX_XQ = 17          # reactive-loop integrator [var]
IX_YRD = 18         # rotor-current PI integrators [V]
IX_YRQ = 19
IX_XDC = 20         # DC-link integrator [W]
IX_YGD = 21         # GSC current PI integrators [V]
IX_YGQ = 22
IX_VR = 23          # applied rotor voltage (frame), 2
IX_VF = 25          # applied GSC voltage (frame), 2
IX_CB = 27          # crowbar on
IX_CBT = 28         # time since crowbar fired
IX_CH = 29          # chopper on
IX_OMM = 30         # generator speed of the last step
IX_OMG = 31         # grid angular frequency of the last step
IX_FLAG = 32        # limit flags of the last step
IX_CONN = 33        # stator connected (contactor closed and synchronised)
IX_AVG = 34         # step averages of the quantities below

# quantities (averaged over the base step)
Q_TE, Q_PGRID, Q_QGRID, Q_PS, Q_QS, Q_PR, Q_PRDC, Q_PG, Q_QG = 0, 1, 2, 3, 4, 5, 6, 7, 8
Q_LS, Q_LR, Q_LF, Q_LT, Q_LC, Q_LP, Q_IDC = 9, 10, 11, 12, 13, 14, 15
NQ = 16
# cache of the discretised network: valid, om, om_slip, h, then Phi, Gamma, Kx, Ku (max sizes)
IX_CACHE = IX_AVG + NQ
CACHE_SIZE = 4 + 2 * N_NET * N_NET + 2 * N_NET * 6
N_STATES = IX_CACHE + CACHE_SIZE

# ---------------------------------------------------------------- parameter vector
P_NP, P_WN, P_VNOM, P_RS, P_RR, P_LSS, P_LRR, P_LM, P_U = 0, 1, 2, 3, 4, 5, 6, 7, 8
P_C1, P_R1, P_L1, P_R2, P_L2, P_R3, P_L3 = 9, 10, 11, 12, 13, 14, 15
P_CH, P_RC, P_LC, P_CDC, P_WREF = 16, 17, 18, 19, 20
P_IRMAX, P_IGMAX, P_MMAX = 21, 22, 23
P_KPR, P_KIR, P_SLRR, P_TAUC, P_TAUT, P_TAUQ = 24, 25, 26, 27, 28, 29
P_KPG, P_KIG, P_LG, P_K1DC, P_K2DC, P_QS, P_QG = 30, 31, 32, 33, 34, 35, 36
P_RCB, P_ITRIP, P_IREL, P_CBTMIN, P_WCB = 37, 38, 39, 40, 41
P_WCHON, P_WCHOFF, P_RCHOP, P_TMAX, P_FSUB, P_RED, P_RF, P_RT2 = 42, 43, 44, 45, 46, 47, 48, 49
P_PSIMIN, P_VMIN = 50, 51
P_SLIPTOL = 52
N_P = 53


# ======================================================================== physics
@njit(cache=True, inline="always")
def machine_currents(p, x):
    """Stator and rotor currents (generator convention) from the fluxes (4.78)."""
    Lss, Lrr, Lm = p[P_LSS], p[P_LRR], p[P_LM]
    D = Lss * Lrr - Lm * Lm
    isd = -(Lrr * x[0] - Lm * x[2]) / D
    isq = -(Lrr * x[1] - Lm * x[3]) / D
    ird = (Lm * x[0] - Lss * x[2]) / D
    irq = (Lm * x[1] - Lss * x[3]) / D
    return isd, isq, ird, irq


@njit(cache=True, inline="always")
def quantities(p, x, uv, crowbar, W, q):
    """Torque, powers and losses at one instant (uv = applied [v_r, v_F, v_g])."""
    isd, isq, ird, irq = machine_currents(p, x)
    vsd, vsq = x[4], x[5]
    i1d, i1q, i2d, i2q = x[6], x[7], x[8], x[9]
    icd, icq = x[12], x[13]
    vrd, vrq, vfd, vfq, vgd, vgq = uv[0], uv[1], uv[2], uv[3], uv[4], uv[5]
    q[Q_TE] = p[P_NP] * (x[0] * isq - x[1] * isd)
    q[Q_PGRID] = vgd * icd + vgq * icq
    q[Q_QGRID] = vgq * icd - vgd * icq
    q[Q_PS] = vsd * isd + vsq * isq
    q[Q_QS] = vsq * isd - vsd * isq
    pr = vrd * ird + vrq * irq
    q[Q_PR] = pr
    q[Q_PRDC] = 0.0 if crowbar else pr
    q[Q_PG] = vfd * i2d + vfq * i2q
    q[Q_QG] = vsq * i2d - vsd * i2q
    q[Q_LS] = p[P_RS] * (isd * isd + isq * isq)
    q[Q_LR] = p[P_RR] * (ird * ird + irq * irq)
    i22 = i2d * i2d + i2q * i2q
    q[Q_LF] = p[P_RF] * i22
    q[Q_LT] = (p[P_R1] * (i1d * i1d + i1q * i1q) + p[P_RT2] * i22
               + p[P_R3] * ((i1d + i2d) ** 2 + (i1q + i2q) ** 2))
    q[Q_LC] = p[P_RC] * (icd * icd + icq * icq)
    q[Q_LP] = pr if crowbar else 0.0
    q[Q_IDC] = q[Q_PG] / np.sqrt(max(W, 1e-12))


@njit(cache=True, inline="always")
def flux_frame(x):
    """cos, sin and magnitude of the stator-flux angle (the RSC's d axis)."""
    m = np.sqrt(x[0] * x[0] + x[1] * x[1])
    if m > 1e-12:
        return x[0] / m, x[1] / m, m
    return 1.0, 0.0, 0.0


@njit(cache=True, inline="always")
def voltage_frame(x):
    """cos, sin and magnitude of the LV voltage angle (the GSC's d axis)."""
    m = np.sqrt(x[4] * x[4] + x[5] * x[5])
    if m > 1e-12:
        return x[4] / m, x[5] / m, m
    return 1.0, 0.0, 0.0

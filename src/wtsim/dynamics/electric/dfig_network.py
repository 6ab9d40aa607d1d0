"""The DFIG's network in dq0: the linear state equations of machine, transformer, cable and
grid and their exact zero-order-hold discretisation (electric conversion system ECS,
report section 4.5, eqs 4.77-4.79 and 4.130-4.140).

The 14 network states (stator and rotor flux, LV capacitor, winding currents, cable
capacitor and current; layout :mod:`wtsim.dynamics.electric.dfig_machine`) obey
dx/dt = A x + B u with the converter and grid voltages u = [v_r, v_F, v_g], linear and
time-invariant over a base step (omega and omega_m held).  They are discretised exactly
for a zero-order hold: Phi = exp(A h) (scaling and squaring with a (6,6) Pade
approximant, in per-unit-like variables), Gam = A^-1 (Phi - I) B, cached in the state
and recomputed when the grid frequency, the step or the slip frequency move.  The reduced
model eliminates the fast states by singular perturbation (their derivatives set to zero
in the grid-synchronous frame), leaving rotor flux and GSC current.

Network (eqs 4.130-4.140, star equivalent of the three-winding transformer with the
magnetising branch neglected, report Fig. 4.47)::

    C_1 dv_S/dt = i_s - i_1 - j omega C_1 v_S              LV1 terminal (winding capacitance, 4.133)
    v_S - v_M   = (R_1 + j omega L_1) i_1 + L_1 di_1/dt    stator winding
    v_F - v_M   = (R_2 + j omega L_2) i_2 + L_2 di_2/dt    GSC filter + converter winding
    v_M - v_H   = (R_3 + j omega L_3) i_3 + L_3 di_3/dt ,  i_3 = i_1 + i_2   HV winding
    C_H dv_H/dt = i_3 - i_c - j omega C_H v_H               cable shunt capacitance (4.131)
    v_H - v_g   = (R_c + j omega L_c) i_c + L_c di_c/dt     cable series impedance (4.130)

The star point v_M is eliminated (2x2 inductance matrix).  The cable's two shunt
capacitances are lumped at the transformer end, as the report does.

References: ECN report section 4.5; Slootweg, Polinder & Kling 2001 (IEEE PES SM);
C. Moler, C. Van Loan, Nineteen dubious ways to compute the exponential of a matrix,
twenty-five years later, SIAM Review 45 (2003) (:mod:`wtsim.numerics.linalg`).
"""
from __future__ import annotations

import numpy as np
from numba import njit

from wtsim.dynamics.electric.dfig_machine import (IX_CACHE, N_NET, P_C1, P_CH, P_IRMAX, P_L1, P_L2, P_L3,
                                                  P_LC, P_LM, P_LRR, P_LSS, P_R1, P_R2, P_R3, P_RC, P_RR,
                                                  P_RS, P_SLIPTOL, P_VNOM, P_WN)
from wtsim.numerics.linalg import expm, solve

SLOW = np.array([2, 3, 8, 9])                         # reduced model: psi_r, i_2
FAST = np.array([0, 1, 4, 5, 6, 7, 10, 11, 12, 13])   # algebraic in the reduced model


@njit(cache=True)
def _cadd(A, r, c, re, im):
    """A[r:r+2, c:c+2] += the real 2x2 form of the complex coefficient re + j im."""
    A[r, c] += re
    A[r, c + 1] -= im
    A[r + 1, c] += im
    A[r + 1, c + 1] += re


@njit(cache=True)
def network_matrices(p, om, om_slip, A, B):
    """dx/dt = A x + B u of the machine and network (see module docstring);
    x = [psi_s, psi_r, v_S, i_1, i_2, v_H, i_c] (d, q), u = [v_r, v_F, v_g] (d, q)."""
    A[:, :] = 0.0
    B[:, :] = 0.0
    Rs, Rr, Lss, Lrr, Lm = p[P_RS], p[P_RR], p[P_LSS], p[P_LRR], p[P_LM]
    D = Lss * Lrr - Lm * Lm
    C1, CH = p[P_C1], p[P_CH]
    R1, L1, R2, L2, R3, L3 = p[P_R1], p[P_L1], p[P_R2], p[P_L2], p[P_R3], p[P_L3]
    Rc, Lc = p[P_RC], p[P_LC]
    # stator flux (4.77 a,b): d psi_s = v_S + R_s i_s - j om psi_s
    _cadd(A, 0, 0, -Rs * Lrr / D, -om)
    _cadd(A, 0, 2, Rs * Lm / D, 0.0)
    _cadd(A, 0, 4, 1.0, 0.0)
    # rotor flux (4.77 c,d): d psi_r = v_r + R_r i_r - j om_slip psi_r
    _cadd(A, 2, 0, Rr * Lm / D, 0.0)
    _cadd(A, 2, 2, -Rr * Lss / D, -om_slip)
    _cadd(B, 2, 0, 1.0, 0.0)
    # LV1 terminal capacitor: C_1 dv_S = i_s - i_1 - j om C_1 v_S
    _cadd(A, 4, 0, -Lrr / (D * C1), 0.0)
    _cadd(A, 4, 2, Lm / (D * C1), 0.0)
    _cadd(A, 4, 6, -1.0 / C1, 0.0)
    _cadd(A, 4, 4, 0.0, -om)
    # transformer windings, star point eliminated: M [di_1, di_2] = [r_1, r_2]
    det = (L1 + L3) * (L2 + L3) - L3 * L3
    m11 = (L2 + L3) / det
    m12 = -L3 / det
    m22 = (L1 + L3) / det
    for k in range(2):
        row = 6 + 2 * k
        ma = m11 if k == 0 else m12
        mb = m12 if k == 0 else m22
        _cadd(A, row, 4, ma, 0.0)
        _cadd(A, row, 10, -(ma + mb), 0.0)
        _cadd(A, row, 6, -(ma * (R1 + R3) + mb * R3), -om * (ma * (L1 + L3) + mb * L3))
        _cadd(A, row, 8, -(ma * R3 + mb * (R2 + R3)), -om * (ma * L3 + mb * (L2 + L3)))
        _cadd(B, row, 2, mb, 0.0)
    # cable shunt capacitor at the HV terminal (4.131)
    _cadd(A, 10, 6, 1.0 / CH, 0.0)
    _cadd(A, 10, 8, 1.0 / CH, 0.0)
    _cadd(A, 10, 12, -1.0 / CH, 0.0)
    _cadd(A, 10, 10, 0.0, -om)
    # cable series R-L to the grid (4.130)
    _cadd(A, 12, 10, 1.0 / Lc, 0.0)
    _cadd(A, 12, 12, -Rc / Lc, -om)
    _cadd(B, 12, 4, -1.0 / Lc, 0.0)


@njit(cache=True)
def discretize(A, B, h, sx, su):
    """Exact zero-order-hold discretisation x+ = Phi x + Gam u over h:
    Phi = exp(A h), Gam = A^-1 (Phi - I) B (A is regular: every mode is damped).  The
    exponential is taken in per-unit-like variables x/sx, u/su (a diagonal similarity:
    same result, a smaller norm, fewer squarings)."""
    n = A.shape[0]
    m = B.shape[1]
    As = np.empty((n, n))
    Bs = np.empty((n, m))
    for i in range(n):
        for j in range(n):
            As[i, j] = A[i, j] * sx[j] / sx[i]
        for j in range(m):
            Bs[i, j] = B[i, j] * su[j] / sx[i]
    E = expm(As * h)
    R = (E - np.eye(n)) @ Bs
    G = solve(As, R)
    Phi = np.empty((n, n))
    Gam = np.empty((n, m))
    for i in range(n):
        for j in range(n):
            Phi[i, j] = E[i, j] * sx[i] / sx[j]
        for j in range(m):
            Gam[i, j] = G[i, j] * sx[i] / su[j]
    return Phi, Gam


@njit(cache=True)
def state_scales(p):
    """Per-unit-like scales of the network states and inputs (flux, voltage, current)."""
    v = p[P_VNOM]
    psi = v / p[P_WN]
    i = p[P_IRMAX]
    sx = np.array([psi, psi, psi, psi, v, v, i, i, i, i, v, v, i, i])
    su = np.full(6, v)
    return sx, su


@njit(cache=True)
def reduce_fast(A, B):
    """Singular perturbation: fast states x_f = Kx x_s + Ku u (dx_f/dt = 0); returns
    Kx, Ku and the slow system (Ar, Br)."""
    nf = FAST.shape[0]
    ns = SLOW.shape[0]
    m = B.shape[1]
    Aff = np.empty((nf, nf))
    Afs = np.empty((nf, ns))
    Bf = np.empty((nf, m))
    Asf = np.empty((ns, nf))
    Ass = np.empty((ns, ns))
    Bs = np.empty((ns, m))
    for a in range(nf):
        for b in range(nf):
            Aff[a, b] = A[FAST[a], FAST[b]]
        for b in range(ns):
            Afs[a, b] = A[FAST[a], SLOW[b]]
        for b in range(m):
            Bf[a, b] = B[FAST[a], b]
    for a in range(ns):
        for b in range(nf):
            Asf[a, b] = A[SLOW[a], FAST[b]]
        for b in range(ns):
            Ass[a, b] = A[SLOW[a], SLOW[b]]
        for b in range(m):
            Bs[a, b] = B[SLOW[a], b]
    Kx = -solve(Aff, Afs)
    Ku = -solve(Aff, Bf)
    return Kx, Ku, Ass + Asf @ Kx, Bs + Asf @ Ku


@njit(cache=True, inline="always")
def _set_fast(x, Kx, Ku, uv):
    for a in range(FAST.shape[0]):
        v = 0.0
        for b in range(SLOW.shape[0]):
            v += Kx[a, b] * x[SLOW[b]]
        for b in range(uv.shape[0]):
            v += Ku[a, b] * uv[b]
        x[FAST[a]] = v


@njit(cache=True)
def _discretised(p, x, om, om_slip, h, reduced):
    """(Phi, Gamma, Kx, Ku) of the network at (om, om_slip, h), as views into the state's
    cache.  The zero-order-hold discretisation (expm of the 14 x 14 network, the costly
    part of a base step) is recomputed only when the grid frequency or the step changes or
    the slip frequency has moved by more than ``P_SLIPTOL`` since the cached one (the
    stator flux and network rows do not depend on the rotor speed; the rotor-flux rows
    only through om_slip)."""
    c = IX_CACHE
    ns = SLOW.shape[0] if reduced else N_NET
    nf = FAST.shape[0]
    o_phi = c + 4
    o_gam = o_phi + N_NET * N_NET
    o_kx = o_gam + N_NET * 6
    o_ku = o_kx + N_NET * N_NET
    if x[c] < 0.5 or x[c + 1] != om or x[c + 3] != h or abs(x[c + 2] - om_slip) > p[P_SLIPTOL]:
        A = np.empty((N_NET, N_NET))
        B = np.empty((N_NET, 6))
        network_matrices(p, om, om_slip, A, B)
        sx, su = state_scales(p)
        if reduced:
            Kx, Ku, Ar, Br = reduce_fast(A, B)
            sxs = np.empty(ns)
            for a in range(ns):
                sxs[a] = sx[SLOW[a]]
            Phi, Gam = discretize(Ar, Br, h, sxs, su)
            x[o_kx:o_kx + nf * ns] = Kx.ravel()
            x[o_ku:o_ku + nf * 6] = Ku.ravel()
        else:
            Phi, Gam = discretize(A, B, h, sx, su)
        x[o_phi:o_phi + ns * ns] = Phi.ravel()
        x[o_gam:o_gam + ns * 6] = Gam.ravel()
        x[c] = 1.0
        x[c + 1] = om
        x[c + 2] = om_slip
        x[c + 3] = h
    Phi = x[o_phi:o_phi + ns * ns].reshape((ns, ns))
    Gam = x[o_gam:o_gam + ns * 6].reshape((ns, 6))
    if reduced:
        Kx = x[o_kx:o_kx + nf * ns].reshape((nf, ns))
        Ku = x[o_ku:o_ku + nf * 6].reshape((nf, 6))
    else:
        Kx = x[o_kx:o_kx + 1].reshape((1, 1))
        Ku = x[o_ku:o_ku + 1].reshape((1, 1))
    return Phi, Gam, Kx, Ku

"""Unsteady airfoil aerodynamics of the BEM elements: a reduced Beddoes-Leishman model with
the output equations of AeroDyn's UA_Mod 3 (report section 4.2: eq. 4.35 with dynamic
instead of static polars).

Numba-compiled pieces of the BEM kernels (:mod:`wtsim.dynamics.aero.bem`): the separation
points looked up from the static polar, the unsteady lift and drag of an element for the
rotor evaluation (:func:`_ua_output`, blended to the static polar by :func:`_ua_weight`)
and the exact step of the five lag states per element (:func:`ua_advance`, the block
update).  The states follow the N induction states in ``x``, the coefficient rows the
polars in ``p`` (:mod:`wtsim.dynamics.aero.bem_layout`).

Unsteady airfoil aerodynamics (``P_UA``; the report's eq. 4.35 takes static polars, the
deck's AeroDyn runs UA_Mod = 3): a reduced Beddoes-Leishman model with the output
equations of AeroDyn's UA_Mod 3 (Minnema/Pierce, FLookup = True), per blade element five
first-order lags, each advanced exactly over the step with the angle of attack alpha and
the relative speed W held (T_u = c/(2W), beta = sqrt(1 - M^2), M = W / speed of sound):

    z_1, z_2 -> A_1 (alpha - alpha0), A_2 (alpha - alpha0)   time constants T_u/(b_1 beta^2), T_u/(b_2 beta^2)
    alpha_e = z_1 + z_2 + (1 - A_1 - A_2)(alpha - alpha0)     (the Kelvin chain: Wagner's function)
    C_n' -> C_nalpha/beta alpha_e                            time constant T_p T_u (leading-edge pressure lag)
    f'', f''_c -> f(alpha_f), f_c(alpha_f), alpha_f = C_n' beta/C_nalpha + alpha0   time constant T_f0 T_u

with the separation points looked up from the static polar (AeroDyn Get_f_from_Lookup,
Get_f_c_from_Lookup):

    f   = min(1, (2 sqrt(C_n,st / (C_nalpha/beta (alpha - alpha0))) - 1)^2),  C_n,st = C_l cos a + (C_d - C_d0) sin a
    f_c = min(1.44, (C_c,st / (eta_e C_nalpha/beta (alpha - alpha0) tan alpha) + 0.2)^2),  C_c,st = C_l sin a - (C_d - C_d0) cos a

and the outputs (UA_CalcOutput)

    C_n = C_nalpha/beta alpha_e f'' + C_n,fs(alpha_e + alpha0) (1 - f''),   C_n,fs = (C_n,st - C_nalpha/beta (a - a0) f)/(1 - f)
    C_c = eta_e C_nalpha/beta alpha_e tan(alpha_e + alpha0) (sqrt(f''_c) - 0.2)
    C_l = C_n cos alpha + C_c sin alpha,   C_d = C_n sin alpha - C_c cos alpha + C_d0

In a steady state this returns the static polar wherever the separation points are not
clipped; where the static normal force exceeds the potential one C_nalpha/beta (alpha -
alpha0) (f clipped to 1: the NREL 5-MW's DU21/DU25/DU35 files give C_nalpha 5-15 % below
the polars' own slope) the normal force is the potential one, 5-15 % below the table at
3-8 deg: the NREL 5-MW rotor's C_P at TSR 7.4 falls from 0.486 to 0.461 (OpenFAST:
0.449).  Reduced with respect to AeroDyn: no impulsive (non-circulatory) loads, no
leading-edge vortex shedding (C_n,v), the pitching moment stays the static one, no
filtering of alpha.  As in AeroDyn the induction is solved on the static polar and the
unsteady coefficients act on the element loads only (``BEMT_CalcOutput``); the model is
blended to the static polar between |alpha| = UACutout - 5 deg and UACutout (45 deg) and
off below a relative speed of 1 m/s; elements whose two neighbouring airfoils have no UA
data or no lift slope (the cylinders) stay quasi-steady.  The coefficients of an element
are blended between its neighbouring stations' airfoils with the polars' weights.

References: Leishman & Beddoes, A semi-empirical model for dynamic stall, J. Am.
Helicopter Soc. 34 (1989); OpenFAST AeroDyn ``UnsteadyAero.f90`` (Get_f_from_Lookup,
Get_f_c_from_Lookup, UA_CalcOutput) and Damiani & Hayman, The Unsteady Aerodynamics
Module for FAST 8, NREL/TP-5000-66347 (2019).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from wtsim.dynamics.aero.bem_layout import (A_CHORD, HEADER, N_ARRAYS, P_N, P_NGRID, P_SOUND, P_SPEC,
                                            P_UACUT, P_UAUMIN, S_CNP, S_FC, S_FF, S_Z1, S_Z2, U_A0,
                                            U_A1, U_A2, U_B1, U_B2, U_CD0, U_CNA, U_ETA, U_ON, U_TF0,
                                            U_TP, _lookup_flat)

UA_BLEND = np.radians(5.0)     # blend to quasi-steady over [UACutout - 5 deg, UACutout]
FC_LIMIT = 1.44                # (1 + 0.2)^2, AeroDyn Get_f_c_from_Lookup


# ------------------------------------------------------------ unsteady airfoil
@njit(cache=True, inline="always")
def _separation_point(cn, cn_pot):
    """f = (2 sqrt(C_n / C_n,pot) - 1)^2, clipped to [0, 1] (AeroDyn Get_f_from_Lookup; 1 at
    alpha0, where C_n,pot = C_nalpha/beta (alpha - alpha0) vanishes)."""
    tmp = 0.0
    if abs(cn_pot) > 1e-9 and cn != 0.0:
        tmp = cn / cn_pot
        if tmp < 0.0:
            tmp = 0.0
    r = 2.0 * math.sqrt(tmp) - 1.0
    f = r * r
    return f if f < 1.0 else 1.0


@njit(cache=True, inline="always")
def _ua_f(alpha, cnab, a0, cd0, p, ocl, ocd, ocm, spec):
    """Separation point f and fully separated C_n at alpha from the static polar (AeroDyn
    Get_f_from_Lookup, UA_Mod 3): C_n = C_l cos a + (C_d - C_d0) sin a,
    f = (2 sqrt(C_n / (C_nalpha/beta (a - a0))) - 1)^2 clipped to [0, 1]."""
    cl, cd, cm, dcl, dcd = _lookup_flat(alpha, p, ocl, ocd, ocm, spec)
    cn = cl * math.cos(alpha) + (cd - cd0) * math.sin(alpha)
    den = cnab * (alpha - a0)
    f = _separation_point(cn, den)
    cnfs = 0.0
    if f < 1.0 - 1e-9:
        cnfs = (cn - den * f) / (1.0 - f)
    return f, cnfs


@njit(cache=True, inline="always")
def _ua_f_fc(alpha, cnab, a0, cd0, eta, p, ocl, ocd, ocm, spec):
    """(f, f_c) at alpha from one polar lookup: f as :func:`_ua_f`; the chordwise separation
    point as AeroDyn Get_f_c_from_Lookup: C_c = C_l sin a - (C_d - C_d0) cos a,
    f_c = min(1.44, (C_c/(eta C_nalpha/beta (a - a0) tan a) + 0.2)^2)."""
    cl, cd, cm, dcl, dcd = _lookup_flat(alpha, p, ocl, ocd, ocm, spec)
    ca = math.cos(alpha)
    sa = math.sin(alpha)
    cn = cl * ca + (cd - cd0) * sa
    da = alpha - a0
    den = cnab * da
    f = _separation_point(cn, den)
    denc = eta * den * sa / ca
    if abs(alpha) < 1e-6 or abs(da) < 1e-6 or abs(denc) < 1e-12:
        return f, FC_LIMIT
    rc = (cl * sa - (cd - cd0) * ca) / denc + 0.2
    fc = rc * rc
    return f, (fc if fc < FC_LIMIT else FC_LIMIT)


@njit(cache=True, inline="always")
def _ua_weight(alpha, W, p):
    """1: unsteady airfoil output, 0: static polar (large |alpha| or little flow), linear between."""
    if W < p[P_UAUMIN]:
        return 0.0
    cut = p[P_UACUT]
    aa = abs(alpha)
    if aa <= cut - UA_BLEND:
        return 1.0
    if aa >= cut:
        return 0.0
    return (cut - aa) / UA_BLEND


@njit(cache=True, inline="always")
def _ua_beta(W, p):
    M = W / p[P_SOUND]
    if M > 0.95:
        M = 0.95
    return math.sqrt(1.0 - M * M)


@njit(cache=True, inline="always")
def _ua_output(alpha, W, xs, j, n3, ou, N, k, p, ocl, ocd, ocm, spec):
    """(C_l, C_d) of the unsteady airfoil model at element (state index j) for the angle of
    attack alpha and relative speed W (UA_Mod 3 output equations, see the module notes)."""
    a0 = p[ou + U_A0 * N + k]
    cd0 = p[ou + U_CD0 * N + k]
    eta = p[ou + U_ETA * N + k]
    A1 = p[ou + U_A1 * N + k]
    A2 = p[ou + U_A2 * N + k]
    cnab = p[ou + U_CNA * N + k] / _ua_beta(W, p)
    ae = xs[S_Z1 * n3 + j] + xs[S_Z2 * n3 + j] + (1.0 - A1 - A2) * (alpha - a0)
    ff = xs[S_FF * n3 + j]
    ffc = xs[S_FC * n3 + j]
    cncirc = cnab * ae
    f_e, cnfs = _ua_f(ae + a0, cnab, a0, cd0, p, ocl, ocd, ocm, spec)
    cn = cncirc * ff + cnfs * (1.0 - ff)
    cc = eta * cncirc * math.tan(ae + a0) * (math.sqrt(ffc if ffc > 0.0 else 0.0) - 0.2)
    ca = math.cos(alpha)
    sa = math.sin(alpha)
    return cn * ca + cc * sa, cn * sa - cc * ca + cd0


@njit(cache=True, inline="always")
def _ua_clamp(alpha, p):
    cut = p[P_UACUT]
    if alpha > cut:
        return cut
    if alpha < -cut:
        return -cut
    return alpha


@njit(cache=True, fastmath={"arcp", "contract", "afn"})
def ua_advance(x, work, p, dt):
    """Advance the unsteady-airfoil states by dt with the angle of attack and relative
    speed of each element held (stored in ``work`` by the rotor evaluation,
    :func:`wtsim.dynamics.aero.bem._rotor_eval`); each state is a first-order lag,
    advanced exactly: z <- z_ss + (z - z_ss) exp(-dt/tau).
    ``dt`` < 0: set every state to its steady value (the initial state)."""
    N = int(p[P_N])
    G = int(p[P_NGRID])
    spec = p[P_SPEC:P_SPEC + 7]
    oc = HEADER + N_ARRAYS * N
    ou = oc + 3 * N * G
    n3 = 3 * N
    xs = x[N:]
    for X in range(3):
        for k in range(N):
            j = X * N + k
            if p[ou + U_ON * N + k] < 0.5:
                continue
            alpha = _ua_clamp(work[9 * N + j], p)
            W = work[12 * N + j]
            ocl = oc + k * G
            ocd = ocl + N * G
            ocm = ocd + N * G
            a0 = p[ou + U_A0 * N + k]
            cd0 = p[ou + U_CD0 * N + k]
            eta = p[ou + U_ETA * N + k]
            A1 = p[ou + U_A1 * N + k]
            A2 = p[ou + U_A2 * N + k]
            beta = _ua_beta(W, p)
            cnab = p[ou + U_CNA * N + k] / beta
            ar = alpha - a0
            if dt < 0.0:
                xs[S_Z1 * n3 + j] = A1 * ar
                xs[S_Z2 * n3 + j] = A2 * ar
                xs[S_CNP * n3 + j] = cnab * ar
                f, fc = _ua_f_fc(alpha, cnab, a0, cd0, eta, p, ocl, ocd, ocm, spec)
                xs[S_FF * n3 + j] = f
                xs[S_FC * n3 + j] = fc
                continue
            Wc = W if W > 1e-3 else 1e-3
            Tu = 0.5 * p[HEADER + A_CHORD * N + k] / Wc
            if Tu < 0.001:
                Tu = 0.001
            elif Tu > 50.0:
                Tu = 50.0
            s_ = dt / Tu                                   # ds, semichords travelled
            b2 = beta * beta
            e1 = math.exp(-s_ * p[ou + U_B1 * N + k] * b2)
            e2 = math.exp(-s_ * p[ou + U_B2 * N + k] * b2)
            z1 = A1 * ar + (xs[S_Z1 * n3 + j] - A1 * ar) * e1
            z2 = A2 * ar + (xs[S_Z2 * n3 + j] - A2 * ar) * e2
            xs[S_Z1 * n3 + j] = z1
            xs[S_Z2 * n3 + j] = z2
            cnpot = cnab * (z1 + z2 + (1.0 - A1 - A2) * ar)
            ep = math.exp(-s_ / p[ou + U_TP * N + k])
            cnp = cnpot + (xs[S_CNP * n3 + j] - cnpot) * ep
            xs[S_CNP * n3 + j] = cnp
            af = _ua_clamp(cnp / cnab + a0, p)
            fp, fcp = _ua_f_fc(af, cnab, a0, cd0, eta, p, ocl, ocd, ocm, spec)
            ef = math.exp(-s_ / p[ou + U_TF0 * N + k])
            xs[S_FF * n3 + j] = fp + (xs[S_FF * n3 + j] - fp) * ef
            xs[S_FC * n3 + j] = fcp + (xs[S_FC * n3 + j] - fcp) * ef

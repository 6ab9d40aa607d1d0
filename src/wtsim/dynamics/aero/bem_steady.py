"""Steady BEM rotor: the rotor integration behind the C_P / C_T / C_Q tables and the
axisymmetric per-element solution for verification (report section 4.1, eq. 4.15, with the
tip and hub loss of eq. 4.31 and the element loads of eq. 4.35).

Every element is solved with the equilibrium BEM
(:func:`wtsim.dynamics.aero.bem_induction.steady_element`) in the local inflow of its
azimuth sector (power-law shear over the element's height, tilt and cone as in the
time-domain rotor loop of :mod:`wtsim.dynamics.aero.bem`), its loads are summed along the
blade and averaged over the sectors, as CCBlade integrates a rotor;
:mod:`wtsim.dynamics.aero.cp_table` builds the steady surface on it.

References: NREL CCBlade (``ccblade.py``); Ning, A simple solution method for the BEM
equations with guaranteed convergence, Wind Energy 17 (2014).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from wtsim.dynamics.aero.bem_induction import element_loads, steady_element


@njit(cache=True)
def steady_rotor_coefficients(tsr_grid, pitch_grid, U, s_, r_, w_, ch_, tw_, sg_, cl_all, cd_all,
                              cm_all, spec, rho, R_tip, R_hub, beta, tilt, shear, hub_height,
                              n_sectors, tip_loss, hub_mode, ai_drag, ti_drag, tan_ind, fixed_ind):
    """Steady Cp, Ct, Cq over a TSR x pitch grid (CCBlade's rotor integration).

    Per azimuth sector (n_sectors equally spaced) every element is solved with
    :func:`steady_element` in the local inflow (power-law shear over the height
    of the element above the hub, tilt and cone as in the time-domain rotor evaluation
    :func:`wtsim.dynamics.aero.bem._rotor_eval`), the loads are summed with the weights
    ``w_`` and averaged over the sectors.
    lambda = Omega R_tip / U; coefficients on the swept area pi (R_tip cos beta)^2.
    Returns (cp, ct, cq, flag_counts (n_tsr, n_pitch, 6))."""
    nt = tsr_grid.shape[0]
    npi = pitch_grid.shape[0]
    N = s_.shape[0]
    G = int(spec[6])
    B = 3
    cp = np.zeros((nt, npi))
    ct = np.zeros((nt, npi))
    cq = np.zeros((nt, npi))
    flags = np.zeros((nt, npi, 6))
    cb = math.cos(beta)
    sb = math.sin(beta)
    cti = math.cos(tilt)
    sti = math.sin(tilt)
    Rs = R_tip * cb
    qA = 0.5 * rho * np.pi * Rs * Rs * U * U
    for i in range(nt):
        Om = tsr_grid[i] * U / R_tip
        for j in range(npi):
            T = 0.0
            Qt = 0.0
            for js in range(n_sectors):
                psi = 2.0 * np.pi * js / n_sectors
                spx = math.sin(psi)
                cpx = math.cos(psi)
                for k in range(N):
                    s = s_[k]
                    # element position (hub frame): x = s sin beta, radial s cos beta
                    h = -s * sb * sti + s * cb * cpx * cti
                    V = U
                    if shear != 0.0:
                        z = 1.0 + h / hub_height
                        V = U * (z ** shear if z > 0.0 else 0.0)
                    Uxa = V * cti
                    Uz = V * sti
                    wr = Uz * cpx
                    wt = -Uz * spx
                    Vx = Uxa * cb - wr * sb
                    Vy = Om * r_[k] - wt
                    theta = tw_[k] + pitch_grid[j]
                    clr = cl_all[k * G:(k + 1) * G]
                    cdr = cd_all[k * G:(k + 1) * G]
                    cmr = cm_all[k * G:(k + 1) * G]
                    phi, a, ap, F, flag = steady_element(Vx, Vy, s, sg_[k], theta, R_tip, R_hub, B,
                                                         clr, cdr, cmr, spec, tip_loss, hub_mode,
                                                         ai_drag, ti_drag, tan_ind, fixed_ind)
                    flags[i, j, flag] += 1.0
                    Un = Vx * (1.0 - a)
                    Ul = Vy * (1.0 + ap)
                    fn, fl, m, alpha, cl, cd, W, dfn = element_loads(Un, Ul, ch_[k], theta, rho,
                                                                   clr, cdr, cmr, spec)
                    T += fn * cb * w_[k]
                    Qt += fl * r_[k] * w_[k]
            T *= B / n_sectors
            Qt *= B / n_sectors
            ct[i, j] = T / qA
            cq[i, j] = Qt / (qA * Rs)
            cp[i, j] = Qt * Om / (qA * U)
    return cp, ct, cq, flags


@njit(cache=True)
def steady_annuli(U, Om, pitch, s_, r_, ch_, tw_, sg_, cl_all, cd_all, cm_all, spec, rho,
                  R_tip, R_hub, beta, tip_loss, hub_mode, ai_drag, ti_drag, tan_ind, fixed_ind):
    """Axisymmetric steady BEM per element (no tilt, no shear): arrays
    (phi, a, ap, F, flag, f_n, f_l, alpha, V_x, V_y) for verification and momentum checks."""
    N = s_.shape[0]
    G = int(spec[6])
    out = np.zeros((10, N))
    cb = math.cos(beta)
    for k in range(N):
        Vx = U * cb
        Vy = Om * r_[k]
        theta = tw_[k] + pitch
        clr = cl_all[k * G:(k + 1) * G]
        cdr = cd_all[k * G:(k + 1) * G]
        cmr = cm_all[k * G:(k + 1) * G]
        phi, a, ap, F, flag = steady_element(Vx, Vy, s_[k], sg_[k], theta, R_tip, R_hub, 3,
                                             clr, cdr, cmr, spec, tip_loss, hub_mode, ai_drag,
                                             ti_drag, tan_ind, fixed_ind)
        fn, fl, m, alpha, cl, cd, W, dfn = element_loads(Vx * (1.0 - a), Vy * (1.0 + ap), ch_[k],
                                                       theta, rho, clr, cdr, cmr, spec)
        out[0, k] = phi
        out[1, k] = a
        out[2, k] = ap
        out[3, k] = F
        out[4, k] = flag
        out[5, k] = fn
        out[6, k] = fl
        out[7, k] = alpha
        out[8, k] = Vx
        out[9, k] = Vy
    return out

"""Equilibrium BEM of one blade element: the induction solve (report section 4.1, eq. 4.15;
Prandtl's tip and hub loss, eq. 4.31; element loads, eq. 4.35).

Numba-compiled pieces of the BEM kernels (:mod:`wtsim.dynamics.aero.bem`, where the frames,
signs, relative flow and element loads are documented): Prandtl's loss factor and its
derivative, Buhl's high-induction correction, AeroDyn's fixed inductions on the tip / hub
radius, Ning's residual in the inflow angle with its bracketing and Brent's method
(:func:`steady_element`), and the element loads from the relative flow
(:func:`element_loads`).  Used by the rotor loop without dynamic inflow (quasi-steady)
and by the steady rotor of the C_P tables (:mod:`wtsim.dynamics.aero.bem_steady`).

Equilibrium BEM (eq. 4.15, in the literature form of Ning 2014 / CCBlade /
AeroDyn): per element the single residual in the inflow angle phi,

    R(phi) = sin(phi)/(1 - a) - cos(phi)/lambda_r (1 - kp)      (momentum / empirical region)
    R(phi) = sin(phi)(1 - k)  - cos(phi)/lambda_r (1 - kp)      (propeller brake, phi < 0)
    k  = sigma' c_n / (4 F sin^2 phi),   kp = sigma' c_t / (4 F sin phi cos phi)
    a  = k/(1 + k) for k <= 2/3; Buhl (2005) for 0.4 < a < 1;  a = k/(k - 1) in the brake region
    a' = kp/(1 - kp),  sigma' = B c/(2 pi s),  lambda_r = V_y/V_x

with drag included in c_n = C_L cos phi + C_D sin phi and c_t = C_L sin phi -
C_D cos phi (AeroDyn ``AIDrag``/``TIDrag`` True) and Prandtl's tip and hub loss
F = F_tip F_hub (eq. 4.31):

    F_tip = 2/pi acos(exp(-B (R_tip - s) / (2 s |sin phi|)))
    F_hub = 2/pi acos(exp(-B (s - R_hub) / (2 R_hub |sin phi|)))   (AeroDyn/CCBlade; hub_loss = 1)
    F_hub = 2/pi acos(exp(-B (s - R_hub) / (2 s |sin phi|)))       (report eq. 4.31 as printed; hub_loss = 2)

On the tip radius (or the hub radius) F = 0 and the equations have no solution; an element
there (the deck's AeroDyn nodes have one at each end) takes AeroDyn's fixed inductions
a = 1, a' = 0 (:func:`fixed_induction`; ``fixed_inductions`` of the block), or, for
CCBlade's C_P tables, is left out.

It is solved by bracketing (Ning's three brackets (0, pi/2], [-pi/4, 0),
[pi/2, pi), then a scan) and Brent's method: it never fails and never returns a
NaN.  Each element reports a state flag:

    0 normal windmill state 0 <= a <= 0.4      3 reversed tangential flow (phi > pi/2)
    1 high induction, Buhl, 0.4 < a < 1         4 negative induction a < 0 (propeller state)
    2 propeller brake (phi < 0, a > 1)          5 no valid BEM solution / no flow: loads
                                                  from the undisturbed inflow (a = a' = 0)


References: Ning, A simple solution method for the BEM equations with guaranteed
convergence, Wind Energy 17 (2014); NREL CCBlade (``ccblade.py``, ``bem.f90``);
OpenFAST AeroDyn 15 (``BEMTUncoupled.f90``: Buhl correction, tip/hub loss;
``BEMT.f90``: ``FixedInductions``); Buhl, A new empirical relationship between thrust
coefficient and induction factor for the turbulent windmill state, NREL/TP-500-36834
(2005).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from wtsim.dynamics.aero.airfoils import polar_lookup

EPS_PHI = 1e-6
F_MIN = 1e-4
R_ON = 1e-5          # relative distance within which an element is on the tip / hub radius


# ------------------------------------------------------------- small pieces
@njit(cache=True, inline="always")
def prandtl_factor(s, sin_phi, R_tip, R_hub, B, tip_loss, hub_mode):
    """Prandtl tip and hub loss factor F = F_tip F_hub (eq. 4.31), >= F_MIN."""
    sp = abs(sin_phi)
    if sp < 1e-12:
        sp = 1e-12
    F = 1.0
    if tip_loss:
        if s >= R_tip:
            F = 0.0
        else:
            f = 0.5 * B * (R_tip - s) / (s * sp)
            if f < 40.0:
                F *= 2.0 / np.pi * math.acos(math.exp(-f))
    if hub_mode > 0:
        if s <= R_hub:
            F = 0.0
        else:
            den = R_hub if hub_mode == 1 else s
            f = 0.5 * B * (s - R_hub) / (den * sp)
            if f < 40.0:
                F *= 2.0 / np.pi * math.acos(math.exp(-f))
    return max(F, F_MIN)


@njit(cache=True, inline="always")
def prandtl_factor_d(s, sin_phi, R_tip, R_hub, B, tip_loss, hub_mode):
    """(F, dF/d|sin phi|) of :func:`prandtl_factor` (F >= F_MIN; derivative 0 where clipped)."""
    sp = abs(sin_phi)
    if sp < 1e-12:
        sp = 1e-12
    Ft = 1.0
    dFt = 0.0
    Fh = 1.0
    dFh = 0.0
    if tip_loss:
        if s >= R_tip:
            Ft = 0.0
        else:
            f = 0.5 * B * (R_tip - s) / (s * sp)
            if f < 40.0:
                e = math.exp(-f)
                Ft = 2.0 / np.pi * math.acos(e)
                dFt = -2.0 / np.pi * e / math.sqrt(1.0 - e * e) * f / sp
    if hub_mode > 0:
        if s <= R_hub:
            Fh = 0.0
        else:
            den = R_hub if hub_mode == 1 else s
            f = 0.5 * B * (s - R_hub) / (den * sp)
            if f < 40.0:
                e = math.exp(-f)
                Fh = 2.0 / np.pi * math.acos(e)
                dFh = -2.0 / np.pi * e / math.sqrt(1.0 - e * e) * f / sp
    F = Ft * Fh
    if F < F_MIN:
        return F_MIN, 0.0
    return F, dFt * Fh + Ft * dFh


@njit(cache=True, inline="always")
def fixed_induction(s, R_tip, R_hub, tip_loss, hub_mode, fixed_ind):
    """True, with ``fixed_ind``, for an element on the tip radius (with tip loss) or on the
    hub radius (with hub loss).  There the Prandtl factor F vanishes and the momentum
    balance has no solution (Buhl's C_T at F = 0 is not zero, the plain one is): AeroDyn
    gives such an element the fixed inductions a = 1, a' = 0 (OpenFAST ``BEMT.f90``,
    ``FixedInductions``), no axial flow, phi = 0, alpha = -theta, and its loads follow from
    the polar there.  CCBlade (``fixed_ind`` False, ROSCO's C_P tables) solves the element
    like any other, with F clipped to F_MIN.  Only a layout with a node on the tip or the
    hub radius (the AeroDyn-node layout) has such an element; "on" within R_ON R_tip (the
    NREL 5-MW deck puts its last node at 61.4999 m, 0.1 mm inside the tip, for BeamDyn).

    On the NREL 5-MW's tip node at 20 m/s (pitch 17 deg, alpha -17 deg) that is a normal
    force of -5.9 kN/m instead of ~0, and OpenFAST's tip deflection (OoPDefl1) is 0.2 m
    smaller for it at every wind speed."""
    if not fixed_ind:
        return False
    tol = R_ON * R_tip
    return (tip_loss and s >= R_tip - tol) or (hub_mode > 0 and s <= R_hub + tol)


@njit(cache=True, inline="always")
def buhl_induction(k, F):
    """Axial induction from k in Buhl's empirical (high-induction) region, a in (0.4, 1)."""
    g1 = 2.0 * F * k - (10.0 / 9.0 - F)
    g2 = 2.0 * F * k - (4.0 / 3.0 - F) * F
    g3 = 2.0 * F * k - (25.0 / 9.0 - 2.0 * F)
    if abs(g3) < 1e-6:
        return 1.0 - 0.5 / math.sqrt(abs(g2))
    return (g1 - math.sqrt(abs(g2))) / g3


@njit(cache=True, inline="always")
def thrust_coefficient_momentum(a, F):
    """Local thrust coefficient of momentum theory with Buhl's correction (a > 0.4)
    and the propeller-brake branch (a > 1), as used by CCBlade/AeroDyn."""
    if a <= 0.4:
        return 4.0 * F * a * (1.0 - a)
    if a < 1.0:
        return 8.0 / 9.0 + (4.0 * F - 40.0 / 9.0) * a + (50.0 / 9.0 - 4.0 * F) * a * a
    return 4.0 * F * a * (a - 1.0)


@njit(cache=True)
def _residual(phi, Vx, Vy, s, sigma, theta, R_tip, R_hub, B, cl_row, cd_row, cm_row, spec,
              tip_loss, hub_mode, ai_drag, ti_drag, tan_ind):
    """Ning's residual at phi and the induction factors there.

    Returns (R, a, ap, F, valid, brake)."""
    sphi = math.sin(phi)
    cphi = math.cos(phi)
    cl, cd, cm, dcl, dcd = polar_lookup(phi - theta, cl_row, cd_row, cm_row, spec)
    cn = cl * cphi + (cd * sphi if ai_drag else 0.0)
    ct = cl * sphi - (cd * cphi if ti_drag else 0.0)
    F = prandtl_factor(s, sphi, R_tip, R_hub, B, tip_loss, hub_mode)
    k = sigma * cn / (4.0 * F * sphi * sphi)
    if tan_ind:
        den = 4.0 * F * sphi * cphi
        if abs(den) < 1e-12:
            den = 1e-12 if den >= 0 else -1e-12
        kp = sigma * ct / den
    else:
        kp = 0.0
    lam = Vy / Vx
    valid = True
    brake = phi < 0.0
    if not brake:
        if k <= 2.0 / 3.0:
            if abs(1.0 + k) < 1e-12:
                a = 1e6
            else:
                a = k / (1.0 + k)
            if k < -1.0:
                valid = False
            R = sphi * (1.0 + k) - cphi / lam * (1.0 - kp)
        else:
            a = buhl_induction(k, F)
            om = 1.0 - a
            if om < 1e-12:
                om = 1e-12
            R = sphi / om - cphi / lam * (1.0 - kp)
    else:
        if abs(k - 1.0) < 1e-12:
            a = 1e6
            valid = False
        else:
            a = k / (k - 1.0)
        if k <= 1.0:
            valid = False
        R = sphi * (1.0 - k) - cphi / lam * (1.0 - kp)
    if abs(1.0 - kp) < 1e-12:
        ap = 1e6
    else:
        ap = kp / (1.0 - kp)
    if not tan_ind:
        ap = 0.0
    return R, a, ap, F, valid, brake


@njit(cache=True)
def _brent(lo, hi, f_lo, f_hi, Vx, Vy, s, sigma, theta, R_tip, R_hub, B, cl_row, cd_row, cm_row,
           spec, tip_loss, hub_mode, ai_drag, ti_drag, tan_ind):
    """Brent's root finder on the residual in [lo, hi] with f(lo) f(hi) <= 0."""
    a_ = lo
    b_ = hi
    fa = f_lo
    fb = f_hi
    if fa == 0.0:
        return a_
    if fb == 0.0:
        return b_
    c_ = a_
    fc = fa
    d_ = b_ - a_
    e_ = d_
    for _ in range(100):
        if fb * fc > 0.0:
            c_ = a_
            fc = fa
            d_ = b_ - a_
            e_ = d_
        if abs(fc) < abs(fb):
            a_ = b_
            b_ = c_
            c_ = a_
            fa = fb
            fb = fc
            fc = fa
        tol = 2.0 * 2.2e-16 * abs(b_) + 0.5e-10
        m = 0.5 * (c_ - b_)
        if abs(m) <= tol or fb == 0.0:
            return b_
        if abs(e_) >= tol and abs(fa) > abs(fb):
            s_ = fb / fa
            if a_ == c_:
                pp = 2.0 * m * s_
                qq = 1.0 - s_
            else:
                qq = fa / fc
                r_ = fb / fc
                pp = s_ * (2.0 * m * qq * (qq - r_) - (b_ - a_) * (r_ - 1.0))
                qq = (qq - 1.0) * (r_ - 1.0) * (s_ - 1.0)
            if pp > 0.0:
                qq = -qq
            else:
                pp = -pp
            if 2.0 * pp < min(3.0 * m * qq - abs(tol * qq), abs(e_ * qq)):
                e_ = d_
                d_ = pp / qq
            else:
                d_ = m
                e_ = m
        else:
            d_ = m
            e_ = m
        a_ = b_
        fa = fb
        if abs(d_) > tol:
            b_ += d_
        else:
            b_ += tol if m > 0 else -tol
        fb = _residual(b_, Vx, Vy, s, sigma, theta, R_tip, R_hub, B, cl_row, cd_row, cm_row, spec,
                       tip_loss, hub_mode, ai_drag, ti_drag, tan_ind)[0]
    return b_


@njit(cache=True)
def steady_element(Vx, Vy, s, sigma, theta, R_tip, R_hub, B, cl_row, cd_row, cm_row, spec,
                   tip_loss, hub_mode, ai_drag, ti_drag, tan_ind, fixed_ind):
    """Equilibrium BEM of one element (eq. 4.15, Ning 2014): (phi, a, ap, F, flag).

    ``theta`` = twist + pitch; ``Vx``, ``Vy``: normal and leadwise velocities of the
    undisturbed relative flow.  Never fails: without a valid solution flag 5 and
    a = a' = 0 are returned.  With ``fixed_ind``, on the tip or hub radius with its loss
    factor on, AeroDyn's fixed inductions a = 1, a' = 0 (:func:`fixed_induction`)."""
    if fixed_induction(s, R_tip, R_hub, tip_loss, hub_mode, fixed_ind):
        return math.atan2(0.0, Vy), 1.0, 0.0, F_MIN, 0
    if Vx < 1e-3 or Vy < 1e-3 or s <= R_hub or s >= R_tip:
        return math.atan2(Vx, Vy), 0.0, 0.0, 1.0, 5
    args = (Vx, Vy, s, sigma, theta, R_tip, R_hub, B, cl_row, cd_row, cm_row, spec,
            tip_loss, hub_mode, ai_drag, ti_drag, tan_ind)
    lo = EPS_PHI
    hi = 0.5 * np.pi
    f_lo = _residual(lo, *args)[0]
    f_hi = _residual(hi, *args)[0]
    found = f_lo * f_hi <= 0.0
    if not found:
        g_lo = _residual(-0.25 * np.pi, *args)[0]
        g_hi = _residual(-EPS_PHI, *args)[0]
        if g_lo < 0.0 and g_hi > 0.0:
            lo, hi, f_lo, f_hi = -0.25 * np.pi, -EPS_PHI, g_lo, g_hi
            found = True
        else:
            g_lo = f_hi
            g_hi = _residual(np.pi - EPS_PHI, *args)[0]
            if g_lo * g_hi <= 0.0:
                lo, hi, f_lo, f_hi = 0.5 * np.pi, np.pi - EPS_PHI, g_lo, g_hi
                found = True
    if not found:
        # scan the whole circle for any sign change with a valid solution
        n = 72
        prev_phi = -np.pi + EPS_PHI
        prev_f = _residual(prev_phi, *args)[0]
        for i in range(1, n + 1):
            ph = -np.pi + EPS_PHI + i * (2.0 * np.pi - 2.0 * EPS_PHI) / n
            if abs(ph) < EPS_PHI:
                ph = EPS_PHI
            f = _residual(ph, *args)[0]
            if prev_f * f <= 0.0 and (prev_phi > 0.0) == (ph > 0.0):
                lo, hi, f_lo, f_hi = prev_phi, ph, prev_f, f
                found = True
                break
            prev_phi = ph
            prev_f = f
    if not found:
        return math.atan2(Vx, Vy), 0.0, 0.0, 1.0, 5
    phi = _brent(lo, hi, f_lo, f_hi, *args)
    R, a, ap, F, valid, brake = _residual(phi, *args)
    if not valid or not (abs(a) < 1e3) or not (abs(ap) < 1e3):
        return math.atan2(Vx, Vy), 0.0, 0.0, F, 5
    if brake:
        flag = 2
    elif phi > 0.5 * np.pi:
        flag = 3
    elif a < 0.0:
        flag = 4
    elif a > 0.4:
        flag = 1
    else:
        flag = 0
    return phi, a, ap, F, flag


@njit(cache=True, inline="always")
def element_loads(Un, Ul, chord, theta, rho, cl_row, cd_row, cm_row, spec):
    """Element loads per unit span (eq. 4.35) from the relative flow.

    Returns (f_n, f_l, m, alpha, cl, cd, W, df_n/dU_n)."""
    W2 = Un * Un + Ul * Ul
    W = math.sqrt(W2)
    phi = math.atan2(Un, Ul)
    alpha = phi - theta
    cl, cd, cm, dcl, dcd = polar_lookup(alpha, cl_row, cd_row, cm_row, spec)
    h = 0.5 * rho * chord
    fn = h * W * (cl * Ul + cd * Un)
    fl = h * W * (cl * Un - cd * Ul)
    m = -h * chord * W2 * cm
    if W > 1e-9:
        dal = Ul / W2
        dfn = h * ((Un / W) * (cl * Ul + cd * Un) + W * (dcl * dal * Ul + dcd * dal * Un + cd))
    else:
        dfn = 0.0
    if alpha < -np.pi or alpha >= np.pi:
        alpha = (alpha + np.pi) % (2.0 * np.pi) - np.pi
    return fn, fl, m, alpha, cl, cd, W, dfn

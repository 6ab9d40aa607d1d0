"""Blade-element momentum (BEM) rotor kernels with dynamic inflow: the aerodynamic conversion system.

Report section 4.2 (eqs. 4.28-4.35) and the oblique-inflow terms of section 5.1.3
(eqs. 5.70, 5.74-5.76): the rotor loop over blades and elements, the annulus induction
ODE and the block's output and update kernels.  Pure numba-compiled functions on flat
float64 arrays (layout: :mod:`wtsim.dynamics.aero.bem_layout`).  The equilibrium BEM of an
element (section 4.1, eq. 4.15) is :mod:`wtsim.dynamics.aero.bem_induction`, the unsteady
airfoil states :mod:`wtsim.dynamics.aero.bem_unsteady`, the steady rotor of the C_P tables
:mod:`wtsim.dynamics.aero.bem_steady`; :mod:`wtsim.dynamics.aero.bem_block` is the thin
block adapter, :mod:`wtsim.dynamics.aero.cp_table` the steady surface.

Frames and signs
----------------
Hub frame: x along the shaft, downwind; z up (in the vertical plane of the shaft);
y to the left looking downwind.  The rotor turns positively about x (clockwise
seen from upwind).  Blade X (X = 0, 1, 2) has azimuth psi_X = psi + X 2 pi / 3
(psi: azimuth of blade 1, 0 = pointing up, as ElastoDyn), radial direction
e_r = (0, -sin psi_X, cos psi_X) and direction of motion e_t = (0, -cos psi_X, -sin psi_X).
The blade is coned by beta (ElastoDyn ``PreCone``, positive downwind); an element
at distance s from the apex along the blade lies at radius r = s cos beta.

Wind (eq. 5.73/5.74): with the yaw error delta (the wind direction relative to the
rotor axis, positive in the sense of OpenFAST InflowWind ``PropagationDir``: the
wind is turned from +x towards -y, i.e. clockwise seen from above) and the
effective tilt phi_tl (hub lifted up positive; = -ElastoDyn ``ShftTilt``), the
undisturbed wind of speed U has the hub-frame components

    U_ax = U cos(delta) cos(phi_tl),  U_y = -U sin(delta),  U_tilt = U_z = U cos(delta) sin(phi_tl).

(|U_y| is the report's U_yaw.)  Relative flow at element k of blade X, normal to
the coned blade (downwind positive) and leadwise (against the motion, positive
when the flow drives the blade):

    V_x = U_ax cos beta - (w . e_r) sin beta                      (axial wind, eq. 4.30)
    V_y = Omega r - u_tg,   u_tg = w . e_t = -(U_y cos psi_X + U_z sin psi_X)   (eq. 5.75)
    U_n = V_x - v_n - u_i,k (1 + K_X,k),   U_l = (V_y + v_l) (1 + a')           (eq. 4.34)

u_tg, the periodic tangential wind of eq. 5.75, reduces U_l when positive (as the
report states).  v_n, v_l are the element's structural velocities (normal,
downwind positive; lead, in the direction of rotation), rigid rotation excluded,
and the setting angle (pitch + elastic torsion) replaces the pitch in
theta = twist + setting angle: inputs of :class:`BEMAeroElastic`, outputs of the
structural model; without it (rigid blades) v_n = v_l = 0 and the setting angle
is the pitch.  As in AeroDyn the tangential induction factor multiplies the whole
leadwise flow, structural velocity included.  The flexible blade's elastic cone g
(its out-of-plane bending slope, downwind positive; a further input) cones each
element by beta + g in V_x and in its thrust component, as AeroDyn orients the BEM
of each node by the deflected blade (``BEM_Mod`` 1, the frame without sweep, pitch
and twist): a blade bent 4.5 m downwind at the tip (10 m/s) converts 0.7 % less
than the straight one.  A curved (prebent) blade's nodes are coned the same way by AeroDyn's
``BlCrvAng`` (a per-element parameter, 0 for a straight blade; on the flexible blades, where it
and the bending slope make the blade's shape together, see ``BEMAero.from_turbine``): the NREL 2.8-MW tip, curved
8.3 deg upwind, sees less normal flow, its OoPDefl1 falls by 0.04 m at 22 m/s and the pitch
that holds rated power by 0.1 deg.  The element radius stays the undeflected s cos beta (the
bending shortening and the precone's radial shift of a 4.5 m tip deflection,
-0.25 / +0.2 m, nearly cancel), and the element loads act on the structure along
its undeflected directions (the linear model's loads).  With a
positive yaw error the blade at psi_X = 0 (up) retreats from the lateral wind
(u_tg = U sin delta > 0) and the skewed wake lies to the right (Psi_obl = +90 deg),
so the 1P load phase reverses with the sign of delta.

Per-blade wind (``BEMAeroPerBlade``): the blade-effective winds of the wind block
are axial components, U_ax,X = cos(delta) cos(phi_tl) U_X (+ shear, tower shadow);
the kernel divides them by cos(delta) cos(phi_tl) to recover U_X, so that the yaw
and tilt projection is applied once.

Element loads (eq. 4.35, standard form), with W^2 = U_n^2 + U_l^2, the inflow angle
phi = atan2(U_n, U_l) and the angle of attack alpha = phi - (twist + pitch):

    f_n = 1/2 rho c W (C_L U_l + C_D U_n)     normal force per unit span, downwind positive
    f_l = 1/2 rho c W (C_L U_n - C_D U_l)     lead force per unit span, in the direction of rotation
    m   = -1/2 rho c^2 W^2 C_M                pitching moment per unit span, nose-down positive
                                              (the polars' C_M is nose-up positive, AeroDyn convention)

Induction: without dynamic inflow each element takes the equilibrium BEM (eq. 4.15,
Ning 2014, with Buhl's correction and Prandtl's tip and hub loss, eq. 4.31) of
:func:`wtsim.dynamics.aero.bem_induction.steady_element`, and its state flag (0 normal,
1 high induction, 2 propeller brake, 3 reversed tangential flow, 4 negative induction,
5 no valid solution); an element on the tip or hub radius takes AeroDyn's fixed
inductions a = 1, a' = 0 (:func:`wtsim.dynamics.aero.bem_induction.fixed_induction`).

Dynamic inflow (eq. 4.28, ECN differential-equation model, Snel & Schepers 1995):
per annulus k one state, the annulus-average axial induction speed u_i,k:

    R f_a,k du_i,k/dt = S_k - G_k
    S_k = sum_X f_n,X,k / (4 pi rho s_k)                     (blade loads, eq. 4.28 right side)
    G_k = F_k u_i,k U_tr,k + [V_x,k^2 (5 a - 2)^2 / 18]_{0.4 < a < 1}   (momentum + Buhl)
    U_tr,k = 1/3 sum_X sqrt((V_x,X,k - u_i,k)^2 + U_yaw^2 + U_tilt^2)    (eq. 4.29 / 4.32, "glauert")
    U_tr,k = 1/3 sum_X |V_x,X,k - u_i,k|                                 ("axial", default)
    F_k = 1/3 sum_X F_X,k                                                (eq. 4.31)
    f_a(r/R) = 2 pi / int_0^{2pi} (1 - x cos psi)/(1 + x^2 - 2 x cos psi)^{3/2} dpsi   (eq. 4.33)

with a = u_i,k / V_x,k.  Replaced by the literature form where the transcription
is garbled or the model breaks down:

(i) eq. 4.28's momentum term F u_i U_tr is extended above a = 0.4 by Buhl's
    empirical correction (the increment C_T,Buhl - 4 F a (1 - a) = 2/9 (5a - 2)^2),
    so that the equilibrium of the ODE is the equilibrium BEM with Buhl's
    correction (and for a > 1 the propeller-brake momentum F u |V_x - u|, as
    CCBlade/AeroDyn);
(ii) the momentum balance is written per unit blade span normal to the coned
    blade with sigma' = B c/(2 pi s), as Ning/CCBlade (eq. 4.28 uses the
    rotor-plane annulus r dr and the axial force f_n cos beta; the two differ by
    cos^2 beta, 0.2 % at 2.5 deg cone);
(iii) eq. 4.29 is garbled; it is read as eq. 4.32 with the annulus-uniform
    induction speed, i.e. Glauert's transport speed with the in-plane wind.  That
    form ("glauert") makes the wake transport grow with the yaw angle so much that
    the power at 30 deg yaw error falls only by cos^1.3 (NREL 5-MW, 8 m/s) --
    less than measured (about cos^1.8..cos^2) and than OpenFAST AeroDyn with its
    default ``SkewMomCorr = False`` (about cos^3).  The default ("axial") is
    AeroDyn's: only the axial flow transports the wake; the yaw and tilt
    components still enter the blade kinematics and the skew correction;
(iv) the Prandtl factor (eq. 4.31) is evaluated per element with the inflow
    angle of the element (AeroDyn, CCBlade), d = 2 pi s |sin phi| / B, rather
    than from U_tr and Omega r; F is computed at the inflow angle without
    tangential induction, phi0 = atan2(U_n, V_y) (which is eq. 4.31's geometry
    with U_n for U_tr), and carried to the final phi to first order;
(v) f_a: the printed eq. 4.33 lost its fraction bar; it is 2 pi divided by the
    in-plane Biot-Savart integral of a ring vortex, so f_a = 1 at the centre and
    -> 0 at the tip (evaluated at build time by adaptive quadrature);
(vi) the tangential induction a' is algebraic (instantaneous, as the report) but
    solved per element from the local tangential momentum balance
    a' = kp (1 + a'), kp = sigma' c_t / (4 F sin phi cos phi) (AeroDyn/CCBlade)
    rather than annulus-averaged -- identical in axisymmetric flow.  It is found
    by Newton steps from a' = 0 (default 1; the polar is linearised in phi about
    phi0, |phi - phi0| being a fraction of a degree); one step leaves an error
    below 5e-6 in power and thrust, each further step squares it.  The loads
    are then evaluated at the final a'.

The ODE is integrated with the exponential (Rosenbrock-) Euler step, exact for
the linearised equation and unconditionally stable:

    u(t + dt) = u + dt h(u) (exp(J dt) - 1)/(J dt),   h = (S - G)/(R f_a),  J = dh/du

with J from the polar slopes and the momentum term (the tip annuli, with small
f_a, are stiff: time constants down to ~0.1 s; at dt = 0.01 s explicit schemes
would need care, this one does not).  Without dynamic inflow each element takes
the equilibrium BEM at every step (quasi-steady; the state then holds the
blade-averaged induction speed).

Oblique inflow (section 5.1.3): the yaw and tilt components (eq. 5.74) enter
V_x, V_y (and U_tr with "glauert") above; the skew angle at 2/3 R (eq. 5.70)
xi = atan(sqrt(U_yaw^2 + U_tilt^2) / (U_ax - u_i,2/3R)) and the azimuth of the
downwind side Psi_obl (the direction of the in-plane wind, eq. 5.68) give the
azimuth-dependent axial induction variation (eq. 5.76) applied per element as
u_i,k (1 + K):

    glauert  (5.76a): K = 15 pi/32 (r/R) tan(xi/2) cos(psi_X - Psi_obl)
    schepers (5.76b): K = (r/R)/(2/3) tan(xi/2) [c1 cos(psi_X - Psi_obl - psi1) + c2 cos(2 (psi_X - Psi_obl) - psi2)]

The report applies the 2/3 R value blade-uniformly; here the standard radial
shape r/R of Glauert's correction is kept and the 2/3 R value sets the amplitude.
The report does not list the PHATAS f_skew coefficients of 5.76b: c1, psi1, c2,
psi2 are parameters (defaults c1 = 15 pi/48, the Glauert amplitude at 2/3 R,
psi1 = c2 = psi2 = 0).

Unsteady airfoil aerodynamics (``P_UA``, AeroDyn UA_Mod 3, reduced Beddoes-Leishman):
:mod:`wtsim.dynamics.aero.bem_unsteady`.  As in AeroDyn the induction is solved on the
static polar and the unsteady coefficients act on the element loads only.

Rotor totals: thrust T = sum f_n cos(beta) ds along the shaft, torque
Q = sum f_l r ds, power P = Q Omega; blade root moments about the root
(hub radius on the coned pitch axis), aerodynamic part only, in OpenFAST's coned
blade frame (zc along the blade, xc out of plane downwind, yc = zc x xc towards
the trailing edge): RootMyc = sum f_n (s - R_hub) ds (out of plane, positive
downwind bending), RootMxc = sum f_l (s - R_hub) ds (in plane, positive for a
driving lead force).

References: OpenFAST AeroDyn 15 (``BEMTUncoupled.f90``: Buhl correction, tip/hub loss,
skewed-wake correction); Buhl, A new empirical relationship between thrust
coefficient and induction factor for the turbulent windmill state, NREL/TP-500-36834
(2005); Snel & Schepers, Joint investigation of dynamic inflow effects and
implementation of an engineering method, ECN-C--94-107 (1995); welib
(``welib/dyninflow/DynamicInflow.py``, Oye's model, for comparison of time scales);
Ning, A simple solution method for the BEM equations with guaranteed convergence, Wind
Energy 17 (2014); NREL CCBlade (``ccblade.py``).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from wtsim.dynamics.aero.bem_induction import F_MIN, fixed_induction, prandtl_factor_d, steady_element
from wtsim.dynamics.aero.bem_layout import (A_CHORD, A_CURVE, A_DS, A_FA, A_R, A_S, A_SIGMA, A_SPAN, A_TWIST,
                                            HEADER, N_ARRAYS, N_ELEM_OUT, N_UA_STATES, OBL_GLAUERT,
                                            P_AIDRAG, P_C1, P_C2, P_DYN, P_ELASTIC, P_FIXIND, P_HUBLOSS,
                                            P_K23, P_N, P_NACYAW, P_NGRID, P_NITER, P_OBL, P_PRECONE,
                                            P_PSI1, P_PSI2, P_RHO, P_RHUB, P_RSWEPT, P_RTIP, P_SKEWMAX,
                                            P_SKEWMOM, P_SPEC, P_TANIND, P_TIDRAG, P_TILT, P_TIPLOSS,
                                            P_UA, P_W23, P_WINDMODE, U_ON, WORK_ROWS, Y_ABNORMAL, Y_CP,
                                            Y_CT, Y_POWER, Y_SCALARS, Y_THRUST, Y_TORQUE, Y_TSR,
                                            _lookup_flat)
from wtsim.dynamics.aero.bem_unsteady import _ua_output, _ua_weight, ua_advance

GLAUERT_K = 15.0 * np.pi / 32.0


# ------------------------------------------------------------ rotor evaluation
@njit(cache=True, fastmath={"arcp", "contract", "afn"})
def _rotor_eval(xind, u, p, y, write_y, work):
    """All blades and elements at induction state ``xind``.

    Fills ``work`` (9 x N): blade sums of f_n, df_n/du, F, U_tr, dU_tr/du, V_x
    (see :func:`_annulus_rates`) and the quasi-steady induction speed; writes the
    block outputs to ``y`` when ``write_y``.

    Per element (dynamic inflow): the inflow angle phi0 without tangential
    induction gives the polar values, their slopes and the Prandtl factor F;
    a' then takes ``niter`` Newton steps on h(a') = a' - (1 + a') kp(a'),
    kp = sigma' c_t/(4 F sin phi cos phi), with c_l, c_d linearised in phi about phi0
    (phi - phi0 = O(a' sin phi cos phi), a fraction of a degree); the loads are
    then evaluated at the final a' (polar looked up at the final alpha) and F is
    carried to the final phi to first order."""
    N = int(p[P_N])
    B = 3
    rho = p[P_RHO]
    R_tip = p[P_RTIP]
    R_hub = p[P_RHUB]
    beta = p[P_PRECONE]
    tilt = p[P_TILT]
    dyn = p[P_DYN] > 0.5
    obl = int(p[P_OBL])
    tip_loss = p[P_TIPLOSS] > 0.5
    hub_mode = int(p[P_HUBLOSS])
    ai_drag = p[P_AIDRAG] > 0.5
    ti_drag = p[P_TIDRAG] > 0.5
    tan_ind = p[P_TANIND] > 0.5
    fixed_ind = p[P_FIXIND] > 0.5
    niter = int(p[P_NITER])
    G = int(p[P_NGRID])
    spec = p[P_SPEC:P_SPEC + 7]
    o = HEADER
    o_s = o + A_S * N
    o_r = o + A_R * N
    o_ds = o + A_DS * N
    o_ch = o + A_CHORD * N
    o_tw = o + A_TWIST * N
    o_sg = o + A_SIGMA * N
    o_sp = o + A_SPAN * N
    o_cv = o + A_CURVE * N
    oc = o + N_ARRAYS * N
    NG = N * G
    ou = oc + 3 * NG
    ua = p[P_UA] > 0.5 and xind.shape[0] >= (1 + 3 * N_UA_STATES) * N
    xua = xind[N:]

    # ---- inputs
    if p[P_WINDMODE] > 0.5:
        U0 = u[0]
        U1 = u[1]
        U2 = u[2]
        iu = 3
    else:
        U0 = u[0]
        U1 = u[0]
        U2 = u[0]
        iu = 1
    Om = u[iu]
    psi = u[iu + 1]
    delta = u[iu + 5]
    elastic = p[P_ELASTIC] > 0.5
    ie = iu + 6                       # elastic inputs: v_n, v_l, setting angle, cone (3N each)
    delta_wind = delta                # the wind block's projection (per-blade winds are axial)
    if p[P_NACYAW] > 0.5:
        delta = delta - u[ie + (12 * N if elastic else 0)]
    cb = math.cos(beta)
    sb = math.sin(beta)
    cdl = math.cos(delta)
    sdl = math.sin(delta)
    ex = cdl * math.cos(tilt)
    exw = math.cos(delta_wind) * math.cos(tilt)
    if p[P_WINDMODE] > 0.5 and exw > 0.1:
        # blade-effective winds are already axial (the wind block projects the wind
        # on the rotor axis at nacelle yaw 0, wind/blade_wind.py): back to the wind
        # speed U the decomposition below expects, so the yaw and tilt act once
        U0 /= exw
        U1 /= exw
        U2 /= exw
    Ubar = (U0 + U1 + U2) / 3.0
    ey = -sdl
    ez = cdl * math.sin(tilt)
    uip = math.sqrt(ey * ey + ez * ez)          # in-plane wind per unit U

    # ---- skew (eqs. 5.68-5.70, 5.76)
    t2 = 0.0
    psi_obl = 0.0
    if obl > 0 and uip * abs(Ubar) > 1e-6:
        k23 = int(p[P_K23])
        w23 = p[P_W23]
        ui23 = (1.0 - w23) * xind[k23] + w23 * xind[k23 + 1]
        den = Ubar * ex - ui23
        if den < 1e-3 * abs(Ubar) + 1e-6:
            den = 1e-3 * abs(Ubar) + 1e-6
        xi = math.atan2(uip * abs(Ubar), den)
        if xi > p[P_SKEWMAX]:
            xi = p[P_SKEWMAX]
        t2 = math.tan(0.5 * xi)
        psi_obl = math.atan2(-ey, ez)
    if obl == OBL_GLAUERT:
        c1 = GLAUERT_K * (2.0 / 3.0)
        c2 = 0.0
        ps1 = 0.0
        ps2 = 0.0
    else:
        c1 = p[P_C1]
        c2 = p[P_C2]
        ps1 = p[P_PSI1]
        ps2 = p[P_PSI2]

    for j in range(9 * N):
        work[j] = 0.0     # annulus sums (alpha, W per element follow, always written)
    T = 0.0
    Q = 0.0
    n_abn = 0.0
    oy = Y_SCALARS
    n3 = 3 * N
    for X in range(B):
        Ub = U0 if X == 0 else (U1 if X == 1 else U2)
        th_b = u[iu + 2 + X]
        Uy = Ub * ey
        Uz = Ub * ez
        Uxa = Ub * ex
        psx = psi + X * (2.0 * np.pi / 3.0)
        spx = math.sin(psx)
        cpx = math.cos(psx)
        wr = -Uy * spx + Uz * cpx
        wt = -Uy * cpx - Uz * spx
        Kb = 0.0
        if t2 != 0.0:
            dps = psx - psi_obl
            Kb = t2 * (c1 * math.cos(dps - ps1) + c2 * math.cos(2.0 * dps - ps2)) * 1.5
        uip2 = (uip * Ub) * (uip * Ub) if p[P_SKEWMOM] > 0.5 else 0.0
        mop = 0.0
        mip = 0.0
        for k in range(N):
            s = p[o_s + k]
            rk = p[o_r + k]
            chord = p[o_ch + k]
            sigma = p[o_sg + k]
            ocl = oc + k * G
            ocd = ocl + NG
            ocm = ocd + NG
            cbk = cb
            sbk = sb
            crv = p[o_cv + k]
            if crv != 0.0:                        # the node's curvature cones it (BlCrvAng)
                cbk = math.cos(beta + crv)
                sbk = math.sin(beta + crv)
            j = X * N + k
            if elastic:
                # elastic cone g: cos/sin(beta + g) by the angle sum, g by its series (|g| <= 0.5
                # rad: error < 2e-5; the flap slope of a loaded blade is ~0.15 rad at the tip)
                g = u[ie + 9 * N + j]
                if g > 0.5:
                    g = 0.5
                elif g < -0.5:
                    g = -0.5
                g2 = g * g
                cg = 1.0 - g2 * (0.5 - g2 * (1.0 / 24.0 - g2 / 720.0))
                sg = g * (1.0 - g2 * (1.0 / 6.0 - g2 * (1.0 / 120.0 - g2 / 5040.0)))
                c0k = cbk
                cbk = c0k * cg - sbk * sg
                sbk = sbk * cg + c0k * sg
            Vx = Uxa * cbk - wr * sbk
            Vy = Om * rk - wt
            if elastic:
                Vx -= u[ie + j]                   # the element moving downwind sees less wind
                Vy += u[ie + 3 * N + j]           # moving with the rotation: more leadwise flow
                theta = p[o_tw + k] + u[ie + 6 * N + j]
            else:
                theta = p[o_tw + k] + th_b
            K = Kb * (s / R_tip)
            flag = 0
            ap = 0.0
            F = 1.0
            dF = 0.0
            W0 = 0.0
            phi0 = 0.0
            s0 = 0.0
            c0 = 1.0
            fixed = fixed_induction(s, R_tip, R_hub, tip_loss, hub_mode, fixed_ind)
            if dyn:
                ui = Vx if fixed else xind[k] * (1.0 + K)
                Un = Vx - ui
                W0 = math.sqrt(Un * Un + Vy * Vy)
                if W0 > 1e-9:
                    s0 = Un / W0
                    c0 = Vy / W0
                    F, dF = prandtl_factor_d(s, s0, R_tip, R_hub, B, tip_loss, hub_mode)
                    phi0 = math.atan2(Un, Vy)
                    if tan_ind and niter > 0 and not fixed:
                        cl0, cd0, cm0, dcl, dcd = _lookup_flat(phi0 - theta, p, ocl, ocd, ocm, spec)
                        # Newton steps on h(a') = a' - (1 + a') kp(a'), from a' = 0
                        q = sigma / (4.0 * F * Un) if abs(Un) > 1e-9 else 0.0
                        for it in range(niter):
                            Ul = Vy * (1.0 + ap)
                            if abs(Ul) < 1e-9 or q == 0.0:
                                break
                            W = math.sqrt(Un * Un + Ul * Ul)
                            dphi = (Un * c0 - Ul * s0) / W
                            dphida = -Un * Vy / (W * W)
                            clv = cl0 + dcl * dphi
                            Nn = clv * Un
                            dN = dcl * dphida * Un
                            if ti_drag:
                                cdv = cd0 + dcd * dphi
                                Nn -= cdv * Ul
                                dN -= dcd * dphida * Ul + cdv * Vy
                            dW = Ul * Vy / W
                            kp = q * Nn * W / Ul
                            dkp = q * ((dN * W + Nn * dW) / Ul - Nn * W * Vy / (Ul * Ul))
                            hh = ap - (1.0 + ap) * kp
                            dh = 1.0 - kp - (1.0 + ap) * dkp
                            if abs(dh) < 1e-6:
                                break
                            ap -= hh / dh
                            if ap > 1.0:
                                ap = 1.0
                            elif ap < -1.0:
                                ap = -1.0
            else:
                clr = p[ocl:ocl + G]
                cdr = p[ocd:ocd + G]
                cmr = p[ocm:ocm + G]
                phi_s, a_s, ap_s, F_s, flag = steady_element(
                    Vx, Vy, s, sigma, theta, R_tip, R_hub, B, clr, cdr, cmr, spec,
                    tip_loss, hub_mode, ai_drag, ti_drag, tan_ind, fixed_ind)
                ui = Vx if fixed else a_s * Vx * (1.0 + K)
                ap = ap_s
                F = F_s
                work[8 * N + k] += a_s * Vx / 3.0
                Un = Vx - ui
            # loads at the final a' (eq. 4.35); phi = phi0 + asin(sin(phi - phi0)), the
            # small-angle form of the difference (|phi - phi0| < 0.05 rad: error < 2e-5 rad)
            Ul = Vy * (1.0 + ap)
            W2 = Un * Un + Ul * Ul
            W = math.sqrt(W2)
            if dyn and W0 > 1e-9:
                if ap == 0.0:
                    alpha = phi0 - theta
                else:
                    dphi = (Un * c0 - Ul * s0) / W
                    alpha = phi0 + dphi + dphi * dphi * dphi / 6.0 - theta
                    # Prandtl factor at the final inflow angle, first order about phi0
                    F += dF * (abs(Un) / W - abs(s0))
                    if F < F_MIN:
                        F = F_MIN
            else:
                alpha = math.atan2(Un, Ul) - theta
            cl, cd, cm, dcl, dcd = _lookup_flat(alpha, p, ocl, ocd, ocm, spec)
            hq = 0.5 * rho * chord
            j3 = X * N + k
            aw = alpha
            if aw < -np.pi or aw >= np.pi:
                aw = (aw + np.pi) % (2.0 * np.pi) - np.pi
            work[9 * N + j3] = aw
            work[12 * N + j3] = W
            cls = cl                                  # static polar: the induction's loads (AeroDyn)
            cds = cd
            if ua and write_y and p[ou + U_ON * N + k] > 0.5:    # (the update needs the static loads only)
                wua = _ua_weight(aw, W, p)
                if wua > 0.0:
                    clu, cdu = _ua_output(aw, W, xua, j3, n3, ou, N, k, p, ocl, ocd, ocm, spec)
                    cl = cl + wua * (clu - cl)
                    cd = cd + wua * (cdu - cd)
            fn = hq * W * (cl * Ul + cd * Un)
            fl = hq * W * (cl * Un - cd * Ul)
            if dyn:
                # annulus sums for the induction ODE (drag in the momentum balance as ai_drag)
                if W > 1e-9:
                    dal = Ul / W2
                    dfn = hq * ((Un / W) * (cls * Ul + cds * Un) + W * (dcl * dal * Ul + dcd * dal * Un + cds))
                else:
                    dfn = 0.0
                if ai_drag:
                    work[k] += hq * W * (cls * Ul + cds * Un)
                else:
                    work[k] += hq * W * cls * Ul
                work[N + k] += -dfn * (1.0 + K)
                work[2 * N + k] += F
                du = Vx - xind[k]
                utr = math.sqrt(du * du + uip2)
                work[3 * N + k] += utr
                if utr > 1e-9:
                    work[4 * N + k] += -du / utr
                work[5 * N + k] += Vx
                if W < 1e-6 or abs(Vx) < 1e-3:
                    flag = 5
                elif Un < 0.0:
                    flag = 2
                elif Ul < 0.0:
                    flag = 3
                elif ui < 0.0:
                    flag = 4
                elif ui > 0.4 * Vx and not fixed:
                    flag = 1
            dsk = p[o_ds + k]
            T += fn * cbk * dsk
            Q += fl * rk * dsk
            lev = p[o_sp + k] * dsk
            mop += fn * lev
            mip += fl * lev
            if flag != 0:
                n_abn += 1.0
            if write_y:
                i = oy + X * N + k
                y[i] = fn
                y[n3 + i] = fl
                y[2 * n3 + i] = -hq * chord * W2 * cm
                y[3 * n3 + i] = aw                      # alpha wrapped to [-pi, pi)
                y[4 * n3 + i] = ui / Vx if abs(Vx) > 1e-3 else 0.0
                y[5 * n3 + i] = cl
                y[6 * n3 + i] = cd
                y[7 * n3 + i] = flag
        if write_y:
            y[oy + N_ELEM_OUT * n3 + X] = mop
            y[oy + N_ELEM_OUT * n3 + 3 + X] = mip
    if write_y:
        Ur = abs(Ubar) if abs(Ubar) > 0.1 else 0.1
        Rs = p[P_RSWEPT]
        qA = 0.5 * rho * np.pi * Rs * Rs * Ur * Ur
        y[Y_TORQUE] = Q
        y[Y_THRUST] = T
        y[Y_POWER] = Q * Om
        y[Y_TSR] = Om * R_tip / Ur
        y[Y_CP] = Q * Om / (qA * Ur)
        y[Y_CT] = T / qA
        y[Y_ABNORMAL] = n_abn
    return Ubar


@njit(cache=True, inline="always")
def _annulus_rates(x, work, p, k):
    """(h, J): du_i/dt and its derivative for annulus k (eq. 4.28 with Buhl)."""
    N = int(p[P_N])
    o = HEADER
    s = p[o + A_S * N + k]
    fa = p[o + A_FA * N + k]
    rho = p[P_RHO]
    R = p[P_RTIP]
    inv = 1.0 / (4.0 * np.pi * rho * s)
    S = work[k] * inv
    dS = work[N + k] * inv
    F = work[2 * N + k] / 3.0
    if F < F_MIN:
        F = F_MIN
    Utr = work[3 * N + k] / 3.0
    dUtr = work[4 * N + k] / 3.0
    Vx = work[5 * N + k] / 3.0
    uk = x[k]
    tau = R * fa
    if fixed_induction(s, R, p[P_RHUB], p[P_TIPLOSS] > 0.5, int(p[P_HUBLOSS]), p[P_FIXIND] > 0.5):
        return (Vx - uk) / tau, -1.0 / tau         # held at a = 1 (the loads do not use it)
    Gm = F * uk * Utr
    dG = F * (Utr + uk * dUtr)
    if Vx > 1e-3:
        a = uk / Vx
        if 0.4 < a < 1.0:
            d5 = 5.0 * a - 2.0
            Gm += Vx * Vx * d5 * d5 / 18.0
            dG += 5.0 * Vx * d5 / 9.0
    return (S - Gm) / tau, (dS - dG) / tau


@njit(cache=True, inline="always")
def work_offset(N):
    """Start of the ``bem_work`` output (the rotor evaluation kept for the update)."""
    return Y_SCALARS + N_ELEM_OUT * 3 * N + 6


@njit(cache=True)
def bem_output(t, x, u, y, p):
    """Block output kernel: element loads and rotor totals at the current state; the
    rotor evaluation's annulus sums and element angles/speeds go to the ``bem_work``
    output, which :func:`bem_update` reads (one rotor evaluation per step)."""
    N = int(p[P_N])
    o = work_offset(N)
    _rotor_eval(x, u, p, y, N >= 0, y[o:o + WORK_ROWS * N])   # run-time bool: one specialisation


@njit(cache=True)
def bem_update(t, dt, x, u, p, y):
    """Block update kernel: one exponential-Euler step of the annulus induction ODEs
    (or, without dynamic inflow, the quasi-steady annulus-average induction) and of the
    unsteady-airfoil states, from the rotor evaluation that :func:`bem_output` left in
    ``y`` at the same (t, x, u) (the scheduler's ``update_reads_outputs``)."""
    N = int(p[P_N])
    o = work_offset(N)
    work = y[o:o + WORK_ROWS * N]
    if p[P_UA] > 0.5 and x.shape[0] >= (1 + 3 * N_UA_STATES) * N:
        ua_advance(x, work, p, dt)
    if p[P_DYN] < 0.5:
        for k in range(N):
            x[k] = work[8 * N + k]
        return
    # all rates from the state at t, then the step
    hs = np.empty(N)
    js = np.empty(N)
    for k in range(N):
        h, J = _annulus_rates(x, work, p, k)
        hs[k] = h
        js[k] = J
    for k in range(N):
        z = js[k] * dt
        if abs(z) < 1e-8:
            g = 1.0 + 0.5 * z
        else:
            g = math.expm1(z) / z
        x[k] += dt * hs[k] * g


@njit(cache=True)
def ua_steady_fill(x, u, p):
    """Set the unsteady-airfoil states of ``x`` to their steady values at the inputs ``u``
    and the induction state in ``x`` (the states of a constant operating point)."""
    N = int(p[P_N])
    work = np.empty(WORK_ROWS * N)
    _rotor_eval(x, u, p, work, N < 0, work)
    if p[P_UA] > 0.5 and x.shape[0] >= (1 + 3 * N_UA_STATES) * N:
        ua_advance(x, work, p, -1.0)


@njit(cache=True)
def quasi_steady_induction(x, u, p):
    """Annulus-average equilibrium-BEM induction speeds u_i = a V_x (element-wise
    steady BEM, eq. 4.15, averaged over the blades) at the inputs ``u``."""
    N = int(p[P_N])
    q = p.copy()
    q[P_DYN] = 0.0
    work = np.empty(WORK_ROWS * N)
    _rotor_eval(x, u, q, work, N < 0, work)
    out = np.empty(N)
    for k in range(N):
        out[k] = work[8 * N + k]
    return out


@njit(cache=True)
def bem_equilibrium(x0, u, p, max_iter, tol):
    """Induction state with du_i/dt = 0 for all annuli (the ODE's own equilibrium,
    eq. 4.28 = 4.15 with the skew and transport terms), by damped Newton from x0.

    Returns (x, max |h| relative, iterations)."""
    N = int(p[P_N])
    x = x0.copy()
    work = np.empty(WORK_ROWS * N)
    res = 0.0
    it = 0
    for it in range(max_iter):
        _rotor_eval(x, u, p, work, N < 0, work)
        res = 0.0
        scale = 0.0
        for k in range(N):
            h, J = _annulus_rates(x, work, p, k)
            vx = abs(work[5 * N + k] / 3.0) + 1e-3
            scale = max(scale, vx)
            if J < -1e-9:
                step = -h / J
            else:
                step = 0.1 * h
            lim = 0.2 * vx
            if step > lim:
                step = lim
            elif step < -lim:
                step = -lim
            x[k] += step
            res = max(res, abs(step) / vx)
        if res < tol:
            break
    return x, res, it + 1


# ------------------------------------------------------------- build time
def ring_integral(x: float) -> float:
    """I(x) = int_0^{2 pi} (1 - x cos psi) / (1 + x^2 - 2 x cos psi)^{3/2} dpsi, 0 <= x < 1.

    4 pi R times the axial velocity that a ring vortex of radius R and unit
    circulation induces in its own plane at radius r = x R (Biot-Savart).  In closed
    form: with D = 1 + x^2 - 2 x cos psi the integrand is 1/(2 sqrt D) + (1 - x^2)/(2 D^{3/2}),
    whose integrals are complete elliptic integrals of parameter m = 4 x / (1 + x)^2:
    I = 2 K(m) / (1 + x) + 2 E(m) / (1 - x), K and E by the arithmetic-geometric mean
    (Abramowitz & Stegun 17.6), to round-off also near the tip where quadrature loses
    digits."""
    x = float(x)
    if not 0.0 <= x < 1.0:
        raise ValueError("ring_integral needs 0 <= x < 1")
    m = 4.0 * x / (1.0 + x) ** 2
    a, b = 1.0, (1.0 - x) / (1.0 + x)              # AGM(1, sqrt(1 - m))
    c_sum, w = 0.5 * m, 0.5                        # sum of 2^(n-1) c_n^2, c_0^2 = m
    for _ in range(60):
        if a - b <= 4e-16 * a:
            break
        c = 0.5 * (a - b)
        a, b = 0.5 * (a + b), math.sqrt(a * b)
        w *= 2.0
        c_sum += w * c * c
    k = 0.5 * math.pi / a
    return 2.0 * k / (1.0 + x) + 2.0 * k * (1.0 - c_sum) / (1.0 - x)


def fa_weighting(x) -> np.ndarray:
    """Radius-dependent weighting function f_a(r/R) of the ECN dynamic inflow model (eq. 4.33):
    f_a = 2 pi / I(r/R); f_a(0) = 1, decreasing to 0 at the tip.  I diverges at the tip:
    a node on it (AeroDyn blade files may end at the tip radius; the tip loss makes its
    load zero) takes f_a(0.999), which keeps its time constant R f_a finite."""
    xs = np.atleast_1d(np.asarray(x, dtype=float))
    return np.array([2.0 * np.pi / ring_integral(min(v, 0.999)) for v in xs])

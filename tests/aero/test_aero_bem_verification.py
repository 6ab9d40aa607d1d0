"""Verification of the BEM building blocks against closed forms: Prandtl's factor,
the ECN weighting function f_a, Buhl's correction, the Betz limit, momentum
consistency per annulus and the equilibrium of the induction ODE."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import ellipe, ellipk

from wtsim.dynamics.aero import bem as K
from wtsim.dynamics.aero import bem_induction as KI
from wtsim.dynamics.aero import bem_steady as KS
from wtsim.dynamics.aero.airfoils import Polar, aoa_grid, aoa_locate, polar_lookup, resample_polars
from wtsim.dynamics.aero.bem_block import BEMAero


# --------------------------------------------------------------- Prandtl (4.31)
def test_prandtl_factor_hand_values():
    # tip: B = 3, R = 63 m, s = 50 m, sin(phi) = 0.1 -> f = 3/2 * 13 / 5 = 3.9
    assert KI.prandtl_factor(50.0, 0.1, 63.0, 1.5, 3, True, 0) == pytest.approx(0.987113, abs=1e-6)
    assert KI.prandtl_factor(50.0, 0.1, 63.0, 1.5, 3, True, 0) == pytest.approx(
        2 / math.pi * math.acos(math.exp(-3.9)), rel=1e-14)
    # hub (AeroDyn/CCBlade form): s = 3 m, R_hub = 1.5 m, sin(phi) = 0.5 -> f = 3/2 * 1.5 / 0.75 = 3
    assert KI.prandtl_factor(3.0, 0.5, 63.0, 1.5, 3, True, 1) == pytest.approx(0.968291, abs=1e-6)
    # hub as printed in eq. 4.31 (distance over r): f = 3/2 * 1.5 / 1.5 = 1.5
    assert KI.prandtl_factor(3.0, 0.5, 63.0, 1.5, 3, True, 2) == pytest.approx(0.856745, abs=1e-6)
    # product of both, sign of phi irrelevant, no loss far from the ends
    ft = 2 / math.pi * math.acos(math.exp(-1.5 * (63 - 10) / (10 * 0.05)))
    fh = 2 / math.pi * math.acos(math.exp(-1.5 * (10 - 1.5) / (1.5 * 0.05)))
    assert KI.prandtl_factor(10.0, -0.05, 63.0, 1.5, 3, True, 1) == pytest.approx(ft * fh, rel=1e-14)
    assert KI.prandtl_factor(30.0, 0.3, 63.0, 1.5, 3, False, 0) == 1.0
    # at the very tip F vanishes (floored at F_MIN to keep the induction finite)
    assert KI.prandtl_factor(63.0, 0.1, 63.0, 1.5, 3, True, 1) == KI.F_MIN


def test_prandtl_derivative_matches_finite_difference():
    for s, sp, hub in ((55.0, 0.12, 1), (4.0, 0.6, 1), (4.0, 0.6, 2), (30.0, 0.2, 1)):
        F, dF = KI.prandtl_factor_d(s, sp, 63.0, 1.5, 3, True, hub)
        h = 1e-7
        fd = (KI.prandtl_factor(s, sp + h, 63.0, 1.5, 3, True, hub)
              - KI.prandtl_factor(s, sp - h, 63.0, 1.5, 3, True, hub)) / (2 * h)
        assert F == pytest.approx(KI.prandtl_factor(s, sp, 63.0, 1.5, 3, True, hub), rel=1e-15)
        assert dF == pytest.approx(fd, rel=1e-5, abs=1e-9)


# ---------------------------------------------------------- f_a (eq. 4.33)
def test_weighting_function_against_elliptic_integrals():
    """The in-plane field of a ring vortex has a closed form in complete elliptic
    integrals: I(x) = 2/(1+x) [K(m) + (1+x)/(1-x) E(m)], m = 4x/(1+x)^2."""
    xs = np.array([0.0, 0.05, 0.2, 0.4, 0.6, 0.75, 0.9, 0.97, 0.99])
    m = 4 * xs / (1 + xs) ** 2
    closed = 2 / (1 + xs) * (ellipk(m) + (1 + xs) / (1 - xs) * ellipe(m))
    num = np.array([K.ring_integral(x) for x in xs])
    assert np.allclose(num, closed, rtol=1e-9)
    fa = K.fa_weighting(xs)
    assert fa[0] == pytest.approx(1.0, abs=1e-12)
    assert np.all(np.diff(fa) < 0)
    assert fa == pytest.approx(2 * np.pi / closed, rel=1e-9)
    assert fa[4] == pytest.approx(0.70892, abs=1e-5)         # x = 0.6
    assert K.fa_weighting(0.999)[0] < 0.004                   # -> 0 at the tip
    with pytest.raises(ValueError):
        K.ring_integral(1.0)


# ------------------------------------------------------------- polar grid
def test_polar_grid_lookup_is_exact_for_piecewise_linear_data():
    g = aoa_grid()
    assert g.n == 1081
    assert g.alpha_rad[0] == pytest.approx(-np.pi) and g.alpha_rad[-1] == pytest.approx(np.pi)
    # every grid point is found at its own interval start
    for j in (0, 139, 140, 141, 500, 939, 940, 941, 1079):
        i, f, h = aoa_locate(g.alpha_rad[j] + 1e-12, g.spec)
        assert i == j and f == pytest.approx(0.0, abs=1e-6)
    # a polar whose breakpoints are grid points is reproduced exactly, slopes included
    a_deg = np.array([-180, -30, -10, 0, 10, 15, 30, 180.0])
    cl = np.array([0.0, -0.8, -0.6, 0.3, 1.3, 1.4, 0.9, 0.0])
    cd = np.array([0.02, 0.5, 0.05, 0.01, 0.02, 0.05, 0.4, 0.02])
    t = resample_polars([Polar("x", np.radians(a_deg), cl, cd, np.zeros(8))], g)
    for a in (-25.3, -3.21, 0.0, 7.77, 12.34, 45.0, 179.9, -179.9):
        c, d, m, dc, dd = polar_lookup(np.radians(a), t.cl[0], t.cd[0], t.cm[0], g.spec)
        assert c == pytest.approx(np.interp(a, a_deg, cl), abs=1e-12)
        assert d == pytest.approx(np.interp(a, a_deg, cd), abs=1e-12)
    assert polar_lookup(np.radians(5.0), t.cl[0], t.cd[0], t.cm[0], g.spec)[3] == pytest.approx(
        (1.3 - 0.3) / np.radians(10.0), rel=1e-9)
    # wrapping: alpha and alpha + 2 pi look up the same
    assert polar_lookup(np.radians(7.0) + 2 * np.pi, t.cl[0], t.cd[0], t.cm[0], g.spec)[0] == pytest.approx(
        polar_lookup(np.radians(7.0), t.cl[0], t.cd[0], t.cm[0], g.spec)[0], abs=1e-12)


# ------------------------------------------------------------------- Buhl
def test_buhl_correction_is_continuous_and_reaches_two():
    for F in (0.5, 0.8, 1.0):
        lo = KI.thrust_coefficient_momentum(0.4 - 1e-9, F)
        hi = KI.thrust_coefficient_momentum(0.4 + 1e-9, F)
        assert lo == pytest.approx(hi, abs=1e-8)
        slope_lo = (KI.thrust_coefficient_momentum(0.4, F) - KI.thrust_coefficient_momentum(0.4 - 1e-6, F)) / 1e-6
        slope_hi = (KI.thrust_coefficient_momentum(0.4 + 1e-6, F) - KI.thrust_coefficient_momentum(0.4, F)) / 1e-6
        assert slope_lo == pytest.approx(slope_hi, rel=1e-4)
        assert KI.thrust_coefficient_momentum(1.0 - 1e-12, F) == pytest.approx(2.0, abs=1e-9)
        # the induction from k inverts the relation 4 k F (1 - a)^2 = C_T(a)
        for a in (0.45, 0.6, 0.8, 0.95):
            k = KI.thrust_coefficient_momentum(a, F) / (4 * F * (1 - a) ** 2)
            assert KI.buhl_induction(k, F) == pytest.approx(a, abs=1e-9)


# ------------------------------------------------------------------- Betz
def _betz_rotor(n=40, R=50.0, R_hub=1.0, tsr=8.0, U=10.0, alpha_d=np.radians(5.0)):
    """A rotor designed for a = 1/3 everywhere (no drag, no losses, no wake rotation)."""
    g = aoa_grid()
    a_deg = np.array([-180.0, -15.0, 15.0, 180.0])
    cl = 2 * np.pi * np.radians(np.array([0.0, -15.0, 15.0, 0.0]))
    cl[0] = cl[-1] = 0.0
    tab = resample_polars([Polar("thin", np.radians(a_deg), cl, np.zeros(4), np.zeros(4))], g)
    w = (R - R_hub) / n
    s = R_hub + (np.arange(n) + 0.5) * w
    om = tsr * U / R
    phi = np.arctan((2.0 / 3.0) / (om * s / U))
    c_l = 2 * np.pi * alpha_d
    chord = 4 * np.pi * s * np.sin(phi) ** 2 / (3 * c_l * np.cos(phi))
    twist = phi - alpha_d
    sigma = 3 * chord / (2 * np.pi * s)
    rows = np.repeat(tab.cl, n, axis=0).ravel(), np.repeat(tab.cd, n, axis=0).ravel(), np.repeat(tab.cm, n, axis=0).ravel()
    return dict(s=s, w=w, chord=chord, twist=twist, sigma=sigma, rows=rows, spec=g.spec, om=om, U=U, R=R,
                R_hub=R_hub)


def test_betz_limit_for_an_ideal_rotor():
    b = _betz_rotor()
    out = KS.steady_annuli(b["U"], b["om"], 0.0, b["s"], b["s"], b["chord"], b["twist"], b["sigma"], *b["rows"],
                          b["spec"], 1.225, b["R"], b["R_hub"], 0.0, False, 0, True, True, False, True)
    a = out[1]
    assert np.allclose(a, 1.0 / 3.0, atol=1e-8)
    assert np.all(out[4] == 0)
    P = np.sum(3 * out[6] * b["s"] * b["w"]) * b["om"]
    cp = P / (0.5 * 1.225 * np.pi * b["R"] ** 2 * b["U"] ** 3)
    assert cp == pytest.approx(16 / 27 * (1 - (b["R_hub"] / b["R"]) ** 2), rel=1e-7)


# ------------------------------------------------- momentum = blade element
@pytest.fixture(scope="module")
def elements(nrel5mw):
    return BEMAero.elements_from_turbine(nrel5mw, 14)


@pytest.mark.parametrize("U, tsr, pitch_deg", [(11.4, 7.0, 0.0), (8.0, 12.0, -2.0), (11.4, 3.0, 10.0), (11.4, 9.0, 15.0)])
def test_momentum_equals_blade_element_per_annulus(elements, U, tsr, pitch_deg):
    el = elements
    R = el.tip_radius_m
    om = tsr * U / R
    sigma = 3 * el.chord_m / (2 * np.pi * el.s_m)
    out = KS.steady_annuli(U, om, np.radians(pitch_deg), el.s_m, el.radius_m, el.chord_m, el.twist_rad, sigma,
                          el.cl.ravel(), el.cd.ravel(), el.cm.ravel(), el.table.grid.spec, 1.225, R,
                          el.hub_radius_m, el.precone_rad, True, 1, True, True, True, True)
    phi, a, ap, F, flag, fn, fl, alpha, Vx, Vy = out
    assert np.all(np.isfinite(out))
    assert np.all(flag < 5)
    s = el.s_m
    ct_mom = np.array([KI.thrust_coefficient_momentum(ai, Fi) for ai, Fi in zip(a, F)])
    thrust_mom = 1.225 * np.pi * s * Vx ** 2 * ct_mom          # dT/ds = 1/2 rho Vx^2 2 pi s C_T
    assert np.allclose(3 * fn, thrust_mom, rtol=1e-7, atol=1e-6)
    torque_mom = 1.225 * 4 * np.pi * s * F * Vx * (1 - a) * ap * Vy
    assert np.allclose(3 * fl, torque_mom, rtol=1e-7, atol=1e-6)
    if tsr == 12.0:
        assert np.any(flag == 1)                     # Buhl region exercised
    if pitch_deg == 15.0:
        assert np.any(flag == 4)                     # negative induction exercised


def test_ode_equilibrium_is_the_equilibrium_bem(nrel5mw):
    """Without tilt and yaw the induction ODE's own equilibrium (the initial state)
    is the element-wise equilibrium BEM: same induction, same power and thrust."""
    blk = BEMAero.from_turbine(nrel5mw, tilt_rad=0.0, tangential_iterations=3, unsteady_airfoil=False)
    p = blk.pack_params()
    for U, om, pitch in ((11.4, 1.2671, 0.0), (8.0, 0.94, 0.0), (16.0, 1.2671, np.radians(11.5))):
        u = blk.input_vector(U, om, pitch)
        xq = K.quasi_steady_induction(np.zeros(14), u, p)
        xe = blk.equilibrium_state(u, p)
        assert np.allclose(xe, xq, rtol=5e-4, atol=1e-4 * U)
        oq = blk.evaluate(u, xq, p)
        oe = blk.evaluate(u, xe, p)
        assert oe["aero_power_w"] == pytest.approx(oq["aero_power_w"], rel=2e-4)
        assert oe["aero_thrust_n"] == pytest.approx(oq["aero_thrust_n"], rel=2e-4)
        # and the rates vanish there
        x1 = xe.copy()
        y = np.zeros(blk.n_outputs())
        K.bem_output(0.0, x1, u, y, p)            # the update uses the output's rotor evaluation
        K.bem_update(0.0, 0.01, x1, u, p, y)
        assert np.max(np.abs(x1 - xe)) < 1e-9 * U

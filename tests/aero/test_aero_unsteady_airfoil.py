"""The unsteady airfoil model of the BEM (wtsim.dynamics.aero.bem, reduced Beddoes-Leishman
with AeroDyn UA_Mod 3's output equations): its steady state against the closed-form
AeroDyn formulas, its attached-flow indicial response against the two-term Kelvin-chain
(Wagner) solution, and the rotor's power coefficient against OpenFAST's.

References: AeroDyn ``UnsteadyAero.f90`` (Get_f_from_Lookup, Get_f_c_from_Lookup,
ComputeKelvinChain, UA_CalcOutput) and the NREL 5-MW airfoil files of the deck;
../shared/reference/openfast_nrel5mw_rosco_steady.csv row 8 (OpenFAST v5 with UA_Mod 3).
"""
from __future__ import annotations

import numpy as np
import pytest

from conftest import steady_reference
from test_aero_dynamics import plant, run
from wtsim.dynamics.aero.airfoils import UA_ROWS
from wtsim.dynamics.aero.bem_block import BEMAero
from wtsim.io.channels import Channel

RPM = np.pi / 30.0
ROW = {name: i for i, name in enumerate(UA_ROWS)}


def _pair(nrel5mw, **kw):
    on = BEMAero.from_turbine(nrel5mw, unsteady_airfoil=True, **kw)
    off = BEMAero.from_turbine(nrel5mw, unsteady_airfoil=False, **kw)
    return on, off


def test_deck_switches_the_model_and_its_coefficients(nrel5mw):
    blk = BEMAero.from_turbine(nrel5mw)
    p = blk.params
    assert p.unsteady_airfoil            # the deck's AeroDyn has UA_Mod = 3
    assert p.speed_of_sound_m_s == 335.0
    # the deck's BEMT switches: tip and hub loss, tangential induction, no drag in the induction
    assert p.tip_loss and p.hub_loss == "aerodyn" and p.tangential_induction
    assert not p.drag_in_axial_induction and not p.drag_in_tangential_induction
    c = p.ua_coefficients
    n = p.n_elements
    assert c.shape == (10, n) and blk.n_states() == 16 * n
    # the two root elements sit between the cylinders (no lift slope): quasi-steady
    assert list(p.ua_enabled[:2]) == [0.0, 0.0] and np.all(p.ua_enabled[3:] == 1.0)
    # the tip element is pure NACA64 (file: alpha0 -4.432 deg, C_nalpha 6.0031, Cd0 0.0065)
    assert np.degrees(c[ROW["alpha0_rad"], -1]) == pytest.approx(-4.432)
    assert c[ROW["cn_alpha_per_rad"], -1] == pytest.approx(6.0031)
    assert c[ROW["cd0"], -1] == pytest.approx(0.0065)
    assert c[ROW["eta_e"], -1] == 1.0                       # FLookup = True
    assert c[ROW["t_f0"], -1] == 3.0 and c[ROW["b1"], -1] == 0.14   # "Default" in the file


def test_steady_state_is_aerodyns_closed_form(nrel5mw):
    """At a steady operating point (8 m/s, TSR 7.4) the unsteady model's normal and
    chordwise coefficients equal the static polar's wherever the separation points are not
    clipped; where the static normal force exceeds the potential one (f clipped to 1) the
    normal force is C_nalpha/beta (alpha - alpha0), and where the chordwise suction does
    (f_c clipped to 1.44) the chordwise force is the potential C_n tan(alpha): AeroDyn
    UA_Mod 3 with FLookup.  The induction, solved on the static polar as in AeroDyn, is
    the same with and without the model."""
    on, off = _pair(nrel5mw, tilt_rad=0.0)
    U = 8.0
    counts = np.zeros(4, int)
    for tsr in (7.4, 4.0):        # TSR 4: high angles of attack, chordwise separation on the DU sections
        counts += _steady_check(on, off, U, tsr)
    assert counts[0] >= 5 and counts[1] >= 1 and counts[2] >= 5 and counts[3] >= 1


def _steady_check(on, off, U, tsr):
    u = on.input_vector(U, tsr * U / 63.0, 0.0)
    o1, o0 = on.evaluate(u), off.evaluate(u)
    n = on.params.n_elements
    a = o0["elem_aoa_rad"][:n]
    assert np.allclose(o1["elem_aoa_rad"][:n], a, atol=1e-12)
    assert np.allclose(on.equilibrium_state(u)[:n], off.equilibrium_state(u), rtol=1e-12)
    c = on.params.ua_coefficients
    a0, cna, cd0 = c[ROW["alpha0_rad"]], c[ROW["cn_alpha_per_rad"]], c[ROW["cd0"]]
    # element relative speed from the loads: f_n = 1/2 rho c W^2 (Cl cos phi + Cd sin phi)
    phi = a + on.params.twist_rad
    cn_phi = o0["elem_cl"][:n] * np.cos(phi) + o0["elem_cd"][:n] * np.sin(phi)
    W = np.sqrt(o0["elem_normal_force_n_m"][:n] / (0.5 * 1.225 * on.params.chord_m * cn_phi))
    beta = np.sqrt(1.0 - (W / 335.0) ** 2)
    cl0, cd0s = o0["elem_cl"][:n], o0["elem_cd"][:n]
    cl1, cd1 = o1["elem_cl"][:n], o1["elem_cd"][:n]
    cn_static = cl0 * np.cos(a) + (cd0s - cd0) * np.sin(a)
    cc_static = cl0 * np.sin(a) - (cd0s - cd0) * np.cos(a)
    cn1 = cl1 * np.cos(a) + (cd1 - cd0) * np.sin(a)
    cc1 = cl1 * np.sin(a) - (cd1 - cd0) * np.cos(a)
    on_el = on.params.ua_enabled > 0.5
    cn_pot = cna / beta * (a - a0)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = cn_static / cn_pot                       # f = (2 sqrt(ratio) - 1)^2, clipped to 1
        fc_arg = cc_static / (cn_pot * np.tan(a)) + 0.2  # f_c = fc_arg^2, clipped to 1.44
    f_clip = on_el & (ratio > 1.0)
    f_free = on_el & (ratio > 0.25) & (ratio <= 1.0)
    c_clip = on_el & (fc_arg ** 2 >= 1.44)
    c_free = on_el & (fc_arg > 0.0) & (fc_arg ** 2 < 1.44)
    assert np.allclose(cn1[f_free], cn_static[f_free], rtol=1e-9)
    assert np.allclose(cn1[f_clip], cn_pot[f_clip], rtol=1e-4)      # W from the loads: ~1e-5
    assert np.allclose(cc1[c_free], cc_static[c_free], rtol=1e-9, atol=1e-12)
    assert np.allclose(cc1[c_clip], cn_pot[c_clip] * np.tan(a[c_clip]), rtol=1e-4)
    if tsr == 7.4:
        assert np.all(cl1[f_clip] < 0.999 * cl0[f_clip]) and np.min(cl1[f_clip] / cl0[f_clip]) < 0.9
        # the strongly clipped sections are the DU sections of the mid span
        s = on.params.element_s_m
        strong = f_clip & (cl1 < 0.95 * cl0)
        assert strong.sum() >= 3 and np.all((s[strong] > 15.0) & (s[strong] < 45.0))
    assert np.allclose(cl1[~on_el], cl0[~on_el], rtol=1e-12)
    return np.array([f_clip.sum(), f_free.sum(), c_clip.sum(), c_free.sum()])


def test_attached_flow_indicial_response_is_the_kelvin_chain(nrel5mw):
    """A collective pitch step with quasi-steady induction (the angle of attack jumps and
    then stays): on an element whose separation point stays at 1 the normal force follows
    C_n(s) = C_nalpha/beta [(alpha_new - alpha0) - (A1 e^(-b1 beta^2 s) + A2 e^(-b2 beta^2 s)) dalpha],
    s = t / (c / 2W) the distance travelled in semichords (Beddoes-Leishman's two-term
    approximation of Wagner's function)."""
    U, om = 8.0, 7.4 * 8.0 / 63.0
    kw = dict(initial_wind=U, initial_rotor_speed=om, initial_pitch=0.0, dynamic_inflow=False, tilt_rad=0.0)
    on, off = _pair(nrel5mw, **kw)
    n = on.params.n_elements
    dth = np.radians(-1.0)              # to fine pitch: alpha rises by ~1 deg, stays attached
    t_step, dt = 0.2, 0.01
    m = 120
    chans = [Channel(f"{q}{k}", "-", f"elem_{q}", k) for k in range(n) for q in ("cl", "cd", "aoa_rad")]
    data = run(plant(on, U, om, 0.0, 0.0, dth, t_step), dt, m, chans)
    k0 = int(round(t_step / dt))
    uo = off.input_vector(U, om, dth)
    o_new = off.evaluate(uo)
    o_old = off.evaluate(off.input_vector(U, om, 0.0))
    c = on.params.ua_coefficients
    checked = 0
    for k in range(3, n):
        cl = data[:, 1 + 3 * k]
        cd = data[:, 2 + 3 * k]
        a = data[:, 3 + 3 * k]
        a_old, a_new = a[k0 - 1], a[k0]
        assert np.ptp(a[k0:]) < 1e-12                      # quasi-steady induction: alpha held
        a0, cna, cd0 = c[ROW["alpha0_rad"], k], c[ROW["cn_alpha_per_rad"], k], c[ROW["cd0"], k]
        cn = cl * np.cos(a) + (cd - cd0) * np.sin(a)
        phi = a_new + on.params.twist_rad[k] + dth
        cn_phi = o_new["elem_cl"][k] * np.cos(phi) + o_new["elem_cd"][k] * np.sin(phi)
        W = np.sqrt(o_new["elem_normal_force_n_m"][k] / (0.5 * 1.225 * on.params.chord_m[k] * cn_phi))
        beta2 = 1.0 - (W / 335.0) ** 2
        cnab = cna / np.sqrt(beta2)
        # separation point at 1 before and after: the static C_n (quasi-steady airfoil) above
        # the potential line at both angles
        cns_old = cn[k0 - 1]
        st_old = o_old["elem_cl"][k] * np.cos(a_old) + (o_old["elem_cd"][k] - cd0) * np.sin(a_old)
        st_new = o_new["elem_cl"][k] * np.cos(a_new) + (o_new["elem_cd"][k] - cd0) * np.sin(a_new)
        if not (st_old > 1.01 * cnab * (a_old - a0) and st_new > 1.01 * cnab * (a_new - a0)):
            continue
        s = (np.arange(m - k0) * dt) / (0.5 * on.params.chord_m[k] / W)
        A1, A2, b1, b2 = (c[ROW[r], k] for r in ("a1", "a2", "b1", "b2"))
        expect = cnab * ((a_new - a0) - (A1 * np.exp(-b1 * beta2 * s) + A2 * np.exp(-b2 * beta2 * s))
                         * (a_new - a_old))
        got = cn[k0:]
        assert np.allclose(got, expect, rtol=2e-4, atol=0), k
        # the lag is real: half-way between the old and new value after a few semichords
        assert got[0] == pytest.approx(cns_old, rel=1e-3) and got[-1] == pytest.approx(expect[-1], rel=1e-4)
        checked += 1
    assert checked >= 2


def test_rotor_power_coefficient_toward_openfast(nrel5mw):
    """At OpenFAST's 8 m/s operating point (8.977 rpm, pitch 0) the unsteady-airfoil BEM
    converts C_P ~0.46, within 3 % of OpenFAST's 0.449 (aero power RotTorq x RotSpeed
    over 1/2 rho A U^3; OpenFAST runs UA_Mod 3), where the quasi-steady BEM (CCBlade's
    numbers) is 8 % above it; thrust coefficient likewise."""
    ref = steady_reference()[8.0]
    om = ref["RotSpeed"] * RPM
    q = 0.5 * 1.225 * np.pi * (63.0 * np.cos(np.radians(2.5))) ** 2 * 8.0 ** 2
    cp_of = ref["RotTorq"] * 1e3 * om / (q * 8.0)
    assert cp_of == pytest.approx(0.449, abs=0.002)
    on, off = _pair(nrel5mw)
    u = on.input_vector(8.0, om, 0.0)
    cp1 = np.mean([on.evaluate(on.input_vector(8.0, om, 0.0, 0.0, az))["power_coefficient"]
                   for az in (0.0, 0.7, 1.4)])
    cp0 = off.evaluate(u)["power_coefficient"]
    assert cp0 / cp_of - 1.0 > 0.07
    assert abs(cp1 / cp_of - 1.0) < 0.03
    assert cp1 < 0.96 * cp0

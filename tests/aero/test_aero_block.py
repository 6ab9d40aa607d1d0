"""The BEM block's contract: signals, parameters, the per-blade variant, output
consistency (totals = sums of element loads), sign conventions, robustness over
the operating range, the quasi-steady mode, blade discretisation and the
benchmark helper."""
from __future__ import annotations

import numpy as np
import pydantic
import pytest

from wtsim.dynamics.aero import bem as K
from wtsim.dynamics.aero import bem_layout as L
from wtsim.dynamics.aero.bem_block import BEMAero, BEMAeroParams, BEMAeroPerBlade, bench_aero_update
from wtsim.dynamics.aero.blade import blade_stations_from_deck, element_layout

RPM = np.pi / 30.0


@pytest.fixture(scope="module")
def aero(nrel5mw):
    # the quasi-steady airfoil: these checks are of the BEM itself (CCBlade-like numbers)
    return BEMAero.from_turbine(nrel5mw, unsteady_airfoil=False)


def test_signals_and_sizes(aero):
    N = aero.params.n_elements
    assert N == 14
    names = [s.name for s in aero.outputs]
    for n in ("aero_torque_n_m", "aero_thrust_n", "aero_power_w", "tip_speed_ratio", "power_coefficient",
              "thrust_coefficient"):
        assert n in names
    sizes = {s.name: s.size for s in aero.outputs}
    for n in ("elem_normal_force_n_m", "elem_lead_force_n_m", "elem_pitch_moment_n", "elem_aoa_rad",
              "elem_axial_induction", "elem_cl", "elem_cd", "bem_state_flags"):
        assert sizes[n] == 3 * N
    assert sizes["blade_root_moop_n_m"] == 3 and sizes["blade_root_moip_n_m"] == 3
    assert aero.n_outputs() == sum(s.size for s in aero.outputs)
    assert aero.n_states() == N == sum(s.size for s in aero.states)
    assert aero.feedthrough == {s.name for s in aero.inputs}
    assert [s.name for s in aero.inputs] == ["hub_wind_speed_m_s", "rotor_speed_rad_s", "rotor_azimuth_rad",
                                             "blade_pitch_rad", "yaw_error_rad"]
    assert aero.initial_state().shape == (N,)
    assert aero.pack_params().dtype == np.float64


def test_params_are_validated(aero):
    p = aero.params
    with pytest.raises(pydantic.ValidationError):
        BEMAeroParams(**{**p.model_dump(), "chord_m": p.chord_m[:-1]})
    with pytest.raises(pydantic.ValidationError):
        BEMAeroParams(**{**p.model_dump(), "element_s_m": p.element_s_m + 10.0})   # beyond the tip
    with pytest.raises(pydantic.ValidationError):
        BEMAeroParams(**{**p.model_dump(), "polar_cl": p.polar_cl[:, :-1]})
    with pytest.raises(pydantic.ValidationError):
        BEMAeroParams(**{**p.model_dump(), "unknown_key": 1.0})
    with pytest.raises(pydantic.ValidationError):
        BEMAeroParams(**{**p.model_dump(), "oblique_model": "pitt-peters"})
    with pytest.raises(pydantic.ValidationError):
        p.air_density_kg_m3 = 1.0
    with pytest.raises(ValueError):
        p.chord_m[0] = 1.0                       # arrays are read-only


def test_totals_are_sums_of_element_loads(aero):
    p = aero.params
    N = p.n_elements
    om = 12.1 * RPM
    u = aero.input_vector(11.4, om, np.radians([1.0, 2.0, 3.0]), np.radians(10.0), 0.7)
    o = aero.evaluate(u)
    fn = o["elem_normal_force_n_m"].reshape(3, N)
    fl = o["elem_lead_force_n_m"].reshape(3, N)
    ds = p.element_width_m
    r = p.element_s_m * np.cos(p.precone_rad)
    lever = p.element_s_m - p.hub_radius_m
    assert o["aero_thrust_n"] == pytest.approx(np.sum(fn * ds) * np.cos(p.precone_rad), rel=1e-12)
    assert o["aero_torque_n_m"] == pytest.approx(np.sum(fl * ds * r), rel=1e-12)
    assert o["aero_power_w"] == pytest.approx(o["aero_torque_n_m"] * om, rel=1e-12)
    assert o["blade_root_moop_n_m"] == pytest.approx(np.sum(fn * ds * lever, axis=1), rel=1e-12)
    assert o["blade_root_moip_n_m"] == pytest.approx(np.sum(fl * ds * lever, axis=1), rel=1e-12)
    Rs = p.tip_radius_m * np.cos(p.precone_rad)
    q = 0.5 * p.air_density_kg_m3 * np.pi * Rs ** 2 * 11.4 ** 2
    assert o["power_coefficient"] == pytest.approx(o["aero_power_w"] / (q * 11.4), rel=1e-12)
    assert o["thrust_coefficient"] == pytest.approx(o["aero_thrust_n"] / q, rel=1e-12)
    assert o["tip_speed_ratio"] == pytest.approx(om * p.tip_radius_m / 11.4, rel=1e-12)
    # individual pitch: more pitch, less load on that blade
    assert o["blade_root_moop_n_m"][0] > o["blade_root_moop_n_m"][1] > o["blade_root_moop_n_m"][2]


def test_signs_and_magnitudes_at_rated(aero):
    o = aero.evaluate(aero.input_vector(11.4, 12.1 * RPM, 0.0))
    N = aero.params.n_elements
    fn = o["elem_normal_force_n_m"][:N]
    fl = o["elem_lead_force_n_m"][:N]
    assert np.all(fn > 0)                            # downwind on every element
    assert np.all(fl[2:] > 0)                        # driving lead force on the airfoil part
    assert o["elem_pitch_moment_n"][N // 2] > 0      # cambered sections: nose-down moment
    assert o["aero_power_w"] == pytest.approx(5.43e6, rel=0.01)
    assert o["aero_thrust_n"] == pytest.approx(7.45e5, rel=0.01)
    assert o["power_coefficient"] == pytest.approx(0.481, abs=0.005)
    assert o["bem_state_flags"][N - 1] == 1           # the tip annulus is in the Buhl region
    a = o["elem_axial_induction"][:N]
    assert 0.2 < a[N // 2] < 0.4
    assert np.all(o["bem_state_flags"][:N][2:-1] == 0)
    aoa = np.degrees(o["elem_aoa_rad"][:N])
    assert np.all((aoa[3:] > 2) & (aoa[3:] < 12))


def test_per_blade_wind_variant(nrel5mw, aero):
    pb = BEMAeroPerBlade.from_turbine(nrel5mw, unsteady_airfoil=False)
    assert [s.name for s in pb.inputs][0] == "blade_wind_speed_m_s"
    assert pb.inputs[0].size == 3
    x = aero.initial_state()
    assert np.allclose(pb.initial_state(), x, rtol=1e-12)
    o1 = aero.evaluate(aero.input_vector(11.4, 1.2671, 0.0, 0.1, 0.4), x)
    # per-blade winds are axial components (the wind block projects on the rotor axis):
    # 11.4 m/s at 0.1 rad yaw error and the 5 deg tilt arrive as 11.4 cos(0.1) cos(5 deg)
    ax = 11.4 * np.cos(0.1) * np.cos(np.radians(5.0))
    o2 = pb.evaluate(pb.input_vector([ax, ax, ax], 1.2671, 0.0, 0.1, 0.4), x)
    for k in o1:
        assert np.allclose(o1[k], o2[k], rtol=1e-13, atol=1e-9), k
    o3 = pb.evaluate(pb.input_vector([ax + 1.0, ax, ax], 1.2671, 0.0, 0.1, 0.4), x)
    assert o3["blade_root_moop_n_m"][0] > 1.05 * o2["blade_root_moop_n_m"][0]
    # the other blades change only through the rotor-mean wind in the skew angle (tilt)
    assert o3["blade_root_moop_n_m"][1] == pytest.approx(o2["blade_root_moop_n_m"][1], rel=1e-3)
    with pytest.raises(ValueError):
        aero.input_vector([11.0, 12.0, 13.0], 1.0, 0.0)


@pytest.fixture(scope="module")
def aero_nodes(nrel5mw):
    """The BEM on the deck's AeroDyn nodes: fixed-induction elements on the hub and tip radius."""
    return BEMAero.from_turbine(nrel5mw, unsteady_airfoil=False, layout="aerodyn_nodes")


@pytest.mark.parametrize("layout", ["aero", "aero_nodes"])
@pytest.mark.parametrize("yaw_deg", [0.0, 25.0])
def test_robust_over_operating_range(request, layout, yaw_deg):
    """TSR 2-14 x pitch -5..30 deg: equilibrium found, outputs finite, states
    reported; a start far from equilibrium stays finite."""
    aero = request.getfixturevalue(layout)
    p = aero.pack_params()
    U = 10.0
    flags_seen = set()
    for tsr in (2.0, 4.0, 7.0, 10.0, 14.0):
        for pitch_deg in (-5.0, 0.0, 10.0, 20.0, 30.0):
            om = tsr * U / 63.0
            u = aero.input_vector(U, om, np.radians(pitch_deg), np.radians(yaw_deg), 1.0)
            x = aero.equilibrium_state(u, p)
            assert np.all(np.isfinite(x))
            o = aero.evaluate(u, x, p)
            for v in o.values():
                assert np.all(np.isfinite(v))
            flags_seen |= set(np.unique(o["bem_state_flags"]).astype(int))
            assert o["bem_abnormal_elements"] == np.count_nonzero(o["bem_state_flags"])
            x2 = np.zeros_like(x)
            y = np.zeros(aero.n_outputs())
            for _ in range(50):
                K.bem_output(0.0, x2, u, y, p)
                K.bem_update(0.0, 0.01, x2, u, p, y)
            assert np.all(np.isfinite(x2)) and np.all(np.isfinite(y))
    assert flags_seen <= {0, 1, 2, 3, 4, 5}
    assert {0, 1, 4} <= flags_seen


@pytest.mark.parametrize("layout", ["aero", "aero_nodes"])
def test_degenerate_inputs_do_not_fail(request, layout):
    aero = request.getfixturevalue(layout)
    p = aero.pack_params()
    y = np.zeros(aero.n_outputs())
    for U, om in ((0.0, 0.0), (0.0, 1.2), (10.0, 0.0), (-5.0, 1.0), (60.0, 2.0)):
        u = aero.input_vector(U, om, 0.0, 0.0, 0.0)
        x = aero.equilibrium_state(u, p)
        K.bem_output(0.0, x, u, y, p)
        K.bem_update(0.0, 0.01, x, u, p, y)
        assert np.all(np.isfinite(y)) and np.all(np.isfinite(x))
    # parked rotor in wind: no rotation, no torque sign surprise, drag on the blades
    u = aero.input_vector(20.0, 0.0, np.radians(90.0))
    o = aero.evaluate(u)
    assert abs(o["aero_power_w"]) < 1.0
    assert o["aero_thrust_n"] > 0


def test_quasi_steady_mode(nrel5mw):
    blk = BEMAero.from_turbine(nrel5mw, dynamic_inflow=False, tilt_rad=0.0, unsteady_airfoil=False)
    p = blk.pack_params()
    u0 = blk.input_vector(11.4, 1.2671, 0.0)
    u1 = blk.input_vector(11.4, 1.2671, np.radians(2.0))
    x = blk.initial_state()
    y = np.zeros(blk.n_outputs())
    K.bem_output(0.0, x, u1, y, p)
    T_first = y[L.Y_THRUST]
    K.bem_update(0.0, 0.01, x, u1, p, y)
    K.bem_output(0.01, x, u1, y, p)
    # no lag: the new equilibrium at once, and the state is its induction
    assert y[L.Y_THRUST] == pytest.approx(T_first, rel=1e-12)
    assert np.allclose(x, K.quasi_steady_induction(np.zeros(14), u1, p))
    dyn = BEMAero.from_turbine(nrel5mw, tilt_rad=0.0, unsteady_airfoil=False)
    assert T_first == pytest.approx(dyn.evaluate(u1)["aero_thrust_n"], rel=1e-3)
    assert blk.evaluate(u0)["aero_thrust_n"] > T_first


def test_structural_element_layout(nrel5mw):
    st = blade_stations_from_deck(nrel5mw.deck)
    span, width = element_layout(61.5, 14, "structural")
    S = 61.5 / 13
    assert width.sum() == pytest.approx(61.5)
    assert span[0] == pytest.approx(S / 4) and width[0] == pytest.approx(S / 2)
    assert np.allclose(span[1:-1], S * np.arange(1, 13))
    assert span[-1] == pytest.approx(61.5 - S / 4)
    u_span, u_w = element_layout(61.5, 10, "uniform")
    assert np.allclose(np.diff(u_span), 6.15) and u_w.sum() == pytest.approx(61.5)
    n_span, n_w = element_layout(61.5, 0, "aerodyn_nodes", st.span_m)
    assert np.array_equal(n_span, st.span_m)              # every AeroDyn node, root and tip too
    assert n_w.sum() == pytest.approx(61.5, abs=1e-3)     # trapezoidal over the nodes
    assert n_w[0] == pytest.approx(0.5 * st.span_m[1]) and n_w[-1] == pytest.approx(0.5 * (61.5 - st.span_m[-2]), abs=1e-3)
    with pytest.raises(ValueError):
        element_layout(61.5, 2, "structural")
    # chord, twist and polars interpolated between the stations, blended between airfoils
    el = BEMAero.elements_from_turbine(nrel5mw, 14)
    assert np.all((el.chord_m >= 1.4) & (el.chord_m <= 4.66))
    assert el.radius_m == pytest.approx(el.s_m * np.cos(nrel5mw.deck.precone_rad))
    i = 1                                       # span 4.73 m: between the stations at 4.1 (Cylinder1) and 6.83 (Cylinder2)
    w = (el.span_m[i] - 4.1) / (6.8333 - 4.1)
    cyl1, cyl2 = el.table.cd[0], el.table.cd[1]
    assert el.cd[i] == pytest.approx((1 - w) * cyl1 + w * cyl2)


def test_benchmark_helper_runs(nrel5mw):
    us = bench_aero_update(n=400, turbine=nrel5mw)
    assert np.isfinite(us) and us > 0


def _slice(block, name):
    pos = 0
    for s in block.inputs:
        if s.name == name:
            return slice(pos, pos + s.size)
        pos += s.size
    raise KeyError(name)


def test_flexible_blade_inputs(nrel5mw):
    """:class:`BEMAeroElasticHub` (the BEM on the flexible structure): at rest, straight and at
    the pitch it is the rigid BEM; a setting angle is the pitch of the rigid BEM; an elastic
    cone g tilts the element's normal flow to U cos(beta + g) and its thrust component by
    cos(beta + g) -- without tilt exactly the rigid BEM in the wind U cos(beta + g) / cos beta,
    with the thrust scaled by cos(beta + g) / cos beta; a structural speed v_n downwind is
    the rigid BEM in the wind U - v_n / cos beta."""
    from wtsim.dynamics.aero.bem_block import BEMAeroElasticHub

    kw = dict(tilt_rad=0.0, unsteady_airfoil=False)
    rigid = BEMAero.from_turbine(nrel5mw, **kw)
    flex = BEMAeroElasticHub.from_turbine(nrel5mw, **kw)
    beta = nrel5mw.deck.precone_rad
    om, pitch, U = 12.1 * RPM, np.radians(4.0), 13.0

    def both(uf, U_rigid, pitch_rigid):
        a = rigid.evaluate(rigid.input_vector(U_rigid, om, pitch_rigid))
        b = flex.evaluate(uf)
        return a, b

    names = ("elem_normal_force_n_m", "elem_lead_force_n_m", "aero_torque_n_m", "aero_thrust_n")
    a, b = both(flex.input_vector(U, om, pitch), U, pitch)
    for nm in names:
        assert b[nm] == pytest.approx(a[nm], rel=1e-9, abs=1e-6), nm
    # a setting angle 2 deg above the (unused) pitch input
    uf = flex.input_vector(U, om, pitch)
    uf[_slice(flex, "elem_setting_angle_rad")] += np.radians(2.0)
    a, b = both(uf, U, pitch + np.radians(2.0))
    for nm in names:
        assert b[nm] == pytest.approx(a[nm], rel=1e-9, abs=1e-6), nm
    # a uniform elastic cone of 0.1 rad downwind
    g = 0.1
    uf = flex.input_vector(U, om, pitch)
    uf[_slice(flex, "elem_cone_angle_rad")] = g
    a, b = both(uf, U * np.cos(beta + g) / np.cos(beta), pitch)
    for nm in names[:3]:
        assert b[nm] == pytest.approx(a[nm], rel=1e-7, abs=1e-6), nm
    assert b["aero_thrust_n"] == pytest.approx(a["aero_thrust_n"] * np.cos(beta + g) / np.cos(beta), rel=1e-7)
    assert b["aero_torque_n_m"] < rigid.evaluate(rigid.input_vector(U, om, pitch))["aero_torque_n_m"]
    # a uniform structural speed of 0.5 m/s downwind
    uf = flex.input_vector(U, om, pitch)
    uf[_slice(flex, "elem_normal_speed_m_s")] = 0.5
    a, b = both(uf, U - 0.5 / np.cos(beta), pitch)
    for nm in names[:3]:
        assert b[nm] == pytest.approx(a[nm], rel=1e-9, abs=1e-6), nm


@pytest.mark.parametrize("dynamic_inflow", [True, False])
def test_tip_and_hub_nodes_take_aerodyn_fixed_inductions(nrel5mw, dynamic_inflow):
    """On the deck's AeroDyn nodes the last node (61.4999 m span, on the tip radius) and the
    root node (on the hub radius) have a vanishing Prandtl factor: AeroDyn fixes a = 1, a' = 0
    there (BEMT.f90 FixedInductions), so phi = 0 and alpha = -(twist + pitch), and the loads
    are the polar's in the flow Omega r alone.  Checked at 20 m/s, 17.05 deg (OpenFAST's
    pitch there) against the NACA64_A17 table of the airfoil file itself; the root cylinder
    (C_l = 0) gets no normal force.  Without fixed inductions (CCBlade's solve) the tip node
    carries next to no load: the -5.9 kN/m are what took 0.2 m off OpenFAST's OoPDefl1."""
    kw = dict(layout="aerodyn_nodes", unsteady_airfoil=False, tilt_rad=0.0, dynamic_inflow=dynamic_inflow)
    blk = BEMAero.from_turbine(nrel5mw, **kw)
    om, pitch = 12.1 * RPM, np.radians(17.05)
    u = blk.input_vector(20.0, om, pitch)
    p = blk.params
    n = p.n_elements
    out = {k: v[:n] for k, v in blk.evaluate(u).items() if np.ndim(v) == 1 and np.size(v) >= 3 * n}  # blade 1
    assert p.element_s_m[-1] == pytest.approx(63.0, abs=1e-3) and p.element_s_m[0] == pytest.approx(1.5)
    tab = nrel5mw.deck.raw["AeroDyn"]["af_data"][7][0]          # NACA64_A17, the tip's airfoil
    alpha = -(p.twist_rad[-1] + pitch)
    assert np.degrees(alpha) == pytest.approx(-17.156, abs=1e-3)
    assert out["elem_aoa_rad"][-1] == pytest.approx(alpha, abs=1e-9)
    assert out["elem_axial_induction"][-1] == pytest.approx(1.0, abs=1e-9)
    cl = np.interp(np.degrees(alpha), tab["Alpha"], tab["Cl"])
    cd = np.interp(np.degrees(alpha), tab["Alpha"], tab["Cd"])
    vy = om * p.element_s_m[-1] * np.cos(p.precone_rad)
    q = 0.5 * p.air_density_kg_m3 * vy ** 2 * p.chord_m[-1]
    assert out["elem_normal_force_n_m"][-1] == pytest.approx(q * cl, rel=2e-3)
    assert out["elem_lead_force_n_m"][-1] == pytest.approx(-q * cd, rel=2e-3)
    assert q * cl == pytest.approx(-5.92e3, rel=0.01)
    assert out["elem_axial_induction"][0] == pytest.approx(1.0, abs=1e-9)
    assert out["elem_normal_force_n_m"][0] == pytest.approx(0.0, abs=1e-6)
    assert np.all(out["elem_axial_induction"][1:-1] < 0.15)     # the others solve the BEM
    ccb = {k: v[:n] for k, v in BEMAero.from_turbine(nrel5mw, **kw, fixed_inductions=False).evaluate(u).items()
           if np.ndim(v) == 1 and np.size(v) >= 3 * n}
    assert abs(ccb["elem_normal_force_n_m"][-1]) < 0.05 * abs(q * cl)
    assert np.allclose(ccb["elem_normal_force_n_m"][1:-1], out["elem_normal_force_n_m"][1:-1], rtol=1e-9)

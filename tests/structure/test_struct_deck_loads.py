"""Two aerodynamic loads on the structure that follow the deck's AeroDyn input.

1. A curved (prebent) blade: AeroDyn orients each
node's BEM by the node's own frame, which the blade's out-of-plane curvature ``BlCrvAng``
tilts (BEM_Mod 1: the frame without sweep, pitch and twist), so a node's cone is precone +
BlCrvAng + elastic slope.  The NREL 2.8-MW blade of the rosco package is prebent 2.5 m
upwind at the tip (BlCrvAng to -8.3 deg); the NREL 5-MW blade is straight.

Without the curvature the 2.8-MW's flexible OoPDefl1 lay 0.07-0.17 m above OpenFAST's at every
wind speed, +15 % at 18 m/s and 0.15 m instead of -0.32 m at 22 m/s, while the structural
model agreed with ElastoDyn's assumed-mode statics under the same loads to a few cm
(:mod:`test_struct_elastodyn_statics`, here on the 2.8-MW): the gap was in the loads.

2. The tower's own drag only where the deck's AeroDyn computes it (``TwrAero``): the 2.8-MW deck
has it off, and its drag (1.7 MN m of tower-base moment at 22 m/s) had made the flexible
TwrBsMyt 1.5-9.5 % too high between 12 and 22 m/s.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from wtsim.dynamics.aero.bem_block import BEMAero, BEMAeroElastic, curve_angle_from_deck
from wtsim.dynamics.aero.tower_drag import tower_aero_on, tower_drag_from_turbine
from wtsim.dynamics.structure.assembly import aero_load_matrix
from wtsim.model.process import _rosco_root
from wtsim.model.turbine import load_turbine

sys.path.insert(0, str(Path(__file__).parent))
from test_struct_elastodyn_statics import elastodyn_static_tip  # noqa: E402

FST = _rosco_root() / "Examples" / "Test_Cases" / "NREL_2p8_127" / "NREL-2p8-127.fst"


@pytest.fixture(scope="module")
def nrel2p8():
    return load_turbine(FST)


def _elastic(turbine, curved: bool):
    kw = {} if curved else {"curve_angle_rad": None}
    return BEMAeroElastic.from_turbine(turbine, n_elements=14, dynamic_inflow=False, oblique_model="none",
                                       tilt_rad=0.0, layout=turbine.process.aero.layout, **kw)


def _loads(blk, wind, rpm, pitch_deg, cone=None):
    n = blk.params.n_elements
    u = blk.input_vector(wind, rpm * np.pi / 30, np.radians(pitch_deg))
    if cone is not None:                       # the elastic cone inputs (last 3N before any yaw input)
        i0 = len(u) - (1 if blk.params.nacelle_yaw_input else 0) - 3 * n
        u[i0:i0 + 3 * n] = np.tile(cone, 3)
    o = blk.evaluate(u)
    return o["elem_normal_force_n_m"][:n], o["elem_lead_force_n_m"][:n], o


def test_straight_blade_has_no_curvature(nrel5mw):
    """The NREL 5-MW's AeroDyn blade: BlCrvAng all 0 (its small BlCrvAC is the aerodynamic
    centre's offset, not a curvature), so its BEM is unchanged."""
    blk = BEMAero.from_turbine(nrel5mw, n_elements=14, layout="aerodyn_nodes")
    assert blk.params.curve_angle_rad is None
    assert curve_angle_from_deck(nrel5mw.deck, blk.params.element_s_m) is None


def test_curvature_on_the_flexible_blades_only(nrel2p8):
    """The flexible blades' BEM and the structural model's working-point loads take the
    curvature; the rigid blade's BEM, which stands for the blade in operation (bent straight by
    its loads), does not."""
    n = 14
    layout = nrel2p8.process.aero.layout
    assert BEMAero.from_turbine(nrel2p8, n_elements=n, layout=layout).params.curve_angle_rad is None
    on = BEMAero.from_turbine(nrel2p8, n_elements=n, layout=layout, curvature=True).params.curve_angle_rad
    assert on is not None and np.degrees(on[-1]) == pytest.approx(-8.2818, abs=1e-3)
    assert _elastic(nrel2p8, True).params.curve_angle_rad is not None


def test_curvature_is_a_constant_cone(nrel2p8):
    """The curved blade's BEM equals the straight blade's with the elastic cone inputs set to
    BlCrvAng (the kernel adds both to the precone the same way), and the deck's angles reach
    the elements (-8.28 deg on the tip node)."""
    curved, straight = _elastic(nrel2p8, True), _elastic(nrel2p8, False)
    crv = np.asarray(curved.params.curve_angle_rad)
    assert np.degrees(crv[-1]) == pytest.approx(-8.2818, abs=1e-3)
    assert np.degrees(crv.min()) == pytest.approx(-8.2818, abs=1e-3)
    fn_c, fl_c, oc = _loads(curved, 18.0, 12.1, 19.16)
    fn_s, fl_s, os_ = _loads(straight, 18.0, 12.1, 19.16, cone=crv)
    np.testing.assert_allclose(fn_c, fn_s, rtol=1e-6, atol=1e-3)
    np.testing.assert_allclose(fl_c, fl_s, rtol=1e-6, atol=1e-3)
    assert oc["aero_thrust_n"] == pytest.approx(os_["aero_thrust_n"], rel=1e-9)


@pytest.mark.parametrize("wind, rpm, pitch_deg, d_min, d_max", [(9.0, 11.06, 0.0, -0.08, -0.02),
                                                                 (22.0, 12.1, 23.79, -0.12, -0.06)])
def test_curvature_lowers_the_tip_deflection(nrel2p8, wind, rpm, pitch_deg, d_min, d_max):
    """At OpenFAST's operating points the upwind-curved tip sees less normal flow: ElastoDyn's
    assumed-mode statics under the BEM loads of the straight blade drop by 0.045 m at 9 m/s
    and 0.087 m at 22 m/s (pitch 23.8 deg, where the outer blade's negative loads set the
    deflection's sign) with the curvature, and the rotor torque by 1.6 % / 3.4 %."""
    curved, straight = _elastic(nrel2p8, True), _elastic(nrel2p8, False)
    n = 14
    lmap = aero_load_matrix(nrel2p8, n, nrel2p8.process.aero.layout)
    st = BEMAero.elements_from_turbine(nrel2p8, n, "structural")
    tips, torque = [], []
    for blk in (straight, curved):
        fn, fl, o = _loads(blk, wind, rpm, pitch_deg)
        tips.append(elastodyn_static_tip(nrel2p8, lmap @ fn, lmap @ fl, st.span_m, st.width_m,
                                         rpm * np.pi / 30, np.radians(pitch_deg))[0])
        torque.append(o["aero_torque_n_m"])
    assert d_min < tips[1] - tips[0] < d_max, tips
    assert -0.05 < torque[1] / torque[0] - 1.0 < -0.01, torque


def test_tower_drag_follows_twraero(nrel2p8, nrel5mw):
    """TwrAero False (2.8-MW): every element's C_d D integral is 0, so the block loads nothing;
    TwrAero True (5-MW): the AeroDyn table's drag, 1/2 rho U^2 int C_d D dz = 100.3 kN at 20 m/s
    (int C_d D dz = 409.4 m^2 over the tower above its first joint: C_d 1, D 6 -> 3.87 m)."""
    assert tower_aero_on(nrel2p8.deck) is False and tower_aero_on(nrel5mw.deck) is True
    off = tower_drag_from_turbine(nrel2p8)
    assert len(off.params.elem_cd_d_length_m2) == len(off.params.elem_height_m) > 5
    assert max(off.params.elem_cd_d_length_m2) == 0.0
    on = tower_drag_from_turbine(nrel5mw)
    k = np.asarray(on.params.elem_cd_d_length_m2)
    drag = 0.5 * nrel5mw.deck.air_density_kg_m3 * 20.0 ** 2 * k.sum()
    assert drag == pytest.approx(100.3e3, rel=0.01)

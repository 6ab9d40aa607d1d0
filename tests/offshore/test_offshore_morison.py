"""Morison loads (report 4.3, eqs. 4.36-4.37): a regular Airy wave on the rigid OC3 pile,
total base shear and overturning moment from wtsim's element loads against the analytic
Morison integral; the structural-motion terms; the per-step cost."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from wtsim.dynamics.hydro.morison import MorisonLoads, bench_hydro_update
from wtsim.external.waves import parse_sea
from wtsim.external.waves.block import WaveKinematics
from wtsim.external.waves.dispersion import wavenumber
from wtsim.external.waves.kinematics import mccamy_fuchs
from wtsim.model.offshore import hydro_blocks, hydro_layout

RHO, CD, CM, D, DEPTH = 1025.0, 1.0, 2.0, 6.0, 20.0


@pytest.fixture(scope="module")
def monopile():
    from wtsim.model.turbine import load_turbine
    return load_turbine("nrel5mw_monopile")


@pytest.fixture(scope="module")
def layout(monopile):
    return hydro_layout(monopile)


def _analytic(sea, t, mf=1.0 + 0j, cd=CD):
    """Base shear and mudline moment of the Morison integral over -d <= z <= 0 (fore-aft)."""
    H, T = sea.hs_m, sea.tp_s
    om = 2 * math.pi / T
    k = wavenumber(om, DEPTH)
    b, V, bc = sea.direction_rad, sea.current_speed_m_s, sea.current_direction_rad
    A = math.pi * D * D / 4

    def q(z, tt):
        r = math.cosh(k * (z + DEPTH)) / math.sinh(k * DEPTH)
        u = om * H / 2 * r * math.cos(om * tt)
        a = (mf * 1j * om * om * H / 2 * r * np.exp(1j * om * tt)).real
        ux, uy = u * math.cos(b) + V * math.cos(bc), u * math.sin(b) + V * math.sin(bc)
        mag = math.hypot(ux, uy)
        return RHO * CM * A * a * math.cos(b) + 0.5 * RHO * cd * D * mag * ux

    F = np.array([quad(q, -DEPTH, 0, args=(tt,), epsabs=1e-3)[0] for tt in t])
    M = np.array([quad(lambda z, tt: (z + DEPTH) * q(z, tt), -DEPTH, 0, args=(tt,), epsabs=1e-3)[0] for tt in t])
    return F, M


@pytest.mark.parametrize("spec", ["regular:6,10", "regular:8,12,0,current=1.2", "regular:3,7,25"])
def test_offshore_regular_wave_base_shear_and_moment_vs_analytic(layout, spec):
    sub, el = layout
    sea = parse_sea(spec)
    waves = WaveKinematics.from_sea(sea, el.z_m, DEPTH, D, 60.0, 0.05, mccamy_fuchs=False)
    hydro = MorisonLoads.from_elements(el, CD, CM, RHO, coupled=False)
    t = np.linspace(0.0, sea.tp_s, 61)
    out = hydro.evaluate(waves.evaluate(t))
    F, M = _analytic(sea, t)
    fs, mm = out["hydro_shear_fa_n"], out["hydro_mudline_my_n_m"]
    assert np.abs(fs - F).max() < 0.02 * np.abs(F).max()          # measured: 0.06 %, 0.03 %, 0.16 %
    assert np.abs(mm - M).max() < 0.02 * np.abs(M).max()          # measured: 0.14 %, 0.09 %, 0.35 %
    assert fs.max() == pytest.approx(F.max(), rel=0.02)
    assert mm.max() == pytest.approx(M.max(), rel=0.02)
    # the tower element forces add up to the shear less the foundation segment's load (it loads
    # the ground directly); the dry elements carry none
    rest = fs - out["tower_elem_force_fa_n"].sum(axis=1)
    j = list(el.tower_index).index(-1)
    only = MorisonLoads.from_elements(el, CD, CM, RHO, coupled=False).params.model_copy(update=dict(
        tower_index=(-1,), height_m=(el.height_m[j],), length_m=(el.length_m[j],), diameter_m=(el.diameter_m[j],)))
    w = waves.evaluate(t)
    f_found = MorisonLoads("f", only).evaluate({k: v[:, j:j + 1] for k, v in w.items() if v.ndim == 2})
    assert np.allclose(rest, f_found["hydro_shear_fa_n"], rtol=1e-9, atol=1e-6)
    assert not np.any(out["tower_elem_force_fa_n"][:, sub.n_submerged_elements - 1:])


def test_offshore_oblique_wave_splits_into_fa_and_ss(layout):
    sub, el = layout
    sea = parse_sea("regular:5,10,40")
    waves = WaveKinematics.from_sea(sea, el.z_m, DEPTH, D, 60.0, 0.05, mccamy_fuchs=False)
    hydro = MorisonLoads.from_elements(el, CD, CM, RHO, coupled=False)
    out = hydro.evaluate(waves.evaluate(np.linspace(0, 10, 41)))
    assert np.allclose(out["hydro_shear_ss_n"], out["hydro_shear_fa_n"] * math.tan(math.radians(40)), rtol=1e-9)
    # mudline moments r x F: My = +h Fx, Mx = -h Fy
    assert np.allclose(out["hydro_mudline_mx_n_m"], -out["hydro_mudline_my_n_m"] * math.tan(math.radians(40)))


def test_offshore_mccamy_fuchs_scales_the_inertia_load(layout):
    sub, el = layout
    sea = parse_sea("regular:2,5")                     # ka = 0.5: visible diffraction
    om = 2 * math.pi / 5
    s = mccamy_fuchs(3.0 * wavenumber(om, DEPTH))
    waves = WaveKinematics.from_sea(sea, el.z_m, DEPTH, D, 60.0, 0.05, mccamy_fuchs=True)
    hydro = MorisonLoads.from_elements(el, 0.0, CM, RHO, coupled=False)     # inertia only
    t = np.linspace(0, 5, 101)
    F0, _ = _analytic(sea, t, mf=s, cd=0.0)
    fs = hydro.evaluate(waves.evaluate(t))["hydro_shear_fa_n"]
    assert np.abs(fs - F0).max() < 0.02 * np.abs(F0).max()
    F1, _ = _analytic(sea, t, cd=0.0)                 # without the scaling: phase and amplitude differ
    assert np.abs(fs - F1).max() > 0.05 * np.abs(F1).max()


def test_offshore_structural_motion_terms(layout):
    """Drag of the relative velocity; the tower-acceleration (added mass) term only when the
    added mass is not in the structural model."""
    sub, el = layout
    n, nt = el.n, el.n_tower_elements
    still = {k: np.zeros((1, n)) for k in ("water_speed_fa_m_s", "water_speed_ss_m_s", "water_acc_fa_m_s2",
                                           "water_acc_ss_m_s2")}
    j = 4
    i = list(el.tower_index).index(j)
    mov = {"tower_elem_speed_fa_m_s": np.zeros((1, nt)), "tower_elem_acc_fa_m_s2": np.zeros((1, nt))}
    mov["tower_elem_speed_fa_m_s"][0, j] = 0.5
    mov["tower_elem_acc_fa_m_s2"][0, j] = 0.2
    L, A = el.length_m[i], math.pi * D * D / 4
    a = MorisonLoads.from_elements(el, CD, CM, RHO, added_mass_in_structure=True).evaluate(still, mov)
    b = MorisonLoads.from_elements(el, CD, CM, RHO, added_mass_in_structure=False).evaluate(still, mov)
    drag = -0.5 * RHO * CD * D * L * 0.5 * 0.5
    assert a["tower_elem_force_fa_n"][0, j] == pytest.approx(drag, rel=1e-12)
    assert b["tower_elem_force_fa_n"][0, j] == pytest.approx(drag - RHO * (CM - 1) * A * L * 0.2, rel=1e-12)
    assert np.count_nonzero(a["tower_elem_force_fa_n"]) == 1


def test_offshore_hydro_blocks_of_the_monopile(monopile):
    waves, hydro = hydro_blocks(monopile, "6,10,30", 0.01, 120.0)
    assert {s.name for s in waves.outputs} >= {s.name for s in hydro.inputs if s.name.startswith("water_")}
    assert hydro.params.n_tower_elements == 27 and hydro.n_elements == 10
    names = [s.name for s in hydro.outputs]
    assert names[:2] == ["tower_elem_force_fa_n", "tower_elem_force_ss_n"]


def test_offshore_hydro_blocks_need_a_substructure(nrel5mw):
    from wtsim.errors import ConfigError
    with pytest.raises(ConfigError, match="no substructure"):
        hydro_blocks(nrel5mw, "6,10", 0.01, 60.0)


def test_offshore_bench_hydro_update(monopile):
    us = bench_hydro_update(*hydro_blocks(monopile, "6,10", 0.01, 600.0), n=20000)
    assert 0.0 < us < 50.0          # measured: 0.27 us per step (waves + Morison); target: a few us

"""Coleman (multi-blade) transform: round trip, the 3-term series of eq. 4.21, and the
time invariance of the fixed-frame matrices of an isotropic rotor (eqs. 4.16-4.20)."""
from __future__ import annotations

import numpy as np
import pytest

from wtsim.dynamics.structure.assembly import assemble, component_damping, equilibrium, mean_aero_loads
from wtsim.dynamics.structure.from_deck import structure_from_turbine
from wtsim.dynamics.structure.mbc import (blade_triples, demod_series, demodulate, mbc_matrices, remodulate,
                                          to_fixed_frame)


def test_struct_coleman_round_trip():
    rng = np.random.default_rng(1)
    n = 11
    triples = [(0, 4, 8), (1, 5, 9), (2, 6, 10)]          # per-blade quantities; 3 and 7 fixed frame
    for psi in (0.0, 0.4, 2.5, 5.9):
        T1, T2, T3, Ti = mbc_matrices(n, triples, psi)
        assert np.allclose(Ti @ T1, np.eye(n), atol=1e-13)
        assert np.allclose(T1 @ Ti, np.eye(n), atol=1e-13)
        h = 1e-6                                          # T2, T3 are the azimuth derivatives
        Tp, _, _, _ = mbc_matrices(n, triples, psi + h)
        Tm, _, _, _ = mbc_matrices(n, triples, psi - h)
        assert np.allclose((Tp - Tm) / (2 * h), T2, atol=1e-8)
        h2 = 1e-4
        Tp2, _, _, _ = mbc_matrices(n, triples, psi + h2)
        Tm2, _, _, _ = mbc_matrices(n, triples, psi - h2)
        assert np.allclose((Tp2 - 2 * T1 + Tm2) / h2 ** 2, T3, atol=1e-6)
        # the numba kernels of eq. 4.21 agree with the matrices
        v = rng.standard_normal(n)
        e = np.empty(n)
        demodulate(v, np.array(triples), psi, e)
        assert np.allclose(e, Ti @ v, atol=1e-13)
        back = np.empty(n)
        remodulate(e, np.array(triples), psi, back)
        assert np.allclose(back, v, atol=1e-13)
        # 3-term series T^-1(psi) = T_d + cos(psi) T_c + sin(psi) T_s
        Td, Tc, Ts = demod_series(n, triples)
        assert np.allclose(Td + np.cos(psi) * Tc + np.sin(psi) * Ts, Ti, atol=1e-13)
    # a blade-symmetric vector is purely collective; a 1P pattern purely cyclic
    v = np.zeros(n)
    psi = 0.7
    for b, i in enumerate((0, 4, 8)):
        v[i] = 2.0 + 0.5 * np.cos(psi + b * 2 * np.pi / 3) - 0.25 * np.sin(psi + b * 2 * np.pi / 3)
    e = np.empty(n)
    demodulate(v, np.array(triples), psi, e)
    assert e[[0, 4, 8]] == pytest.approx([2.0, 0.5, -0.25])


@pytest.fixture(scope="module")
def rated(nrel5mw):
    sd = structure_from_turbine(nrel5mw, generator="free")
    loads = mean_aero_loads(nrel5mw, 11.4, 1.2671, 0.0, sd.blade.n_elements)
    return sd, loads, component_damping(sd)


def test_struct_fixed_frame_matrices_are_azimuth_invariant(rated):
    """The periodic coefficients of the model at 12.1 rpm (rotating blades on the flexible tower,
    gyroscopic terms, centrifugal and aerodynamic stiffness) vanish in multi-blade coordinates:
    the fixed-frame matrices evaluated at three azimuths are identical."""
    sd, loads, damp = rated
    models = [to_fixed_frame(assemble(sd, 1.2671, 0.0, psi, loads=loads, damping=damp))
              for psi in (0.0, 0.73, 2.2)]
    ref = models[0]
    # the physical (rotating-frame) matrices do depend on the azimuth
    p0 = assemble(sd, 1.2671, 0.0, 0.0, loads=loads, damping=damp)
    p1 = assemble(sd, 1.2671, 0.0, 0.73, loads=loads, damping=damp)
    tw = [i for i, g in enumerate(p0.dof_group) if g.startswith("tower")]
    bl = np.flatnonzero(p0.dof_blade == 0)
    assert np.abs(p0.M[np.ix_(tw, bl)] - p1.M[np.ix_(tw, bl)]).max() > 1e-2 * np.abs(p0.M[np.ix_(tw, bl)]).max()
    for other in models[1:]:
        for name in ("M", "C", "K", "B", "Cq", "Cv", "Ca", "D", "Qbar"):
            a, b = getattr(ref, name), getattr(other, name)
            scale = np.abs(a).max()
            assert np.abs(a - b).max() <= 1e-8 * scale, name
    # and so is the equilibrium
    q = [equilibrium(m) for m in models]
    assert np.allclose(q[0], q[1], rtol=1e-8, atol=1e-10)
    assert np.allclose(q[0], q[2], rtol=1e-8, atol=1e-10)


def test_struct_gravity_is_a_constant_fixed_frame_load(rated):
    """The 1P blade weight appears as a constant sine-component load in multi-blade coordinates;
    its static response is the 1P edgewise root moment of amplitude m_b g r_cg (per blade)."""
    sd, loads, damp = rated
    pm = assemble(sd, 1.2671, 0.0, 0.3, damping=damp)       # no aerodynamic load
    nr = to_fixed_frame(pm)
    eta = nr.Cq @ equilibrium(nr)
    rows = [i for i, n in enumerate(nr.output_names) if n == "blade_root_mxc"]
    mbc = nr.output_mbc[rows]
    amp_sin = eta[rows][mbc == 2][0]
    bl = sd.blade
    static = bl.elem_mass_kg @ bl.elem_cg_span_m * sd.geometry.gravity_m_s2 * np.cos(sd.geometry.shaft_tilt_rad)
    # the blade at 90 deg azimuth is horizontal, moving downwards: its weight drives it (positive RootMxc)
    assert amp_sin == pytest.approx(static, rel=0.03)
    assert abs(eta[rows][mbc == 0][0]) < 0.01 * static
    triples = blade_triples(pm.output_blade, pm.output_slot, pm.output_names)
    assert len(triples) == 4 * sd.blade.n_elements + 4            # element outputs + tip and root

"""Zero-order-hold discretisation (eq. 4.22) against scipy's matrix exponential, and the state
space of the fixed-frame model."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad_vec
from scipy.linalg import expm

from wtsim.dynamics.structure.assembly import assemble
from wtsim.dynamics.structure.from_deck import structure_from_turbine
from wtsim.dynamics.structure.mbc import to_fixed_frame
from wtsim.dynamics.structure.reduction import discretise_zoh, reduce_model, reduction_basis, state_space


@pytest.fixture(scope="module")
def reduced(nrel5mw):
    sd = structure_from_turbine(nrel5mw, generator="free")
    pm = assemble(sd, 1.2671, 0.0, 0.0)
    parked = assemble(sd, 0.0, 0.0, 0.0)
    basis = reduction_basis(pm, parked, 6, 6)
    return state_space(to_fixed_frame(reduce_model(pm, basis)))


def test_struct_zoh_against_expm(reduced):
    ss = reduced
    dt = 0.01
    F, G = discretise_zoh(ss.A, ss.B, dt)
    assert np.allclose(F, expm(ss.A * dt), rtol=0, atol=1e-12 * np.abs(F).max())
    # Gamma = int_0^dt exp(A tau) dtau B by adaptive quadrature
    integ, _ = quad_vec(lambda tau: expm(ss.A * tau), 0.0, dt, epsabs=1e-14, epsrel=1e-12)
    assert np.allclose(G, integ @ ss.B, rtol=1e-8, atol=1e-10 * np.abs(G).max())
    # one step of the discrete model equals the exact solution for a held input
    rng = np.random.default_rng(3)
    x0 = rng.standard_normal(ss.n_states) * 1e-3
    e = rng.standard_normal(ss.B.shape[1])
    Z = np.zeros((ss.n_states + 1, ss.n_states + 1))
    Z[:-1, :-1] = ss.A
    Z[:-1, -1] = ss.B @ e
    exact = (expm(Z * dt) @ np.concatenate([x0, [1.0]]))[:-1]
    assert np.allclose(F @ x0 + G @ e, exact, rtol=1e-9, atol=1e-12)


def test_struct_state_space_structure(reduced):
    ss = reduced
    # free generator: no position state for it; one zero eigenvalue (rigid rotor speed)
    lam = np.linalg.eigvals(ss.A)
    assert np.sum(np.abs(lam) < 1e-6) == 1
    assert np.all(lam.real < 1e-8)                            # stable otherwise
    F, _ = discretise_zoh(ss.A, ss.B, 0.01)
    mu = np.abs(np.linalg.eigvals(F))
    assert mu.max() == pytest.approx(1.0, abs=1e-9)
    assert ss.n_states == 53                                   # 27 DOFs, generator position removed

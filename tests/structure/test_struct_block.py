"""The scheduled linear structure block: equilibrium, rigid-rotor dynamics, 1P gravity,
working-point blending continuity (eqs. 4.24-4.27) and the block contract in a diagram."""
from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from wtsim.dynamics.structure.structure_block import (LinearStructure, bench_structure_update, structure_output,
                                                      structure_update)
from wtsim.dynamics.structure.working_points import build_working_points, reinitialise, schedule_coordinate
from wtsim.model.derive import default_working_points
from wtsim.sim.block import Block, Params
from wtsim.sim.runner import Simulation
from wtsim.sim.scheduler import Diagram

DT = 0.01


@pytest.fixture(scope="module")
def wps(nrel5mw):
    """A small working-point set: standstill at 90 and 0 deg, three partial-load speeds, two
    full-load pitch angles (the default set has 18 points; test_struct_working_points builds it)."""
    pts = default_working_points(nrel5mw)
    su = [p for p in pts if p.regime == "startup"]
    pa = [p for p in pts if p.regime == "partial"]
    fu = [p for p in pts if p.regime == "full"]
    pts = [su[0], su[-1], pa[0], pa[2], pa[-1], fu[1], fu[3]]
    return build_working_points(nrel5mw, pts)


def _run(blk, u_of_step, n, record=()):
    p = blk.pack_params()
    x = blk.initial_state()
    y = np.zeros(blk.n_outputs())
    off = blk.output_offsets()
    out = {k: [] for k in record}
    pairs = []
    for k in range(n):
        u = u_of_step(k, y, off)
        structure_output(k * DT, x, u, y, p)
        for name in record:
            a, size = off[name]
            out[name].append(y[a:a + size].copy())
        pairs.append(x[1])
        structure_update(k * DT, DT, x, u, p)
    return {k: np.array(v) for k, v in out.items()}, np.array(pairs), x


def test_struct_block_holds_equilibrium(nrel5mw, wps):
    i = 3                                           # partial load, mid speed
    om = wps.points[i].omega_rad_s
    blk = LinearStructure.from_turbine(nrel5mw, working_points=wps, initial_rotor_speed=om, initial_azimuth=0.3)
    u = blk.equilibrium_inputs(i)
    rec, pairs, x = _run(blk, lambda k, y, off: u, 1000,
                         ("rotor_speed_rad_s", "gen_speed_rad_s", "lss_torque_n_m", "tower_top_disp_fa_m",
                          "blade_root_mxc_n_m", "blade_root_myc_n_m", "rotor_azimuth_rad", "shaft_power_w"))
    assert np.ptp(rec["rotor_speed_rad_s"]) < 1e-9
    assert rec["rotor_speed_rad_s"][0, 0] == pytest.approx(om, rel=1e-9)
    assert rec["gen_speed_rad_s"][-1, 0] == pytest.approx(om * wps.meta["gearbox_ratio"], rel=1e-9)
    lss = wps.etabar[i][wps.output_index("lss_torque")[0]]
    assert np.allclose(rec["lss_torque_n_m"][:, 0], lss, rtol=1e-9)
    assert rec["shaft_power_w"][-1, 0] == pytest.approx(lss * om, rel=1e-9)
    ttd = wps.etabar[i][wps.output_index("tower_top_disp_fa")[0]]
    assert np.allclose(rec["tower_top_disp_fa_m"][:, 0], ttd, rtol=1e-6)
    # azimuth integrates the rotor speed
    psi = np.unwrap(rec["rotor_azimuth_rad"][:, 0])
    assert psi[-1] - psi[0] == pytest.approx(om * DT * 999, rel=1e-9)
    # the blade weight gives the 1P edgewise root moment, amplitude m_b g r_cg, blades 120 deg apart
    from wtsim.dynamics.structure.from_deck import structure_from_turbine

    s = structure_from_turbine(nrel5mw)
    static = s.blade.elem_mass_kg @ s.blade.elem_cg_span_m * 9.80665
    mxc = rec["blade_root_mxc_n_m"]
    for b in range(3):
        assert 0.5 * np.ptp(mxc[:, b]) == pytest.approx(static, rel=0.05)
    k1 = np.argmax(mxc[:, 0])
    # blade 1 carries its largest driving weight moment at 90 deg azimuth (horizontal, descending)
    assert np.degrees(rec["rotor_azimuth_rad"][k1, 0]) == pytest.approx(90.0, abs=8.0)
    k2 = np.argmax(mxc[:, 1])
    assert np.degrees(rec["rotor_azimuth_rad"][k2, 0]) % 360 == pytest.approx(330.0, abs=8.0)


def test_struct_block_rigid_rotor_acceleration(nrel5mw, wps):
    """A generator torque step accelerates the free rotor as J_rotor + N^2 J_gen (ElastoDyn's rotor
    inertia from the deck), the drive-train oscillation riding on top."""
    i = 4
    om = wps.points[i].omega_rad_s
    blk = LinearStructure.from_turbine(nrel5mw, working_points=wps, initial_rotor_speed=om)
    u0 = blk.equilibrium_inputs(i)
    n_el = wps.meta["n_blade_elements"]
    dT = 2000.0
    u = u0.copy()
    u[9 * n_el + 1] += dT
    rec, _, _ = _run(blk, lambda k, y, off: u, 1000, ("rotor_speed_rad_s",))
    t = np.arange(1000) * DT
    slope = np.polyfit(t[200:], rec["rotor_speed_rad_s"][200:, 0], 1)[0]
    N = wps.meta["gearbox_ratio"]
    J = nrel5mw.deck.rotor_inertia_kg_m2 + N * N * nrel5mw.deck.gen_inertia_kg_m2
    assert slope == pytest.approx(-N * dT / J, rel=0.02)


def _sweep(nrel5mw, wps, selection, case):
    om0 = wps.points[2].omega_rad_s if case == "partial" else wps.points[-3].omega_rad_s
    blk = LinearStructure.from_turbine(nrel5mw, working_points=wps, initial_rotor_speed=om0 + 0.01,
                                       selection=selection)
    U = [blk.equilibrium_inputs(i) for i in range(wps.n_points)]
    n_el = wps.meta["n_blade_elements"]
    n = 12000
    state = {"xi": None}
    pitch_end = np.radians(16.0)

    def u_of(k, y, off):
        xi = y[off["sds_working_point"][0]] if k else blk.initial_state()[1] + blk.initial_state()[2]
        i = int(min(np.floor(xi), wps.n_points - 2))
        f = xi - i
        u = (1 - f) * U[i] + f * U[i + 1]          # quasi-steady loads along the chain
        if case == "partial":
            u[9 * n_el + 1] -= 2500.0                # slow acceleration through the partial-load range
        else:
            u[9 * n_el + 3:9 * n_el + 6] = pitch_end * k / n   # slow pitch ramp at rated speed
        state["xi"] = xi
        return u

    names = ("lss_torque_n_m", "tower_top_disp_fa_m", "tower_base_my_n_m", "blade_root_myc_n_m",
             "blade_tip_oop_m", "elem_normal_speed_m_s", "rotor_speed_rad_s", "tower_top_acc_fa_m_s2")
    rec, pairs, _ = _run(blk, u_of, n, names)
    return rec, pairs


@pytest.mark.parametrize("case", ["partial", "full"])
@pytest.mark.parametrize("selection", ["continuous", "report"])
def test_struct_block_blending_is_continuous(nrel5mw, wps, selection, case):
    """A slow sweep of the scheduling variable (rotor speed in partial load, pitch in full load)
    across the working points: at every model switch the output step stays below 3 x the normal
    one-step change (95th percentile over the sweep)."""
    rec, pairs = _sweep(nrel5mw, wps, selection, case)
    switches = np.flatnonzero(np.diff(pairs) != 0) + 1
    assert len(switches) >= (2 if case == "partial" else 1), "the sweep must cross working points"
    for name, y in rec.items():
        d = np.abs(np.diff(y[:, 0]))
        normal = np.percentile(d, 95)
        at = max(max(d[s - 1], d[s]) for s in switches)
        assert at <= 3.0 * normal + 1e-12, f"{name}: step {at:.3e} at a switch, normal {normal:.3e}"


def test_struct_reinitialisation_eq_4_24():
    n = 4
    dev_dn = np.arange(5 * n, dtype=float).reshape(5, n) + 100.0
    dev_up = -np.arange(5 * n, dtype=float).reshape(5, n) - 100.0
    q_dn = np.full(n, 1.0)
    q_up = np.full(n, 2.0)
    reinitialise(1, 2, q_dn, q_up, dev_dn, dev_up)          # moving up: (1, 2) -> (2, 3)
    assert np.allclose(q_dn, 2.0)                            # the old upper model keeps its state
    assert np.allclose(q_up, 2.0 - dev_up[2])                # the new one: q^W2 - q^W2_(3,2)
    q_dn[:] = 1.0
    q_up[:] = 2.0
    reinitialise(2, 1, q_dn, q_up, dev_dn, dev_up)          # moving down: (2, 3) -> (1, 2)
    assert np.allclose(q_up, 1.0)
    assert np.allclose(q_dn, 1.0 - dev_dn[2])


def test_struct_deviations_are_consistent(wps):
    """q^W_i_(i+1,i) and q^W_(i+1)_(i,i+1) describe the same two equilibria from both sides: their
    rotor-speed outputs are the speed difference, and they are nearly opposite."""
    r = wps.output_index("rotor_speed")[0]
    for i in range(wps.n_points - 1):
        d_up = wps.C[i][r] @ wps.dev_up[i]
        assert d_up == pytest.approx(wps.points[i + 1].omega_rad_s - wps.points[i].omega_rad_s, abs=1e-7)
        d_dn = wps.C[i + 1][r] @ wps.dev_dn[i + 1]
        assert d_dn == pytest.approx(-d_up, abs=1e-7)


def test_struct_schedule_coordinate(wps):
    om, th = wps.omega, wps.pitch
    for i in range(wps.n_points):
        for mode in (0, 1):
            assert schedule_coordinate(om[i], th[i], om, th, wps.n_startup, wps.n_partial, mode) == pytest.approx(i)
    # continuous: midway between partial-load points by speed, between full-load points by pitch
    i = wps.n_startup
    mid = 0.5 * (om[i] + om[i + 1])
    assert schedule_coordinate(mid, 0.0, om, th, wps.n_startup, wps.n_partial, 0) == pytest.approx(i + 0.5)
    j = wps.n_points - 2
    mid = 0.5 * (th[j] + th[j + 1])
    assert schedule_coordinate(om[-1], mid, om, th, wps.n_startup, wps.n_partial, 0) == pytest.approx(j + 0.5)


class _SourceP(Params):
    values: tuple


@njit(cache=True)
def _src_out(t, x, u, y, p):
    for i in range(y.shape[0]):
        y[i] = p[i]


def test_struct_block_in_a_diagram(nrel5mw, wps):
    i = 3
    blk = LinearStructure.from_turbine(nrel5mw, working_points=wps, initial_rotor_speed=wps.points[i].omega_rad_s)
    u = blk.equilibrium_inputs(i)

    class Source(Block):
        outputs = blk.inputs
        Params = _SourceP
        output_kernel = _src_out

        def pack_params(self):
            return np.asarray(self.params.values, float)

    d = Diagram([Source("loads", _SourceP(values=tuple(u))), blk], DT)
    Simulation(d).advance(300)
    om = d.sig[d.signal_slice("rotor_speed_rad_s")][0]
    assert om == pytest.approx(wps.points[i].omega_rad_s, rel=1e-9)
    assert d.sig[d.signal_slice("blade_root_myc_n_m")].shape == (3,)
    assert d.sig[d.signal_slice("elem_normal_speed_m_s")].shape == (3 * wps.meta["n_blade_elements"],)


def test_struct_bench_runs(wps):
    us = bench_structure_update(n=2000, wps=wps)
    assert 0.0 < us < 1e4          # the figure goes to `wtsim bench`; no timing assertion here

"""Static deflections of the lumped component models against Euler-Bernoulli cantilever formulas
(beam bending equivalence of report section 4.1.1, eq. 4.1 and the EI/S, 12 EI/S^3 springs)."""
from __future__ import annotations

import copy

import numpy as np
import pytest

from wtsim.dynamics.structure.assembly import assemble
from wtsim.dynamics.structure.components import (StructureData, build_blade, build_tower, effective_stiffness,
                                                 element_springs)
from wtsim.dynamics.structure.from_deck import structure_from_turbine


def _with(sd: StructureData, blade=None, tower=None) -> StructureData:
    return StructureData(blade or sd.blade, tower or sd.tower, sd.drivetrain, sd.nacelle, sd.geometry,
                         sd.source, dict(sd.options))


def _blade_static(sd, q_per_span):
    """Tip out-of-plane deflection of blade 1 under a uniform normal load, blade clamped at the root."""
    pm = assemble(sd, 0.0, 0.0, 0.0, loads=None)
    ids = np.flatnonzero(pm.dof_blade == 0)
    K = pm.K[np.ix_(ids, ids)]
    cols = [i for i, (n, b) in enumerate(zip(pm.input_names, pm.input_blade)) if n == "elem_normal" and b == 0]
    f = pm.B[np.ix_(ids, cols)] @ np.full(len(cols), q_per_span)
    q = np.linalg.solve(K, f)
    row = [i for i, (n, b) in enumerate(zip(pm.output_names, pm.output_blade)) if n == "blade_tip_oop" and b == 0][0]
    root = [i for i, (n, b) in enumerate(zip(pm.output_names, pm.output_blade)) if n == "blade_root_myc" and b == 0][0]
    return pm.Cq[row, ids] @ q, pm.Cq[root, ids] @ q


def test_struct_uniform_cantilever_under_uniform_load(nrel5mw):
    raw = nrel5mw.deck.raw
    bl = copy.deepcopy(raw["ElastoDynBlade"])
    EI, L = 5.0e9, raw["ElastoDyn"]["TipRad"] - raw["ElastoDyn"]["HubRad"]
    for key in ("FlpStff", "EdgStff"):
        bl[key] = [EI] * len(bl["BlFract"])
    bl["StrcTwst"] = [0.0] * len(bl["BlFract"])
    sd0 = structure_from_turbine(nrel5mw)
    sd = _with(sd0, blade=build_blade(raw["ElastoDyn"], bl, raw["BeamDynBlade"], None, 14))
    q = 1000.0                                                     # N/m
    tip, root_moment = _blade_static(sd, q)
    # the flange element (root to S/2) is rigid and its load goes straight to the root, so the
    # elastic beam spans the whole blade: tip deflection q L^4 / (8 EI), root moment q L^2 / 2
    assert tip == pytest.approx(q * L ** 4 / (8 * EI), rel=0.02)
    assert root_moment == pytest.approx(q * L ** 2 / 2, rel=0.01)
    # finer discretisation converges to the beam formula
    sd40 = _with(sd0, blade=build_blade(raw["ElastoDyn"], bl, raw["BeamDynBlade"], None, 40))
    tip40, _ = _blade_static(sd40, q)
    assert abs(tip40 / (q * L ** 4 / (8 * EI)) - 1) < abs(tip / (q * L ** 4 / (8 * EI)) - 1)


def test_struct_twisted_blade_under_uniform_load(nrel5mw):
    """NREL 5-MW blade (variable EI, structural twist): out-of-plane tip deflection against the
    twisted Euler-Bernoulli beam, w'' = M (cos^2 theta / EI_flap + sin^2 theta / EI_edge)."""
    sd = structure_from_turbine(nrel5mw)
    bl = nrel5mw.deck.raw["ElastoDynBlade"]
    L = sd.blade.span_m
    x = np.asarray(bl["BlFract"]) * L
    th = np.radians(bl["StrcTwst"])
    s = np.linspace(0.0, L, 20001)
    flex = (np.cos(np.interp(s, x, th)) ** 2 / np.interp(s, x, bl["FlpStff"])
            + np.sin(np.interp(s, x, th)) ** 2 / np.interp(s, x, bl["EdgStff"]))
    q = 1000.0
    exact = np.trapezoid(q * (L - s) ** 2 / 2 * flex * (L - s), s)
    tip, root_moment = _blade_static(sd, q)
    # springs at the compliance centroid of each beam element (default); the report's mid-span
    # springs with eq. 4.1 are 4 % too soft here, where EI falls by five orders of magnitude
    assert tip == pytest.approx(exact, rel=0.015)
    assert root_moment == pytest.approx(q * L ** 2 / 2, rel=0.01)


def test_struct_tower_tip_force(nrel5mw):
    """Tower clamped at the base, fore-aft force at the top: P L^3 / (3 EI) for a uniform tower and
    P int (L - z)^2 / EI(z) dz for the NREL 5-MW tower -- exact, because the springs reproduce the
    end deflection and rotation of every massless beam element."""
    raw = nrel5mw.deck.raw
    sd0 = structure_from_turbine(nrel5mw)
    for uniform in (True, False):
        tw = copy.deepcopy(raw["ElastoDynTower"])
        if uniform:
            tw["TwFAStif"] = [3.0e11] * len(tw["HtFract"])
        sd = _with(sd0, tower=build_tower(raw["ElastoDyn"], tw, 15))
        pm = assemble(sd, 0.0, 0.0, 0.0)
        ids = [i for i, g in enumerate(pm.dof_group) if g.startswith("tower")]
        K = pm.K_elastic[np.ix_(ids, ids)]                      # no gravity softening
        row = pm.output_names.index("tower_top_disp_fa")
        t = pm.Cq[row, ids]                                      # top displacement per DOF = generalised force of a unit top force
        P = 1.0e5
        delta = t @ np.linalg.solve(K, P * t)
        L = sd.tower.length_m
        z = np.linspace(0.0, L, 20001)
        EI = np.interp(z, np.asarray(tw["HtFract"]) * L, tw["TwFAStif"])
        exact = P * L ** 3 / (3 * 3.0e11) if uniform else P * np.trapezoid((L - z) ** 2 / EI, z)
        assert delta == pytest.approx(exact, rel=1e-6)
        base = pm.output_names.index("tower_base_my")
        moment = pm.Cq[base, ids] @ np.linalg.solve(K, P * t)
        assert moment == pytest.approx(P * L, rel=1e-9)


def test_struct_effective_stiffness_eq_4_1():
    x = np.array([0.0, 1.0])
    ei = np.array([1.0, 3.0])
    # harmonic mean of a linear EI: 1 / int_0^1 ds / (1 + 2 s) = 2 / ln 3
    assert effective_stiffness(x, ei, 0.0, 1.0) == pytest.approx(2.0 / np.log(3.0), rel=1e-12)
    # mid-span springs (report): EI/S and 12 EI/S^3; compliance centroid: the same for uniform EI
    pos, kr, kt = element_springs(x, np.array([2.0, 2.0]), 0.0, 1.0, "midspan")
    assert (pos, kr, kt) == pytest.approx((0.5, 2.0, 24.0))
    pos, kr, kt = element_springs(x, np.array([2.0, 2.0]), 0.0, 1.0, "compliance_centroid")
    assert (pos, kr, kt) == pytest.approx((0.5, 2.0, 24.0), rel=1e-9)
    # varying EI: end flexibility of the element reproduced (f_ww = d^2/k_r + 1/k_t = int (b-s)^2/EI)
    pos, kr, kt = element_springs(x, ei, 0.0, 1.0, "compliance_centroid")
    s = np.linspace(0, 1, 200001)
    e = 1 + 2 * s
    d = 1.0 - pos
    assert d / kr == pytest.approx(np.trapezoid((1 - s) / e, s), rel=1e-7)
    assert d * d / kr + 1 / kt == pytest.approx(np.trapezoid((1 - s) ** 2 / e, s), rel=1e-7)

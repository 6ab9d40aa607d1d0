"""Monopile substructure below the tower: the support-structure chain from the mudline
(report section 4.1.3, "Foundation and tower submodels S_f, S_t"; hydrodynamic element
layout of section 5.2).

What is modelled
----------------
For an offshore turbine on a monopile the support structure S of :mod:`.components`
runs from the mudline (rigid: clamped there, as OC3 Phase I and OpenFAST's SubDyn with
a fixed reaction joint) through the pile to the tower-base flange and on through the
deck's tower to the tower top.  Heights are measured from the mean sea level (MSL),
as OpenFAST does offshore: mudline at z = -d, flange at z = h_tb (the process file's
``tower_base_elevation_m``), tower top at the deck's TowerHt.

Pile: a uniform steel tube of diameter D, wall t and density rho_s (paint, bolts and
flanges in rho_s, as OC3's 8500 kg/m^3), EI = E pi (D^4 - (D - 2t)^4) / 64, mass
rho_s pi (D - t) t per metre, plus optional marine growth of thickness t_mg and density
rho_mg on the submerged part (mass only).  It is cut into beam elements so that the
MSL lies exactly on a joint (a segment boundary of the lumped masses): n_w beams of
length S_w = d / (n_w - 1/2) from the mudline, the last of them straddling the MSL
with its joint (mid-span: uniform EI) on it, then n_a beams of about S_w up to the
flange.  The underwater lumped segments are therefore entirely wet and their
centres (the ``tower_elem`` points where the hydrodynamic forces act and where the
structural speeds and accelerations are output) lie at the wet-segment midpoints.

Tower: the deck's distributed tower properties (ElastoDyn HtFract, TMassDen,
TwFAStif, TwSSStif with AdjTwMa / AdjFASt / AdjSSSt) mapped onto the flange-to-top
length TowerHt - h_tb, times the process file's ``tower_mass_factor`` and
``tower_stiffness_factor`` (defaults 1), cut into M - 2 beams as on shore.  The
spring positions and effective stiffnesses of every beam follow
:func:`.components.element_springs` on its own property distribution, and each lumped
segment sums the pile and tower parts it spans (parallel-axis rule).

Water mass (report 4.1.3, "the masses of the underwater elements may be augmented with
the enclosed water mass"): on the submerged segments the hydrodynamic added mass
rho_w C_a pi D_h^2 / 4 per metre (C_a = C_M - 1, D_h = D + 2 t_mg; when
``added_mass_in_structure``, the default: then the Morison block leaves out the
tower-acceleration term, which with one step of delay would be an explicit -- and for an
added mass of three times the steel mass unstable -- coupling) and, optionally
(``enclosed_water``), the water inside the pile rho_w pi (D - 2t)^2 / 4 per metre.
Both are horizontal inertia only: they are lumped like the structural mass but carry
no weight (the enclosed water column stands on the soil plug; the added mass is no
matter).  Buoyancy of the steel wall (1025/8500 of the submerged pile weight, about
0.5 % of the weight on the pile head) is neglected in the geometric stiffness.

References: report section 4.1.3 (``04_1_structural_dynamics.txt``) and 5.2; Jonkman &
Musial, "Offshore Code Comparison Collaboration (OC3) for IEA Task 23 Offshore Wind
Technology and Deployment", NREL/TP-5000-48191 (2010): OC3 monopile data; OpenFAST
r-test ``5MW_OC3Mnpl_DLL_WTurb_WavesIrr`` (SubDyn: pile joints -20 / +10 m, D 6 m,
t 0.060 m, E 210 GPa, rho 8500 kg/m^3; HydroDyn: Cd 1.0, Ca 1.0, no filled members, no
marine growth); DNV-RP-C205 sec. 6.7 (added mass of a cylinder, C_a = 1).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wtsim.dynamics.structure.components import TowerComponent, _f, element_springs, lumped_mass, tower_layout

__all__ = ["SubstructureComponent", "pile_layout", "build_support_structure"]


@dataclass(frozen=True, eq=False)
class SubstructureComponent:
    """Pile and hydrodynamic data of the support-structure chain (heights from the MSL)."""

    water_depth_m: float
    tower_base_elevation_m: float
    pile_diameter_m: float
    pile_wall_thickness_m: float
    pile_density_kg_m3: float
    pile_youngs_modulus_pa: float
    hydro_diameter_m: float              # D + 2 t_mg
    drag_coefficient: float
    inertia_coefficient: float           # C_M = 1 + C_a
    water_density_kg_m3: float
    enclosed_water: bool
    mccamy_fuchs: bool
    added_mass_in_structure: bool
    n_pile_elements: int                 # pile beams (below and above the MSL)
    n_submerged_elements: int            # pile beams below the MSL (incl. the straddling one)
    i_first_tower_joint: int             # joint index of the first tower beam
    elem_hydro_mass_kg: np.ndarray       # (M-2) weightless water mass per tower element
    elem_hydro_cg_m: np.ndarray          # (M-2) its centre (height from the MSL)
    elem_hydro_j_kg_m2: np.ndarray       # (M-2) its spanwise second moment
    elem_wet_length_m: np.ndarray        # (M-2) submerged length of each element segment
    elem_wet_centre_m: np.ndarray        # (M-2) centre of the submerged part (0 if dry)
    foundation_wet_length_m: float       # segment between the mudline and the first joint
    foundation_wet_centre_m: float

    @property
    def mudline_m(self) -> float:
        return -self.water_depth_m

    @property
    def wet_elements(self) -> np.ndarray:
        """Indices of the tower elements with a submerged segment."""
        return np.flatnonzero(self.elem_wet_length_m > 0)


def _spec(spec, name, default=None):
    v = getattr(spec, name, default) if not isinstance(spec, dict) else spec.get(name, default)
    return default if v is None else v


def pile_layout(depth_m: float, base_elevation_m: float, n_submerged: int):
    """Pile beam bounds (heights above the mudline) with the MSL on a joint:
    (beams (n, 2), number of submerged beams)."""
    nw = int(n_submerged)
    if nw < 2:
        raise ValueError("the pile needs at least 2 submerged elements")
    Sw = depth_m / (nw - 0.5)
    k = np.arange(nw)
    beams = [(k[i] * Sw, (k[i] + 1) * Sw) for i in range(nw)]
    top = depth_m + base_elevation_m
    la = top - (depth_m + 0.5 * Sw)
    if la < 0.3 * Sw:
        raise ValueError(f"the tower base flange ({base_elevation_m:g} m above the MSL) must lie at least "
                         f"{0.8 * Sw:.3g} m above it with {nw} submerged pile elements of "
                         f"{Sw:.3g} m (fewer elements or a higher flange)")
    na = max(1, int(round(la / Sw)))
    s0 = depth_m + 0.5 * Sw
    for i in range(na):
        beams.append((s0 + i * la / na, s0 + (i + 1) * la / na if i < na - 1 else top))
    return np.asarray(beams, float), nw


def _piece(mass_per_m: float, a: float, b: float):
    """(mass, centre, second moment) of a uniform distribution on [a, b]."""
    L = max(b - a, 0.0)
    m = mass_per_m * L
    return m, 0.5 * (a + b), m * L * L / 12.0


def _combine(pieces):
    m = sum(p[0] for p in pieces)
    if m <= 0:
        c = 0.5 * (pieces[0][1] + pieces[-1][1]) if pieces else 0.0
        return 0.0, c, 0.0
    c = sum(p[0] * p[1] for p in pieces) / m
    j = sum(p[2] + p[0] * (p[1] - c) ** 2 for p in pieces)
    return m, c, j


def build_support_structure(ed: dict, tw: dict, spec, n_tower_elements: int = 15,
                            spring_location: str = "compliance_centroid"):
    """(TowerComponent of the chain mudline -> tower top, SubstructureComponent) from the
    ElastoDyn main and tower data and a substructure spec (the process file's
    ``substructure`` section; see :class:`wtsim.model.process.SubstructureSpec`)."""
    d = float(_spec(spec, "water_depth_m"))
    h_tb = float(_spec(spec, "tower_base_elevation_m"))
    D = float(_spec(spec, "pile_diameter_m"))
    t = float(_spec(spec, "pile_wall_thickness_m"))
    rho_s = float(_spec(spec, "pile_density_kg_m3"))
    E = float(_spec(spec, "pile_youngs_modulus_pa", 2.1e11))
    rho_w = float(_spec(spec, "water_density_kg_m3", 1025.0))
    cd = float(_spec(spec, "drag_coefficient", 1.0))
    cm = float(_spec(spec, "inertia_coefficient", 2.0))
    t_mg = float(_spec(spec, "marine_growth_thickness_m", 0.0))
    rho_mg = float(_spec(spec, "marine_growth_density_kg_m3", 1100.0))
    enclosed = bool(_spec(spec, "enclosed_water", False))
    mf = bool(_spec(spec, "mccamy_fuchs", True))
    am_struct = bool(_spec(spec, "added_mass_in_structure", True))
    n_sub = int(_spec(spec, "n_submerged_elements", 10))
    fm = float(_spec(spec, "tower_mass_factor", 1.0))
    fk = float(_spec(spec, "tower_stiffness_factor", 1.0))
    top = _f(ed, "TowerHt")
    if not top > h_tb:
        raise ValueError(f"TowerHt ({top:g} m) must lie above the tower base flange ({h_tb:g} m)")
    if not 0 < t < 0.5 * D:
        raise ValueError("the pile wall thickness must lie between 0 and half the diameter")
    # ---- pile
    pbeams, nw = pile_layout(d, h_tb, n_sub)
    ei_p = E * math.pi / 64.0 * (D ** 4 - (D - 2 * t) ** 4)
    m_p = rho_s * math.pi * (D - t) * t
    D_h = D + 2.0 * t_mg
    m_mg = rho_mg * math.pi / 4.0 * (D_h ** 2 - D ** 2)
    m_water = 0.0
    if am_struct:
        m_water += rho_w * (cm - 1.0) * math.pi / 4.0 * D_h ** 2
    if enclosed:
        m_water += rho_w * math.pi / 4.0 * (D - 2 * t) ** 2
    # ---- tower (deck distribution mapped onto the flange-to-top length; heights above the mudline)
    L_t = top - h_tb
    s_fl = d + h_tb                              # flange above the mudline
    x_t = s_fl + np.asarray(tw["HtFract"], float) * L_t
    m_t = np.asarray(tw["TMassDen"], float) * _f(tw, "AdjTwMa", 1.0) * fm
    fa_t = np.asarray(tw["TwFAStif"], float) * _f(tw, "AdjFASt", 1.0) * fk
    ss_t = np.asarray(tw["TwSSStif"], float) * _f(tw, "AdjSSSt", 1.0) * fk
    _, _, tb = tower_layout(L_t, n_tower_elements)
    tbeams = tb + s_fl
    # ---- springs
    sfa, sss = [], []
    for a, b in pbeams:
        x, e = np.array([a, b]), np.array([ei_p, ei_p])
        sfa.append(element_springs(x, e, a, b, spring_location))
        sss.append(element_springs(x, e, a, b, spring_location))
    for a, b in tbeams:
        sfa.append(element_springs(x_t, fa_t, a, b, spring_location))
        sss.append(element_springs(x_t, ss_t, a, b, spring_location))
    sfa, sss = np.asarray(sfa), np.asarray(sss)
    joints = sfa[:, 0]
    L = d + top
    bounds = np.stack([joints, np.concatenate([joints[1:], [L]])], axis=1)

    def structural_mass(a, b):
        pieces = []
        pa, pb = a, min(b, s_fl)
        if pb > pa:
            pieces.append(_piece(m_p, pa, pb))
            wa, wb = pa, min(pb, d)
            if wb > wa and m_mg > 0:
                pieces.append(_piece(m_mg, wa, wb))
        ta, tb_ = max(a, s_fl), b
        if tb_ > ta:
            pieces.append(lumped_mass(x_t, m_t, ta, tb_))
        return _combine(pieces)

    masses, cgs, js = zip(*[structural_mass(a, b) for a, b in bounds])
    wet = np.array([max(min(b, d) - a, 0.0) for a, b in bounds])
    wet[wet < 1e-6 * d] = 0.0                    # the joint on the MSL: round-off, not a wet part
    wet_c = np.array([0.5 * (a + min(b, d)) - d if w > 0 else 0.0 for (a, b), w in zip(bounds, wet)])
    hm = m_water * wet
    hj = hm * wet ** 2 / 12.0
    f_wet = min(joints[0], d)
    tower = TowerComponent(
        length_m=L, base_height_m=-d, n_elements=len(bounds) + 2, joint_height_m=joints - d,
        joint_height_ss_m=sss[:, 0] - d, k_fa_rot=sfa[:, 1], k_ss_rot=sss[:, 1], k_fa_trans=sfa[:, 2],
        k_ss_trans=sss[:, 2], elem_mass_kg=np.asarray(masses), elem_cg_height_m=np.asarray(cgs) - d,
        elem_j_span_kg_m2=np.asarray(js), foundation_mass_kg=structural_mass(0.0, joints[0])[0],
        zeta_fa=(0.01 * _f(tw, "TwrFADmp1", 1.0), 0.01 * _f(tw, "TwrFADmp2", 1.0)),
        zeta_ss=(0.01 * _f(tw, "TwrSSDmp1", 1.0), 0.01 * _f(tw, "TwrSSDmp2", 1.0)),
        spring_location=spring_location)
    sub = SubstructureComponent(
        water_depth_m=d, tower_base_elevation_m=h_tb, pile_diameter_m=D, pile_wall_thickness_m=t,
        pile_density_kg_m3=rho_s, pile_youngs_modulus_pa=E, hydro_diameter_m=D_h, drag_coefficient=cd,
        inertia_coefficient=cm, water_density_kg_m3=rho_w, enclosed_water=enclosed, mccamy_fuchs=mf,
        added_mass_in_structure=am_struct, n_pile_elements=len(pbeams), n_submerged_elements=nw,
        i_first_tower_joint=len(pbeams), elem_hydro_mass_kg=hm,
        elem_hydro_cg_m=np.where(wet > 0, wet_c, 0.0), elem_hydro_j_kg_m2=hj,
        elem_wet_length_m=wet, elem_wet_centre_m=wet_c, foundation_wet_length_m=f_wet,
        foundation_wet_centre_m=0.5 * f_wet - d)
    return tower, sub

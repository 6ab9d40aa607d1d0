"""Structural component models from the turbine design data (report section 4.1.1-4.1.3).

The report's structural dynamic system (SDS) is assembled from component models
(figure 4.3): the rotor blades D, E, F (flange element D_f with the pitch DOF
plus N - 1 lumped "profile & structure" elements D_p, figures 4.4-4.6), the drive
train R (rotor shaft & hub R_r, generator rotor R_f, figure 4.7) and the support
structure S (foundation S_f, M - 2 tower elements S_t, nacelle S_n, figure 4.9).
This module turns an OpenFAST deck (ElastoDyn main, blade and tower files,
ServoDyn yaw spring, BeamDyn blade for the data ElastoDyn lacks) into those
components: lumped masses, rigid bars and joint springs (:func:`build_blade`,
:func:`build_tower`; the whole :class:`StructureData` of a deck, with the monopile when
there is one: :mod:`.from_deck`).  :mod:`.assembly` links them into one linear model.

Blade (Holzer-Myklestad lumping, Bielawa ch. 9, as the report):
    The blade span S_b = TipRad - HubRad is cut into N - 1 beam elements of
    length S = S_b / (N - 1) (default N = 14).  Each beam element k spans
    [(k - 1) S, k S] and is replaced by a rigid bar with springs at its mid-span
    (k - 1/2) S, the entry point of model element D_(k+1).  A massless cantilever
    of length S and bending stiffness EI loaded at its end by a force f and a
    moment t deflects w = f S^3/(3 EI) + t S^2/(2 EI) and rotates
    phi = f S^2/(2 EI) + t S/EI; the same end motion follows from an angular
    spring EI/S and a linear (shear-like) spring 12 EI/S^3 at mid-span (beam
    bending equivalence).  The report prints the linear spring as "12EI/S^2";
    that is the garbled transcription -- the dimensionally consistent value, and
    the one that reproduces the cantilever deflection, is 12 EI/S^3 [N/m].  The
    effective EI of an element keeps its rotation per moment (eq. 4.1, printed
    garbled; standard form): EI_eff = S / integral_element ds / EI(s).
    Two orthogonal bending spring pairs (flatwise and edgewise principal axes,
    rotated from the out-of-plane / in-plane directions by structural twist +
    pitch, nose-up to feather) and one torsion spring GJ_eff/S per joint.
    Varying EI: the report keeps the springs at mid-span with EI_eff of eq. 4.1,
    which on the NREL 5-MW blade (EI falling by five orders of magnitude) makes
    the blade 4 % too soft statically.  By default (``spring_location=
    "compliance_centroid"``) each spring pair sits at the centroid of its beam
    element's compliance, d = f1/f0 before the element end, with k_r = 1/f0
    (eq. 4.1) and k_t = 1/(f2 - f1^2/f0), f_k = int (b - s)^k / EI ds: the end
    deflection and rotation of every massless element are then reproduced exactly
    for any EI(s) -- the report's own principle of "equal deformation in the end
    points of massless elastic beam elements" -- and reduce to the mid-span
    EI/S, 12 EI/S^3 for uniform EI (:func:`element_springs`; ``"midspan"`` gives
    the report's form).  Flap and edge springs may then sit at slightly different
    positions; the rigid bodies (and their lumped masses) lie between
    consecutive flap joints.
    Masses: element D_1 (the flange) carries the mass of [0, S/2], D_(k+1) that
    of [(k - 1/2) S, (k + 1/2) S], D_N that of [S_b - S/2, S_b] (report, "slight
    reallocation of mass"; with the compliance-centroid springs the bounds are the
    joint positions).  Each lumped mass carries its rotary inertia: the
    spanwise second moment of its own mass distribution and the section mass
    moments (BeamDyn ``beam_inertia``: i_edge = int rho c^2 dA, i_flap =
    int rho n^2 dA); the mass density is scaled by ElastoDyn's AdjBlMs, the
    stiffnesses by AdjFlSt / AdjEdSt.  The elastic, shear and mass axes coincide
    with the pitch axis (the NREL 5-MW ElastoDyn and BeamDyn files give no
    offsets; the report's shear-centre offset r_ES is therefore zero here).
    GJ comes from BeamDyn ``beam_stiff[5, 5]``; without a BeamDyn blade file
    a documented default is used: GJ = 0.2 EI_flap, i_edge = 0.04 m c^2,
    i_flap = 0.0025 m c^2 (c: AeroDyn chord, or 0.05 S_b without one).
    The element layout of the loads matches the BEM's ``structural`` layout
    (:func:`wtsim.dynamics.aero.blade.element_layout`): flange load at S/4,
    element loads at (j - 1) S, tip load at S_b - S/4, widths S/2, S, ..., S/2.

Tower (same lumping, fore-aft and side-side bending, no torsion as ElastoDyn):
    M elements: rigid foundation S_f (element 1, carries [0, S_t/2]), M - 2 tower
    elements with springs at mid-span of the beam elements of length
    S_t = (TowerHt - TowerBsHt)/(M - 2) (default M = 15), and the nacelle S_n.
    Offshore (the process file's ``substructure`` section) the chain starts at the mudline:
    the monopile's elements, then the deck's tower from the flange (:mod:`.substructure`).

Drive train: rotor azimuth (free), shaft torsion DTTorSpr/DTTorDmp on the low
speed side, gearbox ratio GBRatio (ideal), generator rotor GenIner (HSS) either
locked (``generator="locked"``) or free.  The optional gearbox-house rotation
of the report is not modelled (ElastoDyn has none).

Nacelle: NacMass at (NacCMxn, NacCMyn, NacCMzn) above the yaw bearing,
NacYIner about the yaw axis (ElastoDyn: a point mass plus yaw inertia; here the
yaw inertia about the mass centre is carried by four points in the horizontal
plane, which also gives roll and tilt inertias of half that value), YawBrMass
at the yaw bearing, hub mass HubMass and inertia HubIner (a three-point ring),
yaw DOF with ServoDyn's YawSpr / YawDamp (``yaw="spring"``) or locked.
Tower-top offsets: Twr2Shft, OverHang along the shaft tilted by ShftTilt, blades
coned by PreCone (ElastoDyn geometry).

Damping: matched to the deck's modal damping the way ElastoDyn applies it
(``ElastoDyn.f90``, routine ``Coeff``: C = zeta K / (pi f) with f the
component's own natural frequency, for the blade without centrifugal
stiffening and for the tower without the tower-top mass).  Here the component
(the clamped blade, the clamped tower without top mass) is analysed in its
lumped coordinates and the damping matrix is built from its modes,
C = M Phi diag(2 zeta_k omega_k) Phi^T M (Phi mass-normalised), with zeta_k the
deck values for the modes ElastoDyn has (1st/2nd flap BldFlDmp1/2, 1st edge
BldEdDmp1; tower TwrFADmp1/2, TwrSSDmp1/2) and stiffness-proportional
continuation zeta_k = zeta_ref omega_k / omega_ref (capped at 20 %) for the
higher modes of each family.  See :func:`wtsim.dynamics.structure.assembly.component_damping`.

References: report section 4.1 (``../shared/spec/04_1_structural_dynamics.txt``);
Bielawa, Rotary Wing Structural Dynamics and Aeroelasticity (Holzer-Myklestad);
OpenFAST ElastoDyn (input files, ``ElastoDyn.f90``), BeamDyn blade input;
Jonkman et al. 2009, NREL/TP-500-38060 (NREL 5-MW data).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

__all__ = ["BladeComponent", "TowerComponent", "DrivetrainComponent", "NacelleComponent",
           "RotorGeometry", "StructureData", "build_blade", "build_tower", "effective_stiffness",
           "lumped_mass", "blade_layout", "tower_layout"]

N_QUAD = 400    # quadrature points per element for mass and flexibility integrals


# ------------------------------------------------------------------ integrals
def _grid(x: np.ndarray, a: float, b: float, n: int = N_QUAD) -> np.ndarray:
    """Quadrature grid on [a, b] including the stations inside (piecewise-linear data)."""
    inner = x[(x > a) & (x < b)]
    return np.unique(np.concatenate([np.linspace(a, b, n + 1), inner]))


def _quad(x: np.ndarray, f: np.ndarray, a: float, b: float, weight=None, n: int = N_QUAD) -> float:
    """Integral over [a, b] of the piecewise-linear interpolant of (x, f) (times weight(s))."""
    s = _grid(np.asarray(x, float), a, b, n)
    v = np.interp(s, x, f)
    if weight is not None:
        v = v * weight(s)
    return float(np.trapezoid(v, s))


def _inv_integral(x: np.ndarray, ei: np.ndarray, a: float, b: float) -> float:
    """Exact int_a^b ds / EI(s) for piecewise-linear EI."""
    s = np.unique(np.concatenate([[a, b], x[(x > a) & (x < b)]]))
    e = np.interp(s, x, ei)
    h = np.diff(s)
    e0, e1 = e[:-1], e[1:]
    d = e1 - e0
    same = np.abs(d) <= 1e-12 * np.maximum(e0, e1)
    terms = np.where(same, h / np.where(same, e0, 1.0), h * np.log(np.where(same, 1.0, e1 / e0)) / np.where(same, 1.0, d))
    return float(terms.sum())


def effective_stiffness(x: np.ndarray, ei: np.ndarray, a: float, b: float) -> float:
    """Eq. 4.1 (standard form): EI_eff = (b - a) / int_a^b ds / EI(s), EI piecewise linear (exact)."""
    return float((b - a) / _inv_integral(np.asarray(x, float), np.asarray(ei, float), a, b))


def element_springs(x: np.ndarray, ei: np.ndarray, a: float, b: float, location: str = "midspan"):
    """Springs of one massless beam element [a, b] of bending stiffness EI(s):
    (joint position, angular stiffness [N m/rad], linear stiffness [N/m]).

    ``midspan`` (report): angular spring EI_eff/S (eq. 4.1) and linear spring 12 EI_eff/S^3
    at mid-span -- exact end deflection and rotation for uniform EI.
    ``compliance_centroid``: the springs at the centroid of the element's compliance,
    d = f1/f0 before the element end, with k_r = 1/f0 and k_t = 1/(f2 - f1^2/f0)
    (f_k = int (b - s)^k / EI ds): the end deflection and rotation under any end force and
    moment equal those of the elastic element also for varying EI ("equal deformation in
    the end points of massless elastic beam elements"); for uniform EI this is the mid-span
    form."""
    x = np.asarray(x, float)
    ei = np.asarray(ei, float)
    S = b - a
    f0 = _inv_integral(x, ei, a, b)
    if location == "midspan":
        eff = S / f0
        return 0.5 * (a + b), eff / S, 12.0 * eff / S ** 3
    if location != "compliance_centroid":
        raise ValueError(f"unknown spring location {location!r}")
    f1 = _weighted_inv(x, ei, a, b, 1)
    f2 = _weighted_inv(x, ei, a, b, 2)
    d = f1 / f0
    return b - d, 1.0 / f0, 1.0 / max(f2 - f1 * f1 / f0, 1e-30)


def _weighted_inv(x, ei, a, b, k, n: int = 4000) -> float:
    """int_a^b (b - s)^k / EI(s) ds (Simpson on a fine grid with the stations)."""
    s = np.linspace(a, b, 2 * n + 1)
    v = (b - s) ** k / np.interp(s, x, ei)
    h = (b - a) / (2 * n)
    return float(h / 3 * (v[0] + v[-1] + 4 * v[1:-1:2].sum() + 2 * v[2:-1:2].sum()))


def lumped_mass(x: np.ndarray, m: np.ndarray, a: float, b: float) -> tuple[float, float, float]:
    """(mass, centre of mass, spanwise second moment about the centre) of [a, b]."""
    mass = _quad(x, m, a, b)
    if mass <= 0:
        return 0.0, 0.5 * (a + b), 0.0
    cg = _quad(x, m, a, b, lambda s: s) / mass
    j = _quad(x, m, a, b, lambda s: (s - cg) ** 2)
    return mass, cg, j


def blade_layout(span_m: float, n_elements: int):
    """Blade layout along the span from the root: joint positions (N-1), element bounds (N, 2),
    beam-element bounds (N-1, 2), load points (N) and load widths (N)."""
    n = int(n_elements)
    if n < 3:
        raise ValueError("a blade needs at least 3 elements")
    S = span_m / (n - 1)
    k = np.arange(1, n)
    joints = (k - 0.5) * S
    beams = np.stack([(k - 1) * S, k * S], axis=1)
    bounds = np.empty((n, 2))
    bounds[0] = (0.0, 0.5 * S)
    bounds[1:, 0] = joints
    bounds[1:, 1] = np.minimum(joints + S, span_m)
    loads = np.concatenate([[S / 4], S * np.arange(1, n - 1), [span_m - S / 4]])
    widths = np.concatenate([[S / 2], np.full(n - 2, S), [S / 2]])
    return joints, bounds, beams, loads, widths


def tower_layout(length_m: float, n_elements: int):
    """Tower layout (M elements incl. foundation and nacelle): joint heights (M-2) above the
    tower base, element bounds (M-2 tower elements, 2), beam bounds (M-2, 2)."""
    m = int(n_elements)
    if m < 4:
        raise ValueError("the support structure needs at least 4 elements (M >= 4)")
    nt = m - 2
    S = length_m / nt
    k = np.arange(1, nt + 1)
    joints = (k - 0.5) * S
    beams = np.stack([(k - 1) * S, k * S], axis=1)
    bounds = np.stack([joints, np.minimum(joints + S, length_m)], axis=1)
    return joints, bounds, beams


# ------------------------------------------------------------------ components
@dataclass(frozen=True, eq=False)
class BladeComponent:
    """One blade (all blades alike): lumped elements D_1 .. D_N, springs at the N - 1 joints."""

    span_m: float                    # S_b, root (hub radius) to tip along the pitch axis
    n_elements: int                  # N
    joint_span_m: np.ndarray         # (N-1) joint positions from the root (flap springs, torsion)
    joint_span_edge_m: np.ndarray    # (N-1) positions of the edgewise springs
    joint_twist_rad: np.ndarray      # (N-1) structural twist at the joints
    k_flap_rot: np.ndarray           # (N-1) EI_flap/S [N m/rad]
    k_edge_rot: np.ndarray           # (N-1) EI_edge/S
    k_flap_trans: np.ndarray         # (N-1) 12 EI_flap/S^3 [N/m]
    k_edge_trans: np.ndarray         # (N-1) 12 EI_edge/S^3
    k_torsion: np.ndarray            # (N-1) GJ/S [N m/rad]
    elem_mass_kg: np.ndarray         # (N)
    elem_cg_span_m: np.ndarray       # (N)
    elem_j_span_kg_m2: np.ndarray    # (N) spanwise second moment of the element mass
    elem_j_edge_kg_m2: np.ndarray    # (N) int i_edge ds (mass moment, chordwise)
    elem_j_flap_kg_m2: np.ndarray    # (N) int i_flap ds (thickness direction)
    elem_twist_rad: np.ndarray       # (N) structural twist at the element centre of mass
    load_span_m: np.ndarray          # (N) load points (BEM "structural" layout)
    load_width_m: np.ndarray         # (N) load widths
    zeta_flap: tuple[float, float]   # modal damping ratios 1st, 2nd flap
    zeta_edge: float                 # 1st edge
    torsion_source: str = "BeamDyn"
    spring_location: str = "midspan"

    @property
    def mass_kg(self) -> float:
        return float(self.elem_mass_kg.sum())


@dataclass(frozen=True, eq=False)
class TowerComponent:
    length_m: float
    base_height_m: float
    n_elements: int                  # M (incl. foundation and nacelle)
    joint_height_m: np.ndarray       # (M-2) heights above ground (fore-aft springs)
    joint_height_ss_m: np.ndarray    # (M-2) heights of the side-side springs
    k_fa_rot: np.ndarray
    k_ss_rot: np.ndarray
    k_fa_trans: np.ndarray
    k_ss_trans: np.ndarray
    elem_mass_kg: np.ndarray         # (M-2) tower elements (foundation part excluded)
    elem_cg_height_m: np.ndarray
    elem_j_span_kg_m2: np.ndarray
    foundation_mass_kg: float
    zeta_fa: tuple[float, float]
    zeta_ss: tuple[float, float]
    spring_location: str = "midspan"

    @property
    def top_height_m(self) -> float:
        return self.base_height_m + self.length_m


@dataclass(frozen=True)
class DrivetrainComponent:
    hub_mass_kg: float
    hub_inertia_kg_m2: float
    gen_inertia_hss_kg_m2: float
    gearbox_ratio: float
    shaft_stiffness_n_m_rad: float
    shaft_damping_n_m_s_rad: float
    generator: Literal["locked", "free"] = "free"


@dataclass(frozen=True)
class NacelleComponent:
    mass_kg: float
    cm_m: tuple[float, float, float]      # (NacCMxn, NacCMyn, NacCMzn) from the yaw bearing
    yaw_inertia_kg_m2: float              # about the yaw axis (ElastoDyn NacYIner)
    yaw_bearing_mass_kg: float
    yaw_stiffness_n_m_rad: float
    yaw_damping_n_m_s_rad: float
    yaw: Literal["spring", "locked"] = "spring"


@dataclass(frozen=True)
class RotorGeometry:
    n_blades: int
    hub_radius_m: float
    tip_radius_m: float
    precone_rad: float                    # ElastoDyn PreCone, positive downwind
    shaft_tilt_rad: float                 # ElastoDyn ShftTilt (upwind rotors: negative)
    overhang_m: float                     # ElastoDyn OverHang (upwind: negative)
    twr2shft_m: float
    gravity_m_s2: float


@dataclass(frozen=True, eq=False)
class StructureData:
    """All component models of one turbine (input of :func:`.assembly.build_model`)."""

    blade: BladeComponent
    tower: TowerComponent
    drivetrain: DrivetrainComponent
    nacelle: NacelleComponent
    geometry: RotorGeometry
    source: str = ""
    options: dict = field(default_factory=dict)
    substructure: object = None          # :class:`.substructure.SubstructureComponent` offshore

    def fingerprint(self) -> bytes:
        """Bytes identifying the model data (for cache keys)."""
        parts = []
        comps = (self.blade, self.tower, self.drivetrain, self.nacelle, self.geometry)
        if self.substructure is not None:
            comps = comps + (self.substructure,)
        for comp in comps:
            for k, v in vars(comp).items():
                parts.append(k.encode())
                parts.append(np.asarray(v, dtype=float).tobytes() if not isinstance(v, str)
                             else v.encode())
        return b"|".join(parts)


# ------------------------------------------------------------------ from deck
def _f(d: dict, key: str, default=None) -> float:
    v = d.get(key, default)
    if v is None or (isinstance(v, str) and v.strip().strip('"').lower() == "default"):
        if default is None:
            raise KeyError(key)
        return float(default)
    return float(v)


def _precone(ed: dict) -> float:
    for key in ("PreCone(1)", "PreCone1", "PreCone"):
        if key in ed:
            v = ed[key]
            return float(v[0] if isinstance(v, (list, tuple, np.ndarray)) else v)
    return 0.0


def build_blade(ed: dict, bl: dict, bd_blade: dict | None, ad_blade: dict | None,
                n_elements: int = 14, spring_location: str = "compliance_centroid") -> BladeComponent:
    tip, hub = _f(ed, "TipRad"), _f(ed, "HubRad")
    span = tip - hub
    x = np.asarray(bl["BlFract"], float) * span
    m = np.asarray(bl["BMassDen"], float) * _f(bl, "AdjBlMs", 1.0)
    ei_f = np.asarray(bl["FlpStff"], float) * _f(bl, "AdjFlSt", 1.0)
    ei_e = np.asarray(bl["EdgStff"], float) * _f(bl, "AdjEdSt", 1.0)
    twist = np.radians(np.asarray(bl["StrcTwst"], float))
    source = "BeamDyn"
    if bd_blade is not None and "beam_stiff" in bd_blade and "beam_inertia" in bd_blade:
        xb = np.asarray(bd_blade["radial_stations"], float) * span
        kk = np.asarray(bd_blade["beam_stiff"], float)
        ii = np.asarray(bd_blade["beam_inertia"], float)
        gj_x, gj = xb, kk[:, 5, 5]
        ie = ii[:, 3, 3] * _f(bl, "AdjBlMs", 1.0)
        iflap = ii[:, 4, 4] * _f(bl, "AdjBlMs", 1.0)
        ix = xb
    else:
        source = "default (GJ = 0.2 EI_flap; section inertias from the chord)"
        gj_x, gj = x, 0.2 * ei_f
        if ad_blade is not None and "BlChord" in ad_blade:
            cx = np.asarray(ad_blade["BlSpn"], float)
            c = np.interp(x, cx, np.asarray(ad_blade["BlChord"], float))
        else:
            c = np.full_like(x, 0.05 * span)
        ix, ie, iflap = x, 0.04 * m * c * c, 0.0025 * m * c * c
    _, _, beams, loads, widths = blade_layout(span, n_elements)
    fl = np.array([element_springs(x, ei_f, a, b, spring_location) for a, b in beams])
    ed = np.array([element_springs(x, ei_e, a, b, spring_location) for a, b in beams])
    S = span / (n_elements - 1)
    gje = np.array([effective_stiffness(gj_x, gj, a, b) for a, b in beams])
    joints = fl[:, 0]
    bounds = np.stack([np.concatenate([[0.0], joints]), np.concatenate([joints, [span]])], axis=1)
    masses, cgs, js = zip(*[lumped_mass(x, m, a, b) for a, b in bounds])
    je = np.array([_quad(ix, ie, a, b) for a, b in bounds])
    jf = np.array([_quad(ix, iflap, a, b) for a, b in bounds])
    cgs = np.asarray(cgs)
    return BladeComponent(
        span_m=span, n_elements=int(n_elements), joint_span_m=joints, joint_span_edge_m=ed[:, 0],
        joint_twist_rad=np.interp(joints, x, twist),
        k_flap_rot=fl[:, 1], k_edge_rot=ed[:, 1], k_flap_trans=fl[:, 2],
        k_edge_trans=ed[:, 2], k_torsion=gje / S,
        elem_mass_kg=np.asarray(masses), elem_cg_span_m=cgs, elem_j_span_kg_m2=np.asarray(js),
        elem_j_edge_kg_m2=je, elem_j_flap_kg_m2=jf, elem_twist_rad=np.interp(cgs, x, twist),
        load_span_m=loads, load_width_m=widths,
        zeta_flap=(0.01 * _f(bl, "BldFlDmp1", 0.5), 0.01 * _f(bl, "BldFlDmp2", 0.5)),
        zeta_edge=0.01 * _f(bl, "BldEdDmp1", 0.5), torsion_source=source, spring_location=spring_location)


def build_tower(ed: dict, tw: dict, n_elements: int = 15,
                spring_location: str = "compliance_centroid") -> TowerComponent:
    top, base = _f(ed, "TowerHt"), _f(ed, "TowerBsHt", 0.0)
    L = top - base
    x = np.asarray(tw["HtFract"], float) * L
    m = np.asarray(tw["TMassDen"], float) * _f(tw, "AdjTwMa", 1.0)
    fa = np.asarray(tw["TwFAStif"], float) * _f(tw, "AdjFASt", 1.0)
    ss = np.asarray(tw["TwSSStif"], float) * _f(tw, "AdjSSSt", 1.0)
    _, _, beams = tower_layout(L, n_elements)
    sfa = np.array([element_springs(x, fa, a, b, spring_location) for a, b in beams])
    sss = np.array([element_springs(x, ss, a, b, spring_location) for a, b in beams])
    S = L / (n_elements - 2)
    joints = sfa[:, 0]
    bounds = np.stack([joints, np.concatenate([joints[1:], [L]])], axis=1)
    masses, cgs, js = zip(*[lumped_mass(x, m, a, b) for a, b in bounds])
    return TowerComponent(
        length_m=L, base_height_m=base, n_elements=int(n_elements), joint_height_m=base + joints,
        joint_height_ss_m=base + sss[:, 0],
        k_fa_rot=sfa[:, 1], k_ss_rot=sss[:, 1], k_fa_trans=sfa[:, 2],
        k_ss_trans=sss[:, 2], elem_mass_kg=np.asarray(masses),
        elem_cg_height_m=base + np.asarray(cgs), elem_j_span_kg_m2=np.asarray(js),
        foundation_mass_kg=_quad(x, m, 0.0, joints[0]),
        zeta_fa=(0.01 * _f(tw, "TwrFADmp1", 1.0), 0.01 * _f(tw, "TwrFADmp2", 1.0)),
        zeta_ss=(0.01 * _f(tw, "TwrSSDmp1", 1.0), 0.01 * _f(tw, "TwrSSDmp2", 1.0)),
        spring_location=spring_location)

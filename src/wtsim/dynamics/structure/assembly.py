"""Coupled linear structural model M q'' + C q' + K q = B u at a working point (report 4.1.4).

The component models of :mod:`.components` are linked into one multibody tree
(report figure 4.10): ground -> tower joints (fore-aft / side-side rotation and
translation springs) -> yaw bearing -> nacelle; nacelle -> rotor azimuth ->
hub -> pitch bearing of each blade -> blade joints (flap/edge rotation and
translation springs, torsion); nacelle -> generator rotor (through the gearbox).
Each DOF is a small rotation or translation at a joint, defined in the
reference configuration; the rotor DOFs are carried by the large rotation
psi = Omega t + q_az about the shaft.  All mass is lumped in points (rotary
inertia as point clusters with the body's mass, centre and second moments), so
the kinetic energy is T = 1/2 sum_k m_k |dr_k/dt|^2 with, per point,

    r_k(q, t) = r0_k(t) + sum_i a_ik(t) q_i + 1/2 sum_ij c_ijk(t) q_i q_j + ...

(product of exponentials of the joint motions: a_ik = e_i x (r_k - P_i) for a
rotation about e_i through P_i, e_i for a translation; c_ijk = e_i x a_jk for a
rotation i upstream of j).  Lagrange's equations linearised about q = 0 give
(b = da/dt, all sums over the points)

    M_ij = sum m a_i . a_j
    G_ij = sum m (a_i . b_j - b_i . a_j)                 gyroscopic and Coriolis terms
    K_ij = sum m a_i . db_j/dt  -  sum F_k . c_ijk          centrifugal softening and
                                                            geometric stiffness
    Qbar_i = sum F_k . a_ik                                 mean generalised loads

with F_k = F_ext,k - m_k d^2 r0_k/dt^2 the mean external load plus the
d'Alembert (centrifugal) force.  The geometric term is the centrifugal
stiffening of the blades (tension times the second-order shortening) and the
gravity softening of the tower (P-delta).  Included completely: all Coriolis and
gyroscopic couplings (rotor spin with tower tilt/yaw, blade Coriolis, the
first-order change of the centrifugal loads with the rotor speed through
G_(i,az)), centrifugal softening, geometric stiffness of the mean centrifugal,
aerodynamic (from the equilibrium BEM; dead loads in the hub frame, i.e. they
follow the rotations of tower, yaw and rotor but not the blade's own
deformation, as the BEM computes them in the rotor frame) and gravity loads.
The blade weight is kept as a mean load for all DOFs: it is a 1P load in the
rotating frame, which the multi-blade transform turns into a constant
fixed-frame load, so the static fixed-frame equilibrium contains the 1P gravity
response (edgewise root moments, ...) that :mod:`.structure_block` remodulates
on line.  Not included: the parametric (azimuth-periodic) gravity stiffness of
the blades (the report: "can generally be ignored"),
the geometric stiffness of the aerodynamic pitching moment, the inertial
coupling M_qp theta'' and C_qp theta' of the prescribed pitch DOF (the pitch
enters through the stiffness coupling K_qp, the rotation of the principal axes
by the working-point schedule and the setting-angle outputs) and the
linearisation about the deflected shape (the mean deflection enters the outputs
and the mean loads, the geometry is the undeflected one).

The pitch DOF of each blade flange is "controllable" (report): a prescribed
rotation whose deviation is an input.  Pitch-dependent flap/edge coupling: the
principal axes of every blade joint are rotated by structural twist + pitch, so
the model at each working point has its own coupling.

The equations at a fixed azimuth are periodic in psi; :mod:`.mbc` turns them
into the time-invariant fixed-frame form (eqs. 4.16-4.20).  Equilibrium (report
"equilibrium assessment"): mean loads from the steady BEM of
:mod:`wtsim.dynamics.aero` (element normal/lead forces and pitching moments at
the working point's wind, rotor speed and pitch), mean deflections from the
fixed-frame static equations with the generator torque balancing the rotor
torque (:func:`equilibrium`).

Damping: :func:`component_damping` builds the structural damping matrices of the
clamped blade and tower from the deck's modal damping ratios (see :mod:`.components`);
:func:`assemble` places them on the component DOFs.

Frames: inertial x downwind, z up, y to the left looking downwind (ElastoDyn);
shaft axis s = (cos tilt, 0, sin tilt) (downwind, ShftTilt); blade 1 at azimuth
0 points up, blade X at psi + X 2 pi/3; the rotor turns positively about s.
Blade frame (OpenFAST cone coordinates): zc = e_b along the coned pitch axis,
xc = n out of plane (downwind), yc = -e_t with e_t = s x e_r the direction of
motion.  Pitch and structural twist rotate about -zc (to feather).

The inputs end with the horizontal forces at the tower element centres
(``tower_elem_force_fa`` / ``_ss``, fixed frame): the tower's aerodynamic drag, and
offshore the hydrodynamic loads.

Offshore (``StructureData.substructure``, :mod:`.substructure`): the tower chain starts at
the mudline; the water mass on the submerged elements is inertia without weight (left out
of the gravity loads and so of the P-delta stiffness); the outputs gain the pile's moments
at the mudline (``mudline_my`` / ``_mx``), while ``tower_base_my`` / ``_mx`` are taken at
the tower-base flange.

References: report section 4.1 (eqs. 4.2-4.15, garbled in the transcription;
the equations here are the standard Lagrangian linearisation they stand for);
OpenFAST ElastoDyn (geometry, sign conventions) and LinDyn
(``modules/lindyn/src/LinDyn.f90``: a linear M, C, K model driven by loads);
Bir 2008 (NREL/CP-500-42553, the periodic second-order form).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import eigh

from wtsim.dynamics.structure.components import StructureData

__all__ = ["Topology", "PhysicalModel", "build_topology", "component_damping", "assemble", "mean_aero_loads",
           "aero_load_matrix", "equilibrium", "ROT", "TRANS", "FIXED", "ROTOR", "GEN"]

ROT, TRANS = 0, 1
FIXED, ROTOR, GEN = 0, 1, 2
BLADE_JOINT_DOFS = ("flap_rot", "edge_rot", "flap_trans", "edge_trans", "torsion")
TOWER_JOINT_DOFS = ("fa_rot", "ss_rot", "fa_trans", "ss_trans")
GEN_RING_RADIUS_M = 5.0


@dataclass(eq=False)
class Topology:
    """DOF and point tables of the multibody tree in its reference configuration at azimuth psi0."""

    # DOFs
    kind: np.ndarray          # ROT / TRANS
    axis: np.ndarray          # (n, 3); the generator axis is N s (generator angle = N q_gen)
    point: np.ndarray         # (n, 3) joint location
    parent: np.ndarray        # upstream DOF, -1 = ground
    frame: np.ndarray         # FIXED / ROTOR / GEN
    group: list               # names, e.g. "tower_fa_rot", "flap_rot", "az"
    blade: np.ndarray         # blade index or -1
    joint: np.ndarray         # joint index within the component or -1
    prescribed: np.ndarray    # bool: pitch DOFs
    k_spring: np.ndarray      # diagonal joint spring
    # points
    pt_pos: np.ndarray
    pt_mass: np.ndarray
    pt_body: np.ndarray       # most downstream DOF carrying the point (-1: ground)
    pt_frame: np.ndarray
    pt_blade: np.ndarray
    pt_role: list             # "mass", "load", "tip", "tower_top", "tower_elem"
    pt_elem: np.ndarray       # element index (blade element / tower element) or -1
    # geometry per blade (3, 3): e_r, e_t, e_b, n at psi0
    e_r: np.ndarray
    e_t: np.ndarray
    e_b: np.ndarray
    e_n: np.ndarray
    hub_m: np.ndarray
    gen_centre_m: np.ndarray
    shaft_axis: np.ndarray
    tower_top_m: np.ndarray
    idx: dict = field(default_factory=dict)
    chains: list = field(default_factory=list)
    psi0: float = 0.0
    pitch_rad: float = 0.0
    pt_weightless: np.ndarray | None = None   # points with inertia but no weight (water mass offshore)

    @property
    def n(self) -> int:
        return int(self.kind.size)

    def chain(self, dof: int) -> np.ndarray:
        return self.chains[dof] if dof >= 0 else np.zeros(0, dtype=np.int64)


# ------------------------------------------------------------------ topology
def _rot(axis, ang, v):
    """Rodrigues rotation of v about unit axis by ang."""
    axis = np.asarray(axis, float)
    return v * np.cos(ang) + np.cross(axis, v) * np.sin(ang) + axis * np.dot(axis, v) * (1 - np.cos(ang))


def build_topology(sd: StructureData, pitch_rad: float = 0.0, psi0: float = 0.0) -> Topology:
    """DOFs and mass/load points of the turbine at collective pitch ``pitch_rad`` and azimuth ``psi0``."""
    g, bl, tw, dt, nac = sd.geometry, sd.blade, sd.tower, sd.drivetrain, sd.nacelle
    dof = dict(kind=[], axis=[], point=[], parent=[], frame=[], group=[], blade=[], joint=[],
               prescribed=[], k=[])
    pts = dict(pos=[], mass=[], body=[], frame=[], blade=[], role=[], elem=[])
    idx: dict = {}

    def add_dof(kind, axis, point, parent, frame, group, blade=-1, joint=-1, k=0.0, prescribed=False):
        dof["kind"].append(kind)
        dof["axis"].append(np.asarray(axis, float))
        dof["point"].append(np.asarray(point, float))
        dof["parent"].append(parent)
        dof["frame"].append(frame)
        dof["group"].append(group)
        dof["blade"].append(blade)
        dof["joint"].append(joint)
        dof["k"].append(float(k))
        dof["prescribed"].append(bool(prescribed))
        return len(dof["kind"]) - 1

    def add_pt(pos, mass, body, frame, blade=-1, role="mass", elem=-1):
        pts["pos"].append(np.asarray(pos, float))
        pts["mass"].append(float(mass))
        pts["body"].append(body)
        pts["frame"].append(frame)
        pts["blade"].append(blade)
        pts["role"].append(role)
        pts["elem"].append(elem)

    def add_cluster(c, m, axes_s, body, frame, blade=-1, elem=-1):
        """Mass m at c with second moments S_aa along the orthonormal axes (6-point cluster)."""
        if m <= 0:
            return
        for ax, s_aa in axes_s:
            d = np.sqrt(max(3.0 * s_aa / m, 0.0))
            for sgn in (1.0, -1.0):
                add_pt(c + sgn * d * np.asarray(ax), m / 6.0, body, frame, blade, "mass", elem)

    ex, ey, ez = np.eye(3)
    sub = sd.substructure             # monopile: the tower chain starts at the mudline
    weightless = []
    # ---- tower
    parent = -1
    idx["tower"] = []
    for j, z in enumerate(tw.joint_height_m):
        P = np.array([0.0, 0.0, z])
        Pss = np.array([0.0, 0.0, tw.joint_height_ss_m[j]])
        ks = (tw.k_fa_rot[j], tw.k_ss_rot[j], tw.k_fa_trans[j], tw.k_ss_trans[j])
        axes = (ey, -ex, ex, ey)
        kinds = (ROT, ROT, TRANS, TRANS)
        ids = []
        for name, kd, ax, kk, PP in zip(TOWER_JOINT_DOFS, kinds, axes, ks, (P, Pss, P, Pss)):
            parent = add_dof(kd, ax, PP, parent, FIXED, "tower_" + name, joint=j, k=kk)
            ids.append(parent)
        idx["tower"].append(ids)
        zc, m, J = tw.elem_cg_height_m[j], tw.elem_mass_kg[j], tw.elem_j_span_kg_m2[j]
        d = np.sqrt(J / m) if m > 0 else 0.0
        for sgn in (1.0, -1.0):
            add_pt([0.0, 0.0, zc + sgn * d], m / 2.0, parent, FIXED, role="mass", elem=j)
        if sub is not None and sub.elem_hydro_mass_kg[j] > 0:    # added / enclosed water mass
            mh, zh = sub.elem_hydro_mass_kg[j], sub.elem_hydro_cg_m[j]
            dh = np.sqrt(sub.elem_hydro_j_kg_m2[j] / mh)
            for sgn in (1.0, -1.0):
                weightless.append(len(pts["mass"]))
                add_pt([0.0, 0.0, zh + sgn * dh], mh / 2.0, parent, FIXED, role="mass", elem=j)
        add_pt([0.0, 0.0, zc], 0.0, parent, FIXED, role="tower_elem", elem=j)
    idx["tower"] = np.asarray(idx["tower"], dtype=np.int64)
    top = np.array([0.0, 0.0, tw.top_height_m])
    tower_last = parent
    add_pt(top, nac.yaw_bearing_mass_kg, tower_last, FIXED, role="tower_top")
    # ---- yaw
    if nac.yaw == "spring":
        yaw = add_dof(ROT, ez, top, tower_last, FIXED, "yaw", k=nac.yaw_stiffness_n_m_rad)
        idx["yaw"] = yaw
        nac_body = yaw
    else:
        idx["yaw"] = -1
        nac_body = tower_last
    cm = top + np.asarray(nac.cm_m)
    jz = max(nac.yaw_inertia_kg_m2 - nac.mass_kg * (nac.cm_m[0] ** 2 + nac.cm_m[1] ** 2), 0.0)
    if nac.mass_kg > 0:
        d = np.sqrt(jz / nac.mass_kg)
        for ax in (ex, ey):
            for sgn in (1.0, -1.0):
                add_pt(cm + sgn * d * ax, nac.mass_kg / 4.0, nac_body, FIXED, role="mass")
    # ---- shaft geometry
    tilt = g.shaft_tilt_rad
    s = np.array([np.cos(tilt), 0.0, np.sin(tilt)])
    Q = top + np.array([0.0, 0.0, g.twr2shft_m])
    H = Q + g.overhang_m * s
    G = Q.copy()
    er0 = np.array([-np.sin(tilt), 0.0, np.cos(tilt)])
    ey0 = np.cross(s, er0)
    N = dt.gearbox_ratio
    # ---- drive train
    az = add_dof(ROT, s, H, nac_body, ROTOR, "az")
    idx["az"] = az
    if dt.generator == "free":
        gen = add_dof(ROT, N * s, G, nac_body, GEN, "gen")
        idx["gen"] = gen
        mg = dt.gen_inertia_hss_kg_m2 / GEN_RING_RADIUS_M ** 2
        for kk in range(3):
            ph = 2 * np.pi * kk / 3
            add_pt(G + GEN_RING_RADIUS_M * (np.cos(ph) * er0 + np.sin(ph) * ey0), mg / 3.0, gen, GEN,
                   role="mass")
    else:
        idx["gen"] = -1
    # hub: three-point ring in the rotor plane (J about the shaft = HubIner)
    rh = np.sqrt(dt.hub_inertia_kg_m2 / dt.hub_mass_kg) if dt.hub_mass_kg > 0 else 0.0
    # ---- blades
    beta = g.precone_rad
    e_r, e_t, e_b, e_n = (np.zeros((3, 3)) for _ in range(4))
    idx["pitch"] = np.zeros(3, dtype=np.int64)
    idx["blade"] = np.zeros((3, bl.n_elements - 1, len(BLADE_JOINT_DOFS)), dtype=np.int64)
    for b in range(3):
        psb = psi0 + 2 * np.pi * b / 3
        er = np.cos(psb) * er0 + np.sin(psb) * ey0
        et = np.cross(s, er)
        eb = np.cos(beta) * er + np.sin(beta) * s
        en = np.cos(beta) * s - np.sin(beta) * er
        e_r[b], e_t[b], e_b[b], e_n[b] = er, et, eb, en
        if dt.hub_mass_kg > 0:
            add_pt(H + rh * er, dt.hub_mass_kg / 3.0, az, ROTOR, role="mass")
        root = H + g.hub_radius_m * eb
        pit = add_dof(ROT, -eb, root, az, ROTOR, "pitch", blade=b, prescribed=True)
        idx["pitch"][b] = pit

        def axes_at(th):
            f = np.cos(th) * en + np.sin(th) * et
            c = np.cos(th) * et - np.sin(th) * en
            return f, c

        bodies = [pit]
        parent = pit
        for j, x in enumerate(bl.joint_span_m):
            P = root + x * eb
            Pe = root + bl.joint_span_edge_m[j] * eb
            f, c = axes_at(bl.joint_twist_rad[j] + pitch_rad)
            spec = ((ROT, np.cross(eb, f), bl.k_flap_rot[j], P), (ROT, np.cross(eb, c), bl.k_edge_rot[j], Pe),
                    (TRANS, f, bl.k_flap_trans[j], P), (TRANS, c, bl.k_edge_trans[j], Pe),
                    (ROT, -eb, bl.k_torsion[j], P))
            for jj, (name, (kd, ax, kk, PP)) in enumerate(zip(BLADE_JOINT_DOFS, spec)):
                parent = add_dof(kd, ax, PP, parent, ROTOR, name, blade=b, joint=j, k=kk)
                idx["blade"][b, j, jj] = parent
            bodies.append(parent)
        for e in range(bl.n_elements):
            f, c = axes_at(bl.elem_twist_rad[e] + pitch_rad)
            cgp = root + bl.elem_cg_span_m[e] * eb
            add_cluster(cgp, bl.elem_mass_kg[e], ((eb, bl.elem_j_span_kg_m2[e]), (c, bl.elem_j_edge_kg_m2[e]),
                                                  (f, bl.elem_j_flap_kg_m2[e])), bodies[e], ROTOR, b, e)
            # a load point belongs to the rigid body that spans its position
            body_of_load = int(np.searchsorted(bl.joint_span_m, bl.load_span_m[e], side="right"))
            add_pt(root + bl.load_span_m[e] * eb, 0.0, bodies[body_of_load], ROTOR, b, "load", e)
        add_pt(root + bl.span_m * eb, 0.0, bodies[-1], ROTOR, b, "tip", bl.n_elements - 1)

    topo = Topology(
        kind=np.asarray(dof["kind"], dtype=np.int64), axis=np.asarray(dof["axis"]),
        point=np.asarray(dof["point"]), parent=np.asarray(dof["parent"], dtype=np.int64),
        frame=np.asarray(dof["frame"], dtype=np.int64), group=list(dof["group"]),
        blade=np.asarray(dof["blade"], dtype=np.int64), joint=np.asarray(dof["joint"], dtype=np.int64),
        prescribed=np.asarray(dof["prescribed"], dtype=bool), k_spring=np.asarray(dof["k"]),
        pt_pos=np.asarray(pts["pos"]), pt_mass=np.asarray(pts["mass"]),
        pt_body=np.asarray(pts["body"], dtype=np.int64), pt_frame=np.asarray(pts["frame"], dtype=np.int64),
        pt_blade=np.asarray(pts["blade"], dtype=np.int64), pt_role=list(pts["role"]),
        pt_elem=np.asarray(pts["elem"], dtype=np.int64),
        e_r=e_r, e_t=e_t, e_b=e_b, e_n=e_n, hub_m=H, gen_centre_m=G, shaft_axis=s, tower_top_m=top,
        idx=idx, psi0=float(psi0), pitch_rad=float(pitch_rad))
    chains = []
    for i in range(topo.n):
        c = [i]
        p = topo.parent[i]
        while p >= 0:
            c.append(p)
            p = topo.parent[p]
        chains.append(np.asarray(c[::-1], dtype=np.int64))
    topo.chains = chains
    if sub is not None:
        topo.pt_weightless = np.zeros(len(topo.pt_mass), dtype=bool)
        topo.pt_weightless[np.asarray(weightless, dtype=np.int64)] = True
    return topo


# ------------------------------------------------------------------ kinematics
def _frame_motion(topo: Topology, omega: float, N: float):
    """Per point: angular velocity vector and centre of its frame."""
    w = np.zeros((len(topo.pt_mass), 3))
    c = np.zeros((len(topo.pt_mass), 3))
    rot = topo.pt_frame == ROTOR
    gen = topo.pt_frame == GEN
    w[rot] = omega * topo.shaft_axis
    c[rot] = topo.hub_m
    w[gen] = N * omega * topo.shaft_axis
    c[gen] = topo.gen_centre_m
    return w, c


def point_kinematics(topo: Topology, omega: float, N: float, points=None):
    """a, b = da/dt, db/dt (P, 3, n) of the given points (all by default), and r0'' (P, 3)."""
    pts = np.arange(len(topo.pt_mass)) if points is None else np.asarray(points)
    n = topo.n
    w_all, c_all = _frame_motion(topo, omega, N)
    A = np.zeros((len(pts), 3, n))
    Bv = np.zeros_like(A)
    Bd = np.zeros_like(A)
    acc0 = np.zeros((len(pts), 3))
    for row, k in enumerate(pts):
        chain = topo.chain(topo.pt_body[k])
        if chain.size == 0:
            continue
        r = topo.pt_pos[k]
        w, c = w_all[k], c_all[k]
        v0 = np.cross(w, r - c)
        a0 = np.cross(w, v0)
        acc0[row] = a0
        ax = topo.axis[chain]
        rot = topo.kind[chain] == ROT
        a = np.where(rot[:, None], np.cross(ax, r - topo.point[chain]), ax)
        moving = topo.frame[chain] == topo.pt_frame[k]
        moving &= topo.pt_frame[k] != FIXED
        b = np.zeros_like(a)
        bd = np.zeros_like(a)
        if np.any(moving):
            b[moving] = np.cross(w, a[moving])
            bd[moving] = np.cross(w, b[moving])
        fixed_rot = (topo.frame[chain] == FIXED) & rot & (topo.pt_frame[k] != FIXED)
        if np.any(fixed_rot):
            b[fixed_rot] = np.cross(ax[fixed_rot], v0)
            bd[fixed_rot] = np.cross(ax[fixed_rot], a0)
        A[row][:, chain] = a.T
        Bv[row][:, chain] = b.T
        Bd[row][:, chain] = bd.T
    return A, Bv, Bd, acc0


# ------------------------------------------------------------------ model
@dataclass(eq=False)
class PhysicalModel:
    """Linear model in the physical (rotating-blade) coordinates at azimuth psi0.

    ``M q'' + C q' + K q = B (v - vbar)`` around the equilibrium, free DOFs only
    (prescribed pitch DOFs removed: their deviation is an input through ``B``).
    Outputs ``y - ybar = Cq q + Cv q' + Ca q'' + D (v - vbar)``.
    """

    topo: Topology
    free: np.ndarray              # indices of the free DOFs in the topology
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    B: np.ndarray
    Qbar: np.ndarray              # mean generalised loads (free DOFs)
    Cq: np.ndarray
    Cv: np.ndarray
    Ca: np.ndarray
    D: np.ndarray
    dof_group: list
    dof_blade: np.ndarray         # blade index (-1 fixed frame) of each free DOF
    dof_slot: np.ndarray          # index within the blade (identical for the 3 blades) or -1
    input_names: list
    input_blade: np.ndarray
    input_slot: np.ndarray
    output_names: list
    output_blade: np.ndarray
    output_slot: np.ndarray
    omega: float
    pitch_rad: float
    psi0: float
    gearbox_ratio: float
    K_elastic: np.ndarray
    layout: dict = field(default_factory=dict)


def _geometric_stiffness(topo, A, forces, grav, aero=None, moments=None):
    """Geometric stiffness and mean generalised loads Qbar.

    ``forces``: d'Alembert (centrifugal) forces of the points (they follow from the
    kinematics); ``grav``: weights (dead loads in the inertial frame; their stiffness is
    kept for pairs of fixed-frame DOFs only -- for the blade DOFs it is periodic in the
    azimuth and ignored, the report's "parametric excitation"; their mean loads are kept for
    all DOFs, the multi-blade transform turns the 1P blade weight into a constant);
    ``aero``: aerodynamic forces, dead in the hub frame: they follow the rotations of the
    tower, yaw and rotor-azimuth DOFs (the BEM works in the rotor frame) but not the blade's
    own DOFs, which gives K_ij = -F.c_ij - f_j (e_j x F).a_i (f_j = 1 for the followed DOFs),
    non-symmetric; ``moments``: point torques (mean loads only)."""
    n = topo.n
    Kg = np.zeros((n, n))
    Q = np.zeros(n)
    fixed = topo.frame == FIXED
    follow = (topo.blade < 0)                  # tower, yaw, azimuth, generator
    for k in range(len(topo.pt_mass)):
        chain = topo.chain(topo.pt_body[k])
        if chain.size == 0:
            continue
        F = forces[k]
        Fg = grav[k]
        Fa = aero[k] if aero is not None else np.zeros(3)
        has_f = np.any(F != 0.0)
        has_g = np.any(Fg != 0.0)
        has_a = np.any(Fa != 0.0)
        if not (has_f or has_g or has_a):
            continue
        ak = A[k][:, chain].T                      # (L, 3)
        ax = topo.axis[chain] * (topo.kind[chain] == ROT)[:, None]
        if has_f:
            Q[chain] += ak @ F
            W = np.cross(ax, F)
            U = np.triu(W @ ak.T)
            Kg[np.ix_(chain, chain)] += U + U.T - np.diag(np.diag(U))
        if has_a:
            Q[chain] += ak @ Fa
            W = np.cross(ax, Fa)
            U = np.triu(W @ ak.T)
            fol = follow[chain].astype(float)
            Kg[np.ix_(chain, chain)] += U + U.T - np.diag(np.diag(U)) - (ak @ W.T) * fol[None, :]
        if has_g:
            Q[chain] += ak @ Fg
            fx = fixed[chain]
            cf = chain[fx]
            W = np.cross(ax[fx], Fg)
            U = np.triu(W @ ak[fx].T)
            Kg[np.ix_(cf, cf)] += U + U.T - np.diag(np.diag(U))
    if moments is not None:
        for k, tau in moments.items():
            chain = topo.chain(topo.pt_body[k])
            rot = topo.kind[chain] == ROT
            Q[chain[rot]] += topo.axis[chain[rot]] @ tau
    return Kg, Q


# ------------------------------------------------------------------ component damping
ZETA_CAP = 0.2


def _family_damping(freqs, fam, refs):
    """zeta per mode: deck values for the first modes of a family, then stiffness-proportional."""
    zeta = np.zeros(freqs.size)
    count = {}
    last = {}
    for i in np.argsort(freqs):
        f = fam[i]
        k = count.get(f, 0)
        vals = refs.get(f, refs.get("default"))
        if k < len(vals):
            zeta[i] = vals[k]
            last[f] = (vals[k], freqs[i])
        else:
            z0, f0 = last.get(f, (vals[-1], freqs[i]))
            zeta[i] = min(z0 * freqs[i] / f0, ZETA_CAP)
        count[f] = k + 1
    return zeta


def component_damping(sd: StructureData) -> dict:
    """Structural damping matrices of the clamped blade (joint DOFs of one blade) and of the
    clamped tower without top mass (tower joint DOFs), from the deck's modal damping ratios
    (see :mod:`.components`): C = M Phi diag(2 zeta_k omega_k) Phi^T M."""
    topo = build_topology(sd, 0.0, 0.0)
    out = {}
    A, _, _, _ = point_kinematics(topo, 0.0, sd.drivetrain.gearbox_ratio)
    for comp in ("blade", "tower"):
        if comp == "blade":
            ids = topo.idx["blade"][0].ravel()
            sel = np.flatnonzero(topo.pt_blade == 0)
            grp = [topo.group[i] for i in ids]
            fam = np.array(["flap" if g.startswith("flap") else "edge" if g.startswith("edge") else "torsion"
                            for g in grp])
            refs = {"flap": list(sd.blade.zeta_flap), "edge": [sd.blade.zeta_edge],
                    "torsion": [sd.blade.zeta_edge]}
        else:
            ids = topo.idx["tower"].ravel()
            sel = np.array([k for k in range(len(topo.pt_mass))
                            if topo.pt_body[k] >= 0 and topo.frame[topo.pt_body[k]] == 0
                            and topo.group[topo.pt_body[k]].startswith("tower")
                            and topo.pt_role[k] == "mass"], dtype=np.int64)
            grp = [topo.group[i] for i in ids]
            fam = np.array(["fa" if "_fa_" in g else "ss" for g in grp])
            refs = {"fa": list(sd.tower.zeta_fa), "ss": list(sd.tower.zeta_ss)}
        a = A[sel][:, :, ids].reshape(-1, ids.size)
        m3 = np.repeat(topo.pt_mass[sel], 3)
        M = a.T @ (m3[:, None] * a)
        K = np.diag(topo.k_spring[ids])
        w2, phi = eigh(K, M)
        w = np.sqrt(np.maximum(w2, 0.0))
        energy = (K.diagonal()[:, None] * phi ** 2)
        fams = sorted(set(fam))
        shares = np.array([energy[fam == f].sum(axis=0) for f in fams])
        mode_fam = np.array([fams[i] for i in np.argmax(shares, axis=0)])
        zeta = _family_damping(w, mode_fam, refs)
        Mp = M @ phi
        out[comp] = Mp @ np.diag(2 * zeta * w) @ Mp.T
        out[comp + "_freq_hz"] = w / (2 * np.pi)
        out[comp + "_zeta"] = zeta
        out[comp + "_family"] = mode_fam
    return out


def assemble(sd: StructureData, omega: float = 0.0, pitch_rad: float = 0.0, psi0: float = 0.0,
             loads: dict | None = None, damping: dict | None = None,
             torque_source: str = "elements", topo: Topology | None = None) -> PhysicalModel:
    """Assemble the linear model at rotor speed ``omega`` [rad/s], collective pitch and azimuth ``psi0``.

    ``loads``: mean aerodynamic element loads per unit span of one blade (all blades
    alike): ``{"normal": (N,), "lead": (N,), "moment": (N,)}`` [N/m, N/m, N m/m]
    (None: no aerodynamic load).  ``damping``: structural damping matrices of the
    components from :func:`component_damping`
    (computed if None).  ``torque_source``: ``"elements"`` (rotor torque from the
    element lead forces) or ``"input"`` (from the ``aero_torque_n_m`` input; the
    lead forces then load the blades only).
    """
    topo = build_topology(sd, pitch_rad, psi0) if topo is None else topo
    n = topo.n
    bl, dt = sd.blade, sd.drivetrain
    N = dt.gearbox_ratio
    nb = bl.n_elements
    A, Bv, Bd, acc0 = point_kinematics(topo, omega, N)
    m = topo.pt_mass
    m3 = np.repeat(m, 3)
    A2 = A.transpose(0, 1, 2).reshape(-1, n)
    Bv2 = Bv.reshape(-1, n)
    Bd2 = Bd.reshape(-1, n)
    M = A2.T @ (m3[:, None] * A2)
    G = A2.T @ (m3[:, None] * Bv2) - Bv2.T @ (m3[:, None] * A2)
    K_in = A2.T @ (m3[:, None] * Bd2)
    # ---- mean loads on the points
    forces = -m[:, None] * acc0
    aero = np.zeros_like(forces)
    grav = np.zeros_like(forces)
    grav[:, 2] = -sd.geometry.gravity_m_s2 * m
    if topo.pt_weightless is not None:
        grav[topo.pt_weightless, 2] = 0.0
    moments = {}
    load_pts = {}
    for k, role in enumerate(topo.pt_role):
        if role == "load":
            load_pts[(topo.pt_blade[k], topo.pt_elem[k])] = k
    if loads is not None:
        fn = np.asarray(loads.get("normal", np.zeros(nb)), float)
        fl = np.asarray(loads.get("lead", np.zeros(nb)), float)
        mm = np.asarray(loads.get("moment", np.zeros(nb)), float)
        w = bl.load_width_m
        for (b, e), k in load_pts.items():
            aero[k] += w[e] * (fn[e] * topo.e_n[b] + fl[e] * topo.e_t[b])
            if mm[e] != 0.0:
                moments[k] = w[e] * mm[e] * (-topo.e_b[b])
    Kg, Q = _geometric_stiffness(topo, A, forces, grav, aero, moments)
    # ---- springs and damping
    Ke = np.diag(topo.k_spring.copy())
    az, gen, yaw = topo.idx["az"], topo.idx["gen"], topo.idx["yaw"]
    ks, cs = dt.shaft_stiffness_n_m_rad, dt.shaft_damping_n_m_s_rad
    Cs = np.zeros((n, n))
    if gen >= 0:
        Ke[np.ix_([az, gen], [az, gen])] += ks * np.array([[1.0, -1.0], [-1.0, 1.0]])
        Cs[np.ix_([az, gen], [az, gen])] += cs * np.array([[1.0, -1.0], [-1.0, 1.0]])
    else:
        Ke[az, az] += ks
        Cs[az, az] += cs
    if yaw >= 0:
        Cs[yaw, yaw] += sd.nacelle.yaw_damping_n_m_s_rad
    if damping is None:
        damping = component_damping(sd)
    tw_ids = topo.idx["tower"].ravel()
    Cs[np.ix_(tw_ids, tw_ids)] += damping["tower"]
    for b in range(3):
        ids = topo.idx["blade"][b].ravel()
        Cs[np.ix_(ids, ids)] += damping["blade"]
    K = Ke + K_in + Kg
    C = Cs + G
    # ---- inputs (physical, per unit span for the element loads)
    in_names, in_blade, in_slot = [], [], []
    cols = []

    def add_in(name, col, blade=-1, slot=-1):
        in_names.append(name)
        in_blade.append(blade)
        in_slot.append(slot)
        cols.append(col)

    w = bl.load_width_m
    for kind_name in ("normal", "lead", "moment"):
        for b in range(3):
            for e in range(nb):
                k = load_pts[(b, e)]
                chain = topo.chain(topo.pt_body[k])
                col = np.zeros(n)
                if kind_name == "moment":
                    rot = topo.kind[chain] == ROT
                    col[chain[rot]] = w[e] * (topo.axis[chain[rot]] @ (-topo.e_b[b]))
                else:
                    u = topo.e_n[b] if kind_name == "normal" else topo.e_t[b]
                    col[chain] = w[e] * (A[k][:, chain].T @ u)
                    if torque_source == "input":
                        col[az] = 0.0
                        if gen >= 0:
                            col[gen] = 0.0
                add_in(f"elem_{kind_name}", col, b, e)
    pit = topo.idx["pitch"]
    for b in range(3):
        add_in("pitch", -K[:, pit[b]], b, 0)
    col = np.zeros(n)
    if gen >= 0:
        col[gen] = -N          # HSS torque against the generator rotation (angle N q_gen)
    add_in("hss_torque", col)
    col = np.zeros(n)
    if torque_source == "input":
        col[az] = 1.0
    add_in("aero_torque", col)
    # horizontal forces at the tower element centres (tower aerodynamic drag; hydrodynamics)
    telem = {int(topo.pt_elem[k]): k for k, r in enumerate(topo.pt_role) if r == "tower_elem"}
    for kind_name, u in (("tower_elem_force_fa", np.array([1.0, 0.0, 0.0])),
                         ("tower_elem_force_ss", np.array([0.0, 1.0, 0.0]))):
        for e in range(sd.tower.n_elements - 2):
            k = telem[e]
            chain = topo.chain(topo.pt_body[k])
            col = np.zeros(n)
            col[chain] = A[k][:, chain].T @ u
            add_in(kind_name, col, -1, e)
    Bphys = np.stack(cols, axis=1)
    free = np.flatnonzero(~topo.prescribed)
    # ---- outputs
    out = _outputs(topo, sd, omega, A, Bv, Bd, free, in_names, in_blade, in_slot, Ke)
    dof_blade = topo.blade[free]
    # slot: position of the DOF within its blade (identical ordering for the 3 blades)
    slot = -np.ones(free.size, dtype=np.int64)
    for b in range(3):
        sel = np.flatnonzero(dof_blade == b)
        slot[sel] = np.arange(sel.size)
    return PhysicalModel(
        topo=topo, free=free, M=M[np.ix_(free, free)], C=C[np.ix_(free, free)], K=K[np.ix_(free, free)],
        B=Bphys[free], Qbar=Q[free], Cq=out["Cq"], Cv=out["Cv"], Ca=out["Ca"], D=out["D"],
        dof_group=[topo.group[i] for i in free], dof_blade=dof_blade, dof_slot=slot,
        input_names=in_names, input_blade=np.asarray(in_blade), input_slot=np.asarray(in_slot),
        output_names=out["names"], output_blade=np.asarray(out["blade"]), output_slot=np.asarray(out["slot"]),
        omega=float(omega), pitch_rad=float(pitch_rad), psi0=float(psi0), gearbox_ratio=float(N),
        K_elastic=Ke[np.ix_(free, free)], layout=out["layout"])


def _outputs(topo, sd, omega, A, Bv, Bd, free, in_names, in_blade, in_slot, Ke):
    """Output rows over (q, q', q'', v) in the free DOFs (physical coordinates)."""
    n = topo.n
    nb = sd.blade.n_elements
    rows = []   # (name, blade, slot, cq, cv, ca, d)
    n_in = len(in_names)
    az, gen, yaw = topo.idx["az"], topo.idx["gen"], topo.idx["yaw"]
    excl = np.ones(n)
    excl[az] = 0.0
    if gen >= 0:
        excl[gen] = 0.0
    pit = topo.idx["pitch"]

    def zero():
        return np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n_in)

    def point_rows(k, u, deriv, mask=None):
        cq, cv, ca, d = zero()
        a = A[k].T @ u
        b = Bv[k].T @ u
        bd = Bd[k].T @ u
        if mask is not None:
            a, b, bd = a * mask, b * mask, bd * mask
        if deriv == 0:
            cq += a
        elif deriv == 1:
            cv += a
            cq += b
        else:
            ca += a
            cv += 2 * b
            cq += bd
        return cq, cv, ca, d

    pts_by = {}
    for k, role in enumerate(topo.pt_role):
        pts_by.setdefault((role, topo.pt_blade[k], topo.pt_elem[k]), k)
    layout = {}

    def add(name, r, blade=-1, slot=-1):
        rows.append((name, blade, slot) + tuple(r))

    def blade_rotation_row(k, b, u):
        """The rotation of the body of point k about u, summed over blade b's free joints."""
        cq, cv, ca, d = zero()
        chain = topo.chain(topo.pt_body[k])
        rot = (topo.kind[chain] == ROT) & (topo.blade[chain] == b) & ~topo.prescribed[chain]
        cq[chain[rot]] = topo.axis[chain[rot]] @ u
        return cq, cv, ca, d

    blade_mask = (topo.blade >= 0).astype(float)
    for name in ("elem_normal_speed", "elem_lead_speed", "elem_setting_angle"):
        for b in range(3):
            for e in range(nb):
                k = pts_by[("load", b, e)]
                if name == "elem_normal_speed":
                    r = point_rows(k, topo.e_n[b], 1, excl)
                elif name == "elem_lead_speed":
                    r = point_rows(k, topo.e_t[b], 1, excl)
                else:                                        # elastic torsion + pitch
                    r = blade_rotation_row(k, b, -topo.e_b[b])
                    j = [i for i in range(n_in) if in_names[i] == "pitch" and in_blade[i] == b][0]
                    r[3][j] = 1.0
                add(name, r, b, e)
    # elastic cone of the element's bar: its rotation towards e_n (about e_b x e_n = -e_t), the
    # blade DOFs only (the tower-top tilt is a fraction of a degree, the yaw reaches the BEM as
    # the yaw error); the BEM tilts the element's normal flow and thrust by precone + this angle
    for b in range(3):
        for e in range(nb):
            add("elem_cone_angle", blade_rotation_row(pts_by[("load", b, e)], b, -topo.e_t[b]), b, e)
    # tip deflections (blade DOFs only), OpenFAST OoPDefl (xc) and IPDefl (yc = -e_t)
    for b in range(3):
        k = pts_by[("tip", b, nb - 1)]
        add("blade_tip_oop", point_rows(k, topo.e_n[b], 0, blade_mask), b, 0)
    for b in range(3):
        k = pts_by[("tip", b, nb - 1)]
        add("blade_tip_ip", point_rows(k, -topo.e_t[b], 0, blade_mask), b, 0)
    # root moments from the springs of joint 1: M = sum k q e + (S/2) e_b x sum k q e_t
    S = sd.blade.span_m / (nb - 1)
    for comp, u_fun in (("blade_root_myc", lambda b: -topo.e_t[b]), ("blade_root_mxc", lambda b: topo.e_n[b])):
        for b in range(3):
            cq, cv, ca, d = zero()
            u = u_fun(b)
            ids = topo.idx["blade"][b, 0]
            lever = (topo.point[ids[0]] - (topo.hub_m + sd.geometry.hub_radius_m * topo.e_b[b]))
            for i in ids:
                if topo.kind[i] == ROT:
                    cq[i] += topo.k_spring[i] * (topo.axis[i] @ u)
                else:
                    cq[i] += topo.k_spring[i] * (np.cross(lever, topo.axis[i]) @ u)
            add(comp, (cq, cv, ca, d), b, 0)
    # fixed-frame outputs
    cq, cv, ca, d = zero()
    cv[az] = 1.0
    add("rotor_speed", (cq, cv, ca, d))
    cq, cv, ca, d = zero()
    if gen >= 0:
        cv[gen] = sd.drivetrain.gearbox_ratio
    add("gen_speed", (cq, cv, ca, d))
    cq, cv, ca, d = zero()
    ks, cs = sd.drivetrain.shaft_stiffness_n_m_rad, sd.drivetrain.shaft_damping_n_m_s_rad
    cq[az], cv[az] = ks, cs
    if gen >= 0:
        cq[gen], cv[gen] = -ks, -cs
    add("lss_torque", (cq, cv, ca, d))
    ktop = pts_by[("tower_top", -1, -1)]
    ex, ey, ez = np.eye(3)
    add("tower_top_disp_fa", point_rows(ktop, ex, 0))
    add("tower_top_disp_ss", point_rows(ktop, ey, 0))
    add("tower_top_acc_fa", point_rows(ktop, ex, 2))
    add("tower_top_acc_ss", point_rows(ktop, ey, 2))
    St = sd.tower.length_m / (sd.tower.n_elements - 2)
    sub = sd.substructure
    bases = [("tower_base", 0, sd.tower.base_height_m)]
    if sub is not None:     # tower base at the flange (TwrBsMyt), the pile's reaction at the mudline
        bases = [("tower_base", sub.i_first_tower_joint, sub.tower_base_elevation_m),
                 ("mudline", 0, sd.tower.base_height_m)]
    for prefix, jt, z0 in bases:
        for comp, u in ((prefix + "_my", ey), (prefix + "_mx", ex)):
            cq, cv, ca, d = zero()
            ids = topo.idx["tower"][jt]
            lever = topo.point[ids[0]] - np.array([0.0, 0.0, z0])
            for i in ids:
                if topo.kind[i] == ROT:
                    cq[i] += topo.k_spring[i] * (topo.axis[i] @ u)
                else:
                    cq[i] += topo.k_spring[i] * (np.cross(lever, topo.axis[i]) @ u)
            add(comp, (cq, cv, ca, d))
    cq, cv, ca, d = zero()
    if yaw >= 0:
        cq[yaw] = 1.0
    add("yaw_angle", (cq, cv, ca, d))
    cq, cv, ca, d = zero()
    if yaw >= 0:
        cv[yaw] = 1.0
    add("yaw_rate", (cq, cv, ca, d))
    nt = sd.tower.n_elements - 2
    for name, u, der in (("tower_elem_speed_fa", ex, 1), ("tower_elem_speed_ss", ey, 1),
                         ("tower_elem_acc_fa", ex, 2), ("tower_elem_acc_ss", ey, 2)):
        for e in range(nt):
            add(name, point_rows(pts_by[("tower_elem", -1, e)], u, der), -1, e)
    names = [r[0] for r in rows]
    blade = [r[1] for r in rows]
    slot = [r[2] for r in rows]
    Cq = np.array([r[3][free] for r in rows])
    Cv = np.array([r[4][free] for r in rows])
    Ca = np.array([r[5][free] for r in rows])
    D = np.array([r[6] for r in rows])
    layout["St"] = St
    return dict(names=names, blade=blade, slot=slot, Cq=Cq, Cv=Cv, Ca=Ca, D=D, layout=layout)


# ------------------------------------------------------------------ equilibrium
def mean_aero_loads(turbine, wind_m_s: float, omega: float, pitch_rad: float, n_elements: int = 14,
                    aero=None, layout: str = "structural", load_map=None) -> dict:
    """Mean element loads of one blade at (wind, rotor speed, pitch) from the steady BEM, on the
    structural element layout (``n_elements``).

    Uses :class:`wtsim.dynamics.aero.bem_block.BEMAero` (quasi-steady induction, no tilt, no
    skew): the axisymmetric equilibrium BEM of eq. 4.15.  ``layout``: where the BEM evaluates
    the blade ("structural": on the structural elements; "aerodyn_nodes": on the deck's
    AeroDyn nodes, the loads then mapped onto the elements as on line, see
    :mod:`wtsim.dynamics.aero.blade_map`).  ``aero``: an already built block of that layout and
    ``load_map`` its (n_elements x n_nodes) load matrix (for speed)."""
    from wtsim.dynamics.aero.bem_block import BEMAero

    if aero is None:
        aero = BEMAero.from_turbine(turbine, n_elements=n_elements, dynamic_inflow=False, curvature=True,
                                    oblique_model="none", tilt_rad=0.0, layout=layout)
    u = aero.input_vector(max(float(wind_m_s), 0.0), max(float(omega), 0.0), float(pitch_rad))
    o = aero.evaluate(u)
    n = aero.params.n_elements
    out = {k: np.asarray(o[name][:n], float) for k, name in
           (("normal", "elem_normal_force_n_m"), ("lead", "elem_lead_force_n_m"), ("moment", "elem_pitch_moment_n"))}
    if layout != "structural":
        if load_map is None:
            load_map = aero_load_matrix(turbine, n_elements, layout)
        out = {k: load_map @ v for k, v in out.items()}
    return out | {"thrust": float(o["aero_thrust_n"]), "torque": float(o["aero_torque_n_m"])}


def aero_load_matrix(turbine, n_elements: int, layout: str) -> np.ndarray:
    """(n_elements x n_nodes) map of per-unit-span loads from the BEM's ``layout`` onto the
    structural elements (:func:`wtsim.dynamics.aero.blade_map.load_matrix`)."""
    from wtsim.dynamics.aero.blade_map import load_matrix, turbine_layouts

    return load_matrix(*turbine_layouts(turbine, n_elements, layout))


def equilibrium(nr) -> np.ndarray:
    """Mean deflection of a fixed-frame model (:class:`.mbc.FixedFrameModel`) under its mean loads.

    Static fixed-frame equations K_nr qbar = Qbar_nr with the generator held by its
    torque (the generator DOF fixed: the shaft carries the mean rotor torque, the
    generator reaction torque equals it divided by the gearbox ratio)."""
    n = nr.K.shape[0]
    keep = np.ones(n, dtype=bool)
    if nr.i_gen >= 0:
        keep[nr.i_gen] = False
    q = np.zeros(n)
    q[keep] = np.linalg.solve(nr.K[np.ix_(keep, keep)], nr.Qbar[keep])
    return q

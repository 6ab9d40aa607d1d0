"""Model-order reduction, modal analysis with mode names, state space and ZOH discretisation.

Report section 4.1.4, "Reduction of the model order" and "Scheme for non-linear
simulation" (eqs. 4.21-4.22).

Craig-Bampton reduction (Hurty 1965, Craig & Bampton 1968): a component is
represented by its interface (boundary) motion plus a truncated set of
fixed-interface normal modes.  The blade DOFs of :mod:`.assembly` are joint
(relative) coordinates: they describe the blade's deformation relative to its
flange, while the flange's motion is carried by the upstream DOFs (hub, shaft,
nacelle, tower).  The constraint modes of Craig-Bampton -- the blade moved
rigidly with its interface -- are therefore exactly the upstream coordinates,
and the reduction keeps all of them and replaces each blade's 5 (N - 1) joint
DOFs by the first ``n_blade_modes`` fixed-interface (root-clamped) modes of the
rotating blade at a reference working point (rated speed, fine pitch;
centrifugal stiffening and softening included); all three blades share the
basis, so the multi-blade transform commutes with the reduction.  The tower
(clamped base, interface with the nacelle at its top) is reduced with the
classical Craig-Bampton basis: its 4 constraint modes (static shapes for unit
fore-aft / side-side translation and rotation of the top) plus
``n_tower_modes - 4`` fixed-interface modes (:func:`tower_craig_bampton`); the
yaw, drive-train and rotor coordinates stay physical.  One common basis is used for the whole
working-point set, so the state vectors of neighbouring working points have
the same meaning, which the state re-initialisation of eq. 4.24 requires.
Default 6 blade modes and 6 tower modes: 250 physical DOFs (about 500
first-order states) -> 27 DOFs (53 states), all coupled frequencies below 5 Hz
within 0.3 % of the complete model (tested), the report's "600 -> 100 states
without loss below 5 Hz".

State space (eqs. 4.10-4.12 in fixed-frame coordinates): the drive-train
coordinates (q_az, q_gen) are replaced by the shaft twist q_tw = q_az - q_gen
and q_gen; with a free generator q_gen is cyclic (no stiffness acts on it), so
its position is no state and only its rate (the rotor-speed deviation of the
rigid rotor) is kept -- the rank deficiency that eq. 4.23 resolves with the
controlled outputs.  x = [q (without q_gen); q'],
A = [[0, S], [-M^-1 K, -M^-1 C]], B = [0; M^-1 B]; outputs with the
accelerations eliminated through the equations of motion (eq. 4.6).

Zero-order-hold discretisation (eq. 4.22): F = exp(A dt),
Gamma = int_0^dt exp(A tau) dtau B, both from one matrix exponential of the
augmented matrix [[A, B], [0, 0]] dt (Van Loan 1978).

Modal analysis: eigenvalues lambda of A; natural frequency |lambda|/2 pi and
damping ratio -Re(lambda)/|lambda| (as OpenFAST's Campbell post-processing).
Mode names from the strain energy of the mode (averaged over the rotor
revolution: collective coordinates weigh 3, cyclic ones 3/2) in the DOF
families tower fore-aft / side-side, yaw, drive train, and blade flap / edge /
torsion in collective, cosine and sine multi-blade coordinates; the cosine
("blade 1 against blades 2 and 3") and sine ("blade 2 against blade 3")
patterns are named after the nacelle motion they couple with, as Jonkman 2009
Table 9-1: flap cosine = "pitch", flap sine = "yaw", edge sine = "pitch", edge
cosine = "yaw".  A mode with more than 25 % of its energy in the shaft twist is
a drive-train mode.

References: Craig & Bampton, AIAA J. 6 (1968); Hurty, AIAA J. 3 (1965); Van
Loan, IEEE TAC 23 (1978); OpenFAST ElastoDyn ``Coeff`` (component damping);
Jonkman et al. 2009 Table 9-1 (mode names).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import eigh, expm

from wtsim.dynamics.structure.assembly import ROT, point_kinematics

__all__ = ["component_modes", "ReductionBasis", "reduction_basis", "reduce_model",
           "StateSpace", "state_space", "discretise_zoh", "modal_analysis", "name_modes"]


# ------------------------------------------------------------------ reduction
@dataclass(eq=False)
class ReductionBasis:
    blade: np.ndarray            # (5 (N-1), n_blade_modes) joint coordinates of one blade
    tower: np.ndarray            # (4 (M-2), n_tower_modes)
    blade_freq_hz: np.ndarray
    tower_freq_hz: np.ndarray
    reference: dict = field(default_factory=dict)


def component_modes(pm, which: str, n_modes: int):
    """Fixed-interface modes of the blade (blade 1 block of a physical model): (modes, Hz)."""
    if which != "blade":
        return tower_craig_bampton(pm, n_modes)
    ids = np.flatnonzero(pm.dof_blade == 0)
    M = pm.M[np.ix_(ids, ids)]
    K = pm.K[np.ix_(ids, ids)]
    K = 0.5 * (K + K.T)
    w2, phi = eigh(K, 0.5 * (M + M.T))
    n = min(int(n_modes), ids.size)
    return phi[:, :n], np.sqrt(np.maximum(w2[:n], 0.0)) / (2 * np.pi)


def tower_craig_bampton(pm, n_modes: int):
    """Craig-Bampton basis of the tower: the 4 constraint modes of the tower-top interface
    (static shapes for unit fore-aft / side-side translation and rotation of the top) and
    ``n_modes - 4`` fixed-interface modes (base and top clamped) of the tower alone, returned as
    the Ritz modes of the tower with the nacelle and rotor attached rigidly (same subspace,
    mass-orthonormal coordinates): (modes, Hz)."""
    topo = pm.topo
    ids = np.array([i for i, g in enumerate(pm.dof_group) if g.startswith("tower")], dtype=np.int64)
    full_ids = pm.free[ids]
    top = [k for k, r in enumerate(topo.pt_role) if r == "tower_top"][0]
    twr = [k for k in range(len(topo.pt_mass)) if topo.pt_role[k] == "mass" and topo.pt_body[k] >= 0
           and topo.group[topo.pt_body[k]].startswith("tower")]
    A, _, _, _ = point_kinematics(topo, 0.0, 1.0, points=[top] + twr)
    T = np.zeros((4, ids.size))
    T[0] = A[0, 0, full_ids]
    T[1] = A[0, 1, full_ids]
    rot = topo.kind[full_ids] == ROT
    T[2] = np.where(rot, topo.axis[full_ids, 0], 0.0)
    T[3] = np.where(rot, topo.axis[full_ids, 1], 0.0)
    a = A[1:][:, :, full_ids].reshape(-1, ids.size)
    m3 = np.repeat(topo.pt_mass[twr], 3)
    Mt = a.T @ (m3[:, None] * a)
    K = pm.K[np.ix_(ids, ids)]
    K = 0.5 * (K + K.T)
    Ki_Tt = np.linalg.solve(K, T.T)
    Psi_c = Ki_Tt @ np.linalg.inv(T @ Ki_Tt)
    nf = max(int(n_modes) - 4, 0)
    basis = Psi_c
    if nf > 0:
        _, _, vt = np.linalg.svd(T)
        Nul = vt[4:].T
        w2, ph = eigh(Nul.T @ K @ Nul, Nul.T @ Mt @ Nul)
        basis = np.hstack([Psi_c, Nul @ ph[:, :nf]])
    M = pm.M[np.ix_(ids, ids)]
    M = 0.5 * (M + M.T)
    w2, ph = eigh(basis.T @ K @ basis, basis.T @ M @ basis)
    modes = basis @ ph
    return modes, np.sqrt(np.maximum(w2, 0.0)) / (2 * np.pi)


def reduction_basis(blade_model, tower_model, n_blade_modes: int = 6, n_tower_modes: int = 6) -> ReductionBasis:
    """Common Craig-Bampton basis: blade modes from ``blade_model`` (a rotating reference working
    point), tower modes from ``tower_model`` (usually parked)."""
    pb, fb = component_modes(blade_model, "blade", n_blade_modes)
    pt, ft = tower_craig_bampton(tower_model, n_tower_modes)
    # fix the sign of each mode (largest entry positive) so that bases are reproducible
    for p in (pb, pt):
        for j in range(p.shape[1]):
            if p[np.argmax(np.abs(p[:, j])), j] < 0:
                p[:, j] *= -1
    return ReductionBasis(pb, pt, fb, ft, dict(blade_omega=blade_model.omega, blade_pitch=blade_model.pitch_rad))


def reduce_model(pm, basis: ReductionBasis):
    """Galerkin projection q = Psi eta of a physical model on the basis (block diagonal:
    tower modes, physical yaw/drive-train DOFs, the same blade modes for each blade)."""
    n = pm.M.shape[0]
    groups = pm.dof_group
    tower = [i for i, g in enumerate(groups) if g.startswith("tower")]
    other = [i for i, g in enumerate(groups) if not g.startswith("tower") and pm.dof_blade[i] < 0]
    nt, nb = basis.tower.shape[1], basis.blade.shape[1]
    cols = nt + len(other) + 3 * nb
    Psi = np.zeros((n, cols))
    Psi[np.ix_(tower, range(nt))] = basis.tower
    new_group = [f"tower_mode{k + 1}" for k in range(nt)]
    new_blade = [-1] * nt
    new_slot = [-1] * nt
    c = nt
    for i in other:
        Psi[i, c] = 1.0
        new_group.append(groups[i])
        new_blade.append(-1)
        new_slot.append(-1)
        c += 1
    for b in range(3):
        ids = np.flatnonzero(pm.dof_blade == b)
        Psi[np.ix_(ids, range(c, c + nb))] = basis.blade
        new_group += [f"blade_mode{k + 1}" for k in range(nb)]
        new_blade += [b] * nb
        new_slot += list(range(nb))
        c += nb
    P = Psi
    red = dataclasses.replace(
        pm, M=P.T @ pm.M @ P, C=P.T @ pm.C @ P, K=P.T @ pm.K @ P, B=P.T @ pm.B, Qbar=P.T @ pm.Qbar,
        Cq=pm.Cq @ P, Cv=pm.Cv @ P, Ca=pm.Ca @ P, K_elastic=P.T @ pm.K_elastic @ P,
        dof_group=new_group, dof_blade=np.asarray(new_blade), dof_slot=np.asarray(new_slot),
        layout=dict(pm.layout, Psi=P, full_dof_group=list(groups)))
    return red


# ------------------------------------------------------------------ state space
@dataclass(eq=False)
class StateSpace:
    """x' = A x + B eps, eta = C x + D eps (fixed-frame coordinates)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    pos: np.ndarray            # DOF indices with a position state (first part of x)
    n_dof: int
    T_dt: np.ndarray           # drive-train transform q_old = T q_new
    i_speed: int               # state index of the rotor-speed deviation (q_az')
    model: object = None

    @property
    def n_states(self) -> int:
        return self.A.shape[0]


def state_space(nr) -> StateSpace:
    """State space of a fixed-frame model (:class:`.mbc.FixedFrameModel`), drive train in
    (shaft twist, generator) coordinates, generator position removed when it is free."""
    n = nr.M.shape[0]
    T = np.eye(n)
    if nr.i_gen >= 0:
        T[nr.i_az, nr.i_gen] = 1.0       # q_az = q_tw + q_gen
    M = T.T @ nr.M @ T
    C = T.T @ nr.C @ T
    K = T.T @ nr.K @ T
    Bq = T.T @ nr.B
    Cq, Cv, Ca = nr.Cq @ T, nr.Cv @ T, nr.Ca @ T
    pos = np.arange(n)
    if nr.i_gen >= 0:
        pos = np.delete(pos, nr.i_gen)
    npos = pos.size
    Mi = np.linalg.inv(M)
    A = np.zeros((npos + n, npos + n))
    A[np.arange(npos), npos + pos] = 1.0
    A[npos:, :npos] = -Mi @ K[:, pos]
    A[npos:, npos:] = -Mi @ C
    B = np.zeros((npos + n, Bq.shape[1]))
    B[npos:] = Mi @ Bq
    Cs = np.hstack([Cq[:, pos] - Ca @ Mi @ K[:, pos], Cv - Ca @ Mi @ C])
    Ds = nr.D + Ca @ Mi @ Bq
    # rotor speed deviation = q_az' = q_tw' + q_gen'
    return StateSpace(A, B, Cs, Ds, pos, n, T, npos + nr.i_az, model=nr)


def discretise_zoh(A: np.ndarray, B: np.ndarray, dt: float):
    """Zero-order-hold discretisation (eq. 4.22): F = exp(A dt), Gamma = int_0^dt exp(A tau) dtau B."""
    n, m = A.shape[0], B.shape[1]
    Z = np.zeros((n + m, n + m))
    Z[:n, :n] = A * dt
    Z[:n, n:] = B * dt
    E = expm(Z)
    return E[:n, :n].copy(), E[:n, n:].copy()


# ------------------------------------------------------------------ modal analysis
FAMILY_NAMES = {
    "tower_fa": "tower fore-aft", "tower_ss": "tower side-to-side", "yaw": "nacelle yaw",
    "drivetrain": "drivetrain torsion",
    "flap_0": "blade collective flap", "flap_c": "blade asymmetric flapwise pitch",
    "flap_s": "blade asymmetric flapwise yaw",
    "edge_0": "blade collective edge", "edge_c": "blade asymmetric edgewise yaw",
    "edge_s": "blade asymmetric edgewise pitch",
    "torsion_0": "blade collective torsion", "torsion_c": "blade asymmetric torsion, cosine",
    "torsion_s": "blade asymmetric torsion, sine",
}


def _ordinal(k: int) -> str:
    return {1: "1st", 2: "2nd", 3: "3rd"}.get(k, f"{k}th")


def _dof_family(group: str, mbc: int) -> str:
    if group.startswith("tower_fa"):
        return "tower_fa"
    if group.startswith("tower_ss"):
        return "tower_ss"
    if group == "yaw":
        return "yaw"
    if group == "az":
        return "drivetrain"
    if group == "gen":
        return "gen"
    for f in ("flap", "edge", "torsion"):
        if group.startswith(f):
            return f + {0: "_0", 1: "_c", 2: "_s"}[int(mbc)]
    return "other"


def _whirl_sign(q, fam, k_w, base):
    """Im(sum conj(q_c) q_s k): > 0 backward whirl, < 0 forward whirl (for lambda = sigma + i omega)."""
    c = fam == base + "_c"
    s_ = fam == base + "_s"
    if not np.any(c) or not np.any(s_):
        return 0.0
    return float(np.imag(np.sum(np.conj(q[c]) * q[s_] * k_w[c])))


def name_modes(q: np.ndarray, groups: list, mbc: np.ndarray, k_diag: np.ndarray,
               freq_hz: np.ndarray, rotating: bool = False) -> tuple[list, list]:
    """Names of the modes (columns of q: mode shapes in physical joint DOFs, multi-blade
    coordinates, drive train as (twist, generator)) from their strain-energy shares.

    With ``rotating`` (rotor speed > 0) the cosine and sine patterns of a family whirl:
    they are merged and named backward / forward whirl from the phase of the sine part
    relative to the cosine part (sine lagging by 90 deg: the pattern travels with the
    rotor, forward whirl)."""
    fam = np.array([_dof_family(g, m) for g, m in zip(groups, mbc)])
    w = np.where(np.asarray(mbc) == 0, 3.0, np.where(np.asarray(mbc) > 0, 1.5, 1.0))
    kw = k_diag * w
    e = (np.abs(q) ** 2) * kw[:, None]
    fams = [f for f in FAMILY_NAMES]
    shares = np.array([e[fam == f].sum(axis=0) for f in fams])
    tot = shares.sum(axis=0)
    tot[tot == 0] = 1.0
    shares /= tot
    order = np.argsort(freq_hz)
    count: dict = {}
    names = [""] * q.shape[1]
    fractions = [None] * q.shape[1]
    i_dt = fams.index("drivetrain")
    for i in order:
        s = shares[:, i].copy()
        label = None
        if rotating:
            for base in ("flap", "edge", "torsion"):
                ic, is_ = fams.index(base + "_c"), fams.index(base + "_s")
                tot_cyc = s[ic] + s[is_]
                if tot_cyc > max(np.delete(s, [ic, is_]).max(), 0.0) and s[i_dt] <= 0.25:
                    sign = _whirl_sign(q[:, i], fam, kw, base)
                    label = (base + ("_bw" if sign > 0 else "_fw"),
                             f"blade asymmetric {base}{'wise' if base != 'torsion' else ''}, "
                             f"{'backward' if sign > 0 else 'forward'} whirl")
                    break
        if label is None:
            j = i_dt if s[i_dt] > 0.25 else int(np.argmax(s))
            label = (fams[j], FAMILY_NAMES[fams[j]])
        count[label[0]] = count.get(label[0], 0) + 1
        names[i] = f"{_ordinal(count[label[0]])} {label[1]}"
        fractions[i] = {fams[k]: float(s[k]) for k in range(len(fams)) if s[k] > 0.05}
    return names, fractions


def _eigvecs(A: np.ndarray, lam: np.ndarray) -> np.ndarray:
    """Right eigenvectors of A for the eigenvalues lam by inverse iteration (one LU factorisation
    per eigenvalue; much faster than a full eigenvector computation when few modes are wanted)."""
    from scipy.linalg import lu_factor, lu_solve

    n = A.shape[0]
    rng = np.random.default_rng(0)
    out = np.zeros((n, lam.size), dtype=complex)
    scale = max(np.abs(A).max(), 1.0)
    eye = np.eye(n)
    for j, l in enumerate(lam):
        lu = lu_factor(A - (l + 1e-10 * scale * (1 + 1j)) * eye, check_finite=False)
        x = rng.standard_normal(n) + 0j
        for _ in range(3):
            x = lu_solve(lu, x, check_finite=False)
            x /= np.linalg.norm(x)
        out[:, j] = x
    return out


def modal_analysis(ss: StateSpace, phys_groups: list, phys_mbc: np.ndarray, k_diag: np.ndarray,
                   Psi: np.ndarray | None = None, max_frequency_hz: float = 10.0,
                   min_frequency_hz: float = 1e-3, rotating: bool | None = None):
    """Eigen-analysis of a state space: list of (name, frequency [Hz], damping ratio, energy shares),
    sorted by frequency, one entry per complex-conjugate pair / real mode, zero modes dropped.

    ``phys_groups``, ``phys_mbc``, ``k_diag``: DOF groups, multi-blade labels and diagonal
    joint stiffness of the physical (unreduced) coordinates; ``Psi`` maps the model's DOFs to
    them (None: the model is unreduced)."""
    lam = np.linalg.eigvals(ss.A) if ss.A.shape[0] > 300 else np.zeros(0, dtype=complex)
    f_all = np.abs(lam) / (2 * np.pi)
    keep = (f_all >= min_frequency_hz) & (f_all <= max_frequency_hz) & (lam.imag >= -1e-9)
    if ss.A.shape[0] <= 300:
        lam_all, vec_all = np.linalg.eig(ss.A)
        keep = ((np.abs(lam_all) / (2 * np.pi) >= min_frequency_hz)
                & (np.abs(lam_all) / (2 * np.pi) <= max_frequency_hz) & (lam_all.imag >= -1e-9))
        lam, vec = lam_all[keep], vec_all[:, keep]
    else:
        lam = lam[keep]
        vec = _eigvecs(ss.A, lam)
    npos = ss.pos.size
    q = vec[npos:] / lam[None, :]                     # q' = lambda q
    if Psi is not None:
        q = Psi @ q
    freq = np.abs(lam) / (2 * np.pi)
    zeta = -lam.real / np.abs(lam)
    if rotating is None:
        rotating = abs(getattr(ss.model, "omega", 0.0)) > 1e-9
    names, shares = name_modes(q, phys_groups, phys_mbc, k_diag, freq, rotating)
    order = np.argsort(freq)
    return [(names[i], float(freq[i]), float(zeta[i]), shares[i]) for i in order]

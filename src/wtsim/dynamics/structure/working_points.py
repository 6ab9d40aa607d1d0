"""Working-point set of discrete fixed-frame structural models and their on-line blending.

Report section 4.1.4, "Scheme for non-linear simulation of structural dynamics"
(eqs. 4.21-4.27).  The two non-linear structural effects -- centrifugal
stiffening with the rotor speed and pitch-dependent flap/edge coupling -- are
handled by a one-dimensional chain of linear models, because a variable-speed
pitch-to-feather turbine moves along a one-dimensional path in the
(rotor speed, pitch) plane:

* start-up: pitch decreasing from feather to fine pitch at standstill
  (W_1 .. W_l, the last at fine pitch);
* partial load: rotor speed increasing from the minimum to the rated speed at
  fine pitch (W_l+1 .. W_l+m; the chain segment W_l -> W_l+1 is by rotor speed);
* full load: pitch increasing at rated speed (W_l+m+1 .. W_L; the chain segment
  W_l+m -> W_l+m+1 is by pitch).

Each working point is a triple (mean wind, rotor speed, pitch) on the steady
operating schedule of the turbine (:func:`schedule_working_points`; the caller passes the
schedule, wind speed -> operating point, and the plant's default set is
:func:`wtsim.model.derive.default_working_points`); its model is built by
:mod:`.assembly` (mean loads from the steady BEM, equilibrium, linearisation),
:mod:`.reduction` (common Craig-Bampton basis, state space, zero-order hold at the
step, eq. 4.22) and :mod:`.mbc`; stored are F, Gamma, C, D, the mean inputs and
outputs in multi-blade coordinates and the state deviations to the neighbours
(eq. 4.23):

    q^W_i_(i-1,i):  0 = A q + B (eps^W_(i-1) - eps^W_i),  C_c q = ybar_c^W_(i-1) - ybar_c^W_i

with the rotor-speed deviation as the controlled output C_c (A is singular
in the free-rotor direction; the pitch and the yaw are no states here: the
pitch is a prescribed input, the yaw a spring), solved as one least-squares
system (exact: the mean inputs of both points are in torque balance).

On line (:func:`schedule_pair`, :func:`reinitialise`, used by
:class:`.structure_block.LinearStructure`): the two working points W_dn, W_up
around the actual (rotor speed, pitch) run side by side; their outputs are
blended linearly (eqs. 4.25-4.27) and on a change of the pair the states are
re-initialised exactly as eq. 4.24 (moving up: the old upper model becomes the
lower one and keeps its state, the new upper model starts at
q^W_dn - q^W_dn_(up,dn); moving down likewise).  A jump over several pairs is
done as that many single steps.

Pair selection: ``selection="report"`` follows eqs. 4.25-4.27 (start-up by
pitch if Omega < Omega_p1 and theta > theta_sl, partial load by rotor speed if
Omega < Omega_f1 and theta < theta_f1, else full load by pitch; the printed
conditions leave the corner Omega < Omega_p1, theta <= theta_sl uncovered --
it is assigned to the partial-load chain here).  It switches discontinuously
where the actual trajectory leaves the chain (e.g. ROSCO's peak shaving: pitch
above fine pitch below rated speed).  The default ``selection="continuous"``
keeps the report's rules off the operating curve -- pitched (1 deg above fine) below
the partial-load speeds: the start-up models by pitch; at or above the first
full-load pitch: the full-load models by pitch -- and near it, in the partial-load
and region-2.5 corner, uses the chain coordinate

    xi = xi_Omega(Omega) + h Delta_full(theta) - (1 - h) Delta_startup(theta),
    h = clip((Omega - Omega_su) / (Omega_rated - Omega_su), 0, 1)

(xi_Omega: fractional index along the rotor-speed chain, Delta: fractional
index offsets along the pitch chains), which equals the report's weights on the
chain itself and is continuous across the partial/full-load boundary.  The chain
coordinate everywhere (an earlier version) made the pair follow the rotor speed at
high pitch in a stop from full load (d xi / d Omega ~ 9 per rad/s at 45 deg): the
speed and the pair drove each other unstable (emergency stop at 16 m/s: 39 rpm, tip
deflection 50 m; ``test_flexible_stop_from_full_load_stays_physical``).

Cache: the set is stored as ``.npz`` under ``$WTSIM_CACHE_DIR/structure`` (or
``~/.cache/wtsim/structure``; :mod:`wtsim.derived_cache`), keyed by a digest of the
structural data, the deck's aerodynamic data, the working-point triples, the options
and the source of the code that builds it.

References: report section 4.1.4; Van Loan 1978 (ZOH); Bir 2008 (MBC).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numba import njit

from wtsim import derived_cache
from wtsim.dynamics.structure.assembly import (aero_load_matrix, assemble, component_damping, equilibrium,
                                              mean_aero_loads)
from wtsim.dynamics.structure.components import StructureData
from wtsim.dynamics.structure.from_deck import structure_from_turbine
from wtsim.dynamics.structure.mbc import blade_triples, to_fixed_frame
from wtsim.dynamics.structure.reduction import discretise_zoh, reduce_model, reduction_basis, state_space

__all__ = ["WorkingPoint", "WorkingPointSet", "schedule_working_points", "build_working_points",
           "write_working_points", "load_or_build_working_points", "schedule_coordinate", "schedule_pair",
           "reinitialise", "cache_dir", "HELD_OUTPUTS", "VERSION"]

VERSION = "sds-2"
HELD_OUTPUTS = ("tower_top_acc_fa", "tower_top_acc_ss", "tower_elem_acc_fa", "tower_elem_acc_ss")
SEL_CONTINUOUS, SEL_REPORT = 0, 1


@dataclass(frozen=True)
class WorkingPoint:
    wind_m_s: float
    omega_rad_s: float
    pitch_rad: float
    regime: str              # "startup", "partial", "full"


def cache_dir() -> Path:
    """Where the sets are cached (:func:`wtsim.derived_cache.cache_dir`)."""
    return derived_cache.cache_dir("structure")


# ------------------------------------------------------------------ the grid
def schedule_working_points(steady, cut_in_wind_m_s: float, cut_out_wind_m_s: float,
                            startup_pitch_deg=(90.0, 60.0, 35.0, 15.0, 5.0), n_partial: int = 5,
                            full_winds_m_s=(12.0, 13.5, 15.0, 17.0, 19.0, 21.5, 25.0)) -> list[WorkingPoint]:
    """Start-up (pitch at standstill), partial-load (rotor speed) and full-load (pitch) points on the
    steady operating schedule ``steady``: a callable mean wind [m/s] -> operating point (with
    ``rotor_speed_rad_s`` and ``pitch_rad``), sampled every 0.1 m/s between the cut-in (at least
    2 m/s) and the cut-out wind speed."""
    winds = np.arange(max(cut_in_wind_m_s, 2.0), cut_out_wind_m_s + 1e-9, 0.1)
    ops = [steady(u) for u in winds]
    om = np.array([o.rotor_speed_rad_s for o in ops])
    th = np.array([o.pitch_rad for o in ops])
    fine = float(th[0])
    w_min, w_rat = float(om.min()), float(om.max())
    pts = [WorkingPoint(float(cut_in_wind_m_s), 0.0, float(np.radians(p)), "startup")
           for p in sorted(startup_pitch_deg, reverse=True) if np.radians(p) > fine + 1e-6]
    pts.append(WorkingPoint(float(cut_in_wind_m_s), 0.0, fine, "startup"))
    reg2 = (th <= fine + 1e-9)
    u_lo = float(winds[reg2 & (om <= w_min + 1e-9)].max())          # end of the minimum-speed plateau
    u_hi = float(winds[reg2].max())                                  # rated wind at fine pitch
    targets = np.linspace(w_min, w_rat, int(n_partial))
    for k, w in enumerate(targets):
        if k == 0:
            u = u_lo
        elif k == len(targets) - 1:
            u = u_hi
        else:
            sel = reg2 & (om > w_min + 1e-9) & (om < w_rat - 1e-9)
            u = float(np.interp(w, om[sel], winds[sel]))
        o = steady(u)
        pts.append(WorkingPoint(u, float(w if k else w_min), float(o.pitch_rad), "partial"))
    last = pts[-1]
    pts[-1] = WorkingPoint(last.wind_m_s, w_rat, fine, "partial")
    for u in full_winds_m_s:
        o = steady(u)
        if o.pitch_rad > pts[-1].pitch_rad + 1e-4:
            pts.append(WorkingPoint(float(u), w_rat, float(o.pitch_rad), "full"))
    return pts


# ------------------------------------------------------------------ the set
@dataclass(eq=False)
class WorkingPointSet:
    """Discrete fixed-frame models at the working points, and their layout."""

    points: list
    dt: float
    F: np.ndarray                 # (L, n, n)
    G: np.ndarray                 # (L, n, m)
    C: np.ndarray                 # (L, p, n)   all outputs (MBC coordinates)
    D: np.ndarray                 # (L, p, m)
    ebar: np.ndarray              # (L, m) mean inputs (MBC)
    etabar: np.ndarray            # (L, p) mean outputs (MBC)
    dev_dn: np.ndarray            # (L, n) q^W_i_(i-1,i)
    dev_up: np.ndarray            # (L, n) q^W_i_(i+1,i)
    input_names: list
    input_triples: np.ndarray     # (k, 3)
    output_names: list
    output_slot: np.ndarray
    output_triples: np.ndarray
    state_names: list
    n_startup: int
    n_partial: int
    n_full: int
    meta: dict = field(default_factory=dict)

    @property
    def n_points(self) -> int:
        return len(self.points)

    @property
    def n_states(self) -> int:
        return int(self.F.shape[1])

    @property
    def omega(self) -> np.ndarray:
        return np.array([p.omega_rad_s for p in self.points])

    @property
    def pitch(self) -> np.ndarray:
        return np.array([p.pitch_rad for p in self.points])

    def output_index(self, name: str) -> np.ndarray:
        return np.array([i for i, n in enumerate(self.output_names) if n == name], dtype=np.int64)

    def input_index(self, name: str) -> np.ndarray:
        return np.array([i for i, n in enumerate(self.input_names) if n == name], dtype=np.int64)

    # ---------------------------------------------------------- persistence
    def to_arrays(self) -> dict[str, np.ndarray]:
        """The set as named arrays (the ``.npz`` file's content)."""
        arr = dict(F=self.F, G=self.G, C=self.C, D=self.D, ebar=self.ebar, etabar=self.etabar,
                   dev_dn=self.dev_dn, dev_up=self.dev_up, input_triples=self.input_triples,
                   output_slot=self.output_slot, output_triples=self.output_triples,
                   pts=np.array([[p.wind_m_s, p.omega_rad_s, p.pitch_rad] for p in self.points]),
                   regimes=np.array([p.regime for p in self.points]),
                   input_names=np.array(self.input_names), output_names=np.array(self.output_names),
                   state_names=np.array(self.state_names),
                   counts=np.array([self.n_startup, self.n_partial, self.n_full]), dt=np.array(self.dt))
        for k, v in self.meta.items():
            arr["meta_" + k] = np.asarray(v)
        return arr

    @classmethod
    def from_arrays(cls, z) -> "WorkingPointSet":
        """The set of :meth:`to_arrays`'s arrays."""
        pts = [WorkingPoint(float(a), float(b), float(c), str(r)) for (a, b, c), r in zip(z["pts"], z["regimes"])]
        meta = {k[5:]: (v.item() if v.ndim == 0 else v) for k, v in z.items() if k.startswith("meta_")}
        c = z["counts"]
        return cls(pts, float(z["dt"]), z["F"], z["G"], z["C"], z["D"], z["ebar"], z["etabar"],
                   z["dev_dn"], z["dev_up"], [str(s) for s in z["input_names"]], z["input_triples"],
                   [str(s) for s in z["output_names"]], z["output_slot"], z["output_triples"],
                   [str(s) for s in z["state_names"]], int(c[0]), int(c[1]), int(c[2]), meta)

    def save(self, path) -> Path:
        """Write the set to ``path`` (``.npz``, whole or not at all)."""
        return derived_cache.save_npz(path, self.to_arrays())

    @classmethod
    def load(cls, path) -> "WorkingPointSet":
        return cls.from_arrays(derived_cache.load_npz(path))


#: the packages whose source builds the set: the structure, the BEM equilibria and the numerics
_SOURCE_DIRS = ("dynamics/structure", "dynamics/aero", "numerics")


def _hash(sd, turbine, points, options) -> str:
    """Cache key: structural data, aerodynamic data of the deck, working points, options and the
    source of the modules that build the set (so that a code change invalidates the cache)."""
    raw = turbine.deck.raw
    return derived_cache.digest(VERSION, sd.fingerprint(), {k: raw.get(k) for k in ("AeroDyn", "AeroDynBlade")},
                                turbine.deck.air_density_kg_m3, points, options,
                                derived_cache.source_digest(*_SOURCE_DIRS))


def _steady_deviation(A, B, c_speed, d_eps, d_omega):
    """Eq. 4.23: q with 0 = A q + B d_eps and c_speed q = d_omega (least squares, consistent)."""
    lhs = np.vstack([A, c_speed[None, :]])
    rhs = np.concatenate([-B @ d_eps, [d_omega]])
    q, *_ = np.linalg.lstsq(lhs, rhs, rcond=None)
    return q


def build_working_points(turbine, points: list, dt: float | None = None, *,
                         n_blade_modes: int = 6, n_tower_modes: int = 6, n_blade_elements: int = 14,
                         n_tower_elements: int = 15, generator: str = "free", yaw: str = "spring",
                         torque_source: str = "elements", cache: bool = True, verbose: bool = False,
                         structure: StructureData | None = None,
                         blade_torsion: str = "beamdyn") -> WorkingPointSet:
    """Build (or load from the cache) the working-point set of ``turbine``.

    ``points``: list of :class:`WorkingPoint` (e.g. :func:`schedule_working_points`), ordered
    start-up (pitch decreasing at standstill), partial load (rotor speed increasing), full load
    (pitch increasing).  ``dt``: discretisation step (default the process file's step)."""
    t0 = time.perf_counter()
    if dt is None:
        dt = float(turbine.process.simulation.step_s)
    sd = structure or structure_from_turbine(turbine, n_blade_elements=n_blade_elements,
                                             n_tower_elements=n_tower_elements, generator=generator, yaw=yaw,
                                             blade_torsion=blade_torsion)
    pts = list(points)
    _check_chain(pts)
    ua = turbine.process.aero.unsteady_airfoil_flag()     # mean loads as the closed loop's BEM makes them
    layout = turbine.process.aero.layout
    options = dict(dt=dt, n_blade_modes=n_blade_modes, n_tower_modes=n_tower_modes, torque_source=torque_source,
                   unsteady_airfoil=ua, aero_layout=layout)
    key = _hash(sd, turbine, pts, options)
    path = cache_dir() / f"wps-{key}.npz"
    stored = derived_cache.load_cached(path) if cache else None
    if stored is not None:
        return WorkingPointSet.from_arrays(stored)
    from wtsim.dynamics.aero.bem_block import BEMAero

    aero = BEMAero.from_turbine(turbine, n_elements=sd.blade.n_elements, dynamic_inflow=False, curvature=True,
                                oblique_model="none", tilt_rad=0.0, unsteady_airfoil=ua, layout=layout)
    lmap = aero_load_matrix(turbine, sd.blade.n_elements, layout) if layout != "structural" else None
    loads = [mean_aero_loads(turbine, p.wind_m_s, p.omega_rad_s, p.pitch_rad, sd.blade.n_elements, aero,
                             layout, lmap) for p in pts]
    damp = component_damping(sd)
    # common reduction basis: blades at the rated rotor speed, fine pitch; tower parked
    w_rat = max(p.omega_rad_s for p in pts)
    ref_pitch = min(p.pitch_rad for p in pts)
    ref_blade = assemble(sd, w_rat, ref_pitch, 0.0, damping=damp, torque_source=torque_source)
    ref_tower = assemble(sd, 0.0, ref_pitch, 0.0, damping=damp, torque_source=torque_source)
    basis = reduction_basis(ref_blade, ref_tower, n_blade_modes, n_tower_modes)
    Fs, Gs, Cs, Ds, eb, etab, As, Bs = [], [], [], [], [], [], [], []
    layout = None
    for p, ld in zip(pts, loads):
        pm = assemble(sd, p.omega_rad_s, p.pitch_rad, 0.0, loads=ld, damping=damp, torque_source=torque_source)
        # equilibrium of the complete model
        nr_full = to_fixed_frame(pm)
        qbar = equilibrium(nr_full)
        # mean inputs (physical = MBC collective, blades alike)
        vbar = np.zeros(len(pm.input_names))
        names = pm.input_names
        for i, (nm, b, s) in enumerate(zip(names, pm.input_blade, pm.input_slot)):
            if nm == "elem_normal":
                vbar[i] = ld["normal"][s]
            elif nm == "elem_lead":
                vbar[i] = ld["lead"][s]
            elif nm == "elem_moment":
                vbar[i] = ld["moment"][s]
            elif nm == "pitch":
                vbar[i] = p.pitch_rad
        # mean outputs (MBC): eta = Cq qbar + constants
        etabar = nr_full.Cq @ qbar
        on = pm.output_names
        # generator torque balancing the mean shaft torque (the rotor torque of the model's own
        # loads on the deflected blades), so that the working point is in exact torque balance
        lss_mean = etabar[on.index("lss_torque")]
        vbar[names.index("hss_torque")] = lss_mean / sd.drivetrain.gearbox_ratio
        vbar[names.index("aero_torque")] = lss_mean
        ebar = _collective(vbar, blade_triples(pm.input_blade, pm.input_slot, pm.input_names))
        for i, nm in enumerate(on):
            if nm == "rotor_speed":
                etabar[i] += p.omega_rad_s
            elif nm == "gen_speed":
                etabar[i] += p.omega_rad_s * sd.drivetrain.gearbox_ratio
            elif nm == "elem_setting_angle" and nr_full.output_mbc[i] in (-1, 0):
                etabar[i] += p.pitch_rad
        red = reduce_model(pm, basis)
        nr = to_fixed_frame(red)
        ss = state_space(nr)
        F, G = discretise_zoh(ss.A, ss.B, dt)
        Fs.append(F)
        Gs.append(G)
        Cs.append(ss.C)
        Ds.append(ss.D)
        eb.append(ebar)
        etab.append(etabar)
        As.append(ss.A)
        Bs.append(ss.B)
        if layout is None:
            layout = (pm, nr, ss)
        if verbose:
            print(f"  working point U={p.wind_m_s:5.2f} m/s Omega={p.omega_rad_s:6.3f} rad/s "
                  f"pitch={np.degrees(p.pitch_rad):6.2f} deg  ({time.perf_counter() - t0:5.1f} s)")
    pm, nr, ss = layout
    L = len(pts)
    n = ss.n_states
    i_speed_out = pm.output_names.index("rotor_speed")
    dev_dn = np.zeros((L, n))
    dev_up = np.zeros((L, n))
    for i in range(L):
        c_speed = Cs[i][i_speed_out]
        if i > 0:
            dev_dn[i] = _steady_deviation(As[i], Bs[i], c_speed, eb[i - 1] - eb[i],
                                          pts[i - 1].omega_rad_s - pts[i].omega_rad_s)
        if i < L - 1:
            dev_up[i] = _steady_deviation(As[i], Bs[i], c_speed, eb[i + 1] - eb[i],
                                          pts[i + 1].omega_rad_s - pts[i].omega_rad_s)
    # state names
    pos_names = [nr.dof_names[j] for j in ss.pos]
    state_names = [("tw" if s == "az" else s) for s in pos_names] + \
                  [("tw" if s == "az" else s) + "_rate" for s in nr.dof_names]
    counts = [sum(p.regime == r for p in pts) for r in ("startup", "partial", "full")]
    g = sd.geometry
    meta = dict(gearbox_ratio=sd.drivetrain.gearbox_ratio, n_blade_elements=sd.blade.n_elements,
                n_tower_elements=sd.tower.n_elements, gravity_m_s2=g.gravity_m_s2,
                precone_rad=g.precone_rad, shaft_tilt_rad=g.shaft_tilt_rad,
                blade_mass_per_width=sd.blade.elem_mass_kg / sd.blade.load_width_m,
                generator=sd.drivetrain.generator, torque_source=torque_source, key=key,
                has_substructure=sd.substructure is not None,
                blade_mode_freq_hz=basis.blade_freq_hz, tower_mode_freq_hz=basis.tower_freq_hz,
                build_time_s=time.perf_counter() - t0)
    wps = WorkingPointSet(
        points=pts, dt=float(dt), F=np.array(Fs), G=np.array(Gs), C=np.array(Cs), D=np.array(Ds),
        ebar=np.array(eb), etabar=np.array(etab), dev_dn=dev_dn, dev_up=dev_up,
        input_names=list(pm.input_names),
        input_triples=np.array(blade_triples(pm.input_blade, pm.input_slot, pm.input_names), dtype=np.int64),
        output_names=list(pm.output_names), output_slot=np.asarray(pm.output_slot),
        output_triples=np.array(blade_triples(pm.output_blade, pm.output_slot, pm.output_names), dtype=np.int64),
        state_names=state_names, n_startup=counts[0], n_partial=counts[1], n_full=counts[2], meta=meta)
    if cache:
        derived_cache.store_cached(path, wps.to_arrays())
    return wps


def load_or_build_working_points(turbine, points: list, **kw) -> WorkingPointSet:
    """Alias of :func:`build_working_points` (which loads from the cache when it can)."""
    return build_working_points(turbine, points, **kw)


def _collective(v: np.ndarray, triples) -> np.ndarray:
    """MBC coordinates of a blade-symmetric vector: collective = the blade value, cyclic = 0."""
    e = v.copy()
    for t in triples:
        e[t[0]] = v[t[0]]
        e[t[1]] = 0.0
        e[t[2]] = 0.0
    return e


def _check_chain(pts):
    reg = [p.regime for p in pts]
    order = {"startup": 0, "partial": 1, "full": 2}
    if any(order[a] > order[b] for a, b in zip(reg, reg[1:])):
        raise ValueError("working points must be ordered start-up, partial load, full load")
    if reg.count("startup") < 1 or reg.count("partial") < 1:
        raise ValueError("the set needs at least one start-up and one partial-load point")
    su = [p for p in pts if p.regime == "startup"]
    pa = [p for p in pts if p.regime == "partial"]
    fu = [p for p in pts if p.regime == "full"]
    if any(b.pitch_rad >= a.pitch_rad for a, b in zip(su, su[1:])):
        raise ValueError("start-up pitch angles must decrease")
    chain_om = [su[-1].omega_rad_s] + [p.omega_rad_s for p in pa]
    if any(b <= a for a, b in zip(chain_om, chain_om[1:])):
        raise ValueError("partial-load rotor speeds must increase (from the last start-up point)")
    chain_th = [pa[-1].pitch_rad] + [p.pitch_rad for p in fu]
    if any(b <= a for a, b in zip(chain_th, chain_th[1:])):
        raise ValueError("full-load pitch angles must increase (from the last partial-load point)")


# ------------------------------------------------------------------ on-line scheduling (numba)
@njit(cache=True)
def _frac_index(x, vals, i0, i1):
    """Fractional chain index of x along vals[i0..i1] (monotone, increasing or decreasing), clamped."""
    inc = vals[i1] >= vals[i0]
    if i1 == i0:
        return float(i0)
    if inc:
        if x <= vals[i0]:
            return float(i0)
        if x >= vals[i1]:
            return float(i1)
        for i in range(i0, i1):
            if x <= vals[i + 1]:
                return i + (x - vals[i]) / (vals[i + 1] - vals[i])
    else:
        if x >= vals[i0]:
            return float(i0)
        if x <= vals[i1]:
            return float(i1)
        for i in range(i0, i1):
            if x >= vals[i + 1]:
                return i + (x - vals[i]) / (vals[i + 1] - vals[i])
    return float(i1)


STARTUP_PITCH_MARGIN_RAD = 0.0174533   # 1 deg above fine pitch: pitched at low speed


@njit(cache=True)
def schedule_coordinate(omega, pitch, wp_omega, wp_pitch, n_su, n_pa, mode):
    """Fractional working-point index xi in [0, L-1] for (rotor speed, mean pitch)."""
    L = wp_omega.shape[0]
    i_sl = n_su - 1                   # last start-up point (fine pitch, standstill)
    i_pm = n_su + n_pa - 1            # last partial-load point (rated speed, fine pitch)
    if mode == 1:                     # report, eqs. 4.25-4.27
        om_p1 = wp_omega[n_su] if n_pa > 0 else wp_omega[i_sl]
        th_f1 = wp_pitch[i_pm + 1] if i_pm + 1 < L else wp_pitch[i_pm] + 1.0
        om_f1 = wp_omega[i_pm]
        if omega < om_p1 and pitch > wp_pitch[i_sl]:
            return _frac_index(pitch, wp_pitch, 0, i_sl)
        if omega < om_f1 and pitch < th_f1:
            return _frac_index(omega, wp_omega, i_sl, i_pm)
        return _frac_index(pitch, wp_pitch, i_pm, L - 1)
    # off the operating curve the report's rules (a stop from full load, a start-up still
    # pitched): pitched at low speed the start-up models by pitch (eq. 4.25), above the first
    # full-load pitch the full-load models by pitch (eq. 4.27).  The chain coordinate below
    # would there follow the rotor speed at high pitch, and the speed and the model pair can
    # drive each other unstable.  On the curve both give the same pair.
    if n_pa > 0 and i_pm + 1 < L:
        if omega < wp_omega[n_su] and pitch > wp_pitch[i_sl] + STARTUP_PITCH_MARGIN_RAD:
            return _frac_index(pitch, wp_pitch, 0, i_sl)
        if pitch >= wp_pitch[i_pm + 1]:
            return _frac_index(pitch, wp_pitch, i_pm, L - 1)
    xi_om = _frac_index(omega, wp_omega, i_sl, i_pm)
    d_full = _frac_index(pitch, wp_pitch, i_pm, L - 1) - i_pm
    d_su = i_sl - _frac_index(pitch, wp_pitch, 0, i_sl)
    om_su = wp_omega[i_sl]
    om_r = wp_omega[i_pm]
    h = 0.0
    if om_r > om_su:
        h = (omega - om_su) / (om_r - om_su)
    h = min(max(h, 0.0), 1.0)
    xi = xi_om + h * d_full - (1.0 - h) * d_su
    return min(max(xi, 0.0), L - 1.0)


@njit(cache=True)
def schedule_pair(xi, L):
    """(i_dn, weight of W_up) for the chain coordinate xi."""
    i = int(np.floor(xi))
    if i > L - 2:
        i = L - 2
    if i < 0:
        i = 0
    w = xi - i
    return i, min(max(w, 0.0), 1.0)


@njit(cache=True)
def reinitialise(i_old, i_new, q_dn, q_up, dev_dn, dev_up):
    """Eq. 4.24: shift the model pair from (i_old, i_old+1) to (i_new, i_new+1) in single steps."""
    i = i_old
    n = q_dn.shape[0]
    while i < i_new:              # moving up: new W_dn = old W_up, new W_up from it
        for k in range(n):
            q_dn[k] = q_up[k]
            q_up[k] = q_dn[k] - dev_up[i + 1, k]
        i += 1
    while i > i_new:              # moving down: new W_up = old W_dn, new W_dn from it
        for k in range(n):
            q_up[k] = q_dn[k]
            q_dn[k] = q_up[k] - dev_dn[i, k]
        i -= 1


# ------------------------------------------------------------------ wtsim linearize
def write_working_points(wps: WorkingPointSet, out_dir) -> Path:
    """Write ``wps`` to ``out_dir``: ``working_points.npz`` (loadable with
    :meth:`WorkingPointSet.load`) and ``working_points.csv`` (one row per point: regime, wind,
    rotor speed, pitch and the mean TTDspFA, OoPDefl, RootMyc, TwrBsMyt and LSShftTq of the
    equilibrium).  Returns the ``.npz`` path."""
    import csv

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    path = wps.save(out / "working_points.npz")
    cols = (("tower_top_disp_fa", "TTDspFA_m"), ("blade_tip_oop", "OoPDefl_m"),
            ("blade_root_myc", "RootMyc_N_m"), ("tower_base_my", "TwrBsMyt_N_m"), ("lss_torque", "LSShftTq_N_m"))
    with open(out / "working_points.csv", "w", newline="") as f:
        wr = csv.writer(f)
        wr.writerow(["index", "regime", "wind_m_s", "rotor_speed_rad_s", "pitch_deg"] + [c for _, c in cols])
        for i, p in enumerate(wps.points):
            row = [i, p.regime, f"{p.wind_m_s:.4f}", f"{p.omega_rad_s:.6f}", f"{np.degrees(p.pitch_rad):.4f}"]
            for name, _ in cols:
                row.append(f"{wps.etabar[i][wps.output_index(name)[0]]:.6g}")
            wr.writerow(row)
    return path

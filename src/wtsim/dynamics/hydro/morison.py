"""Hydrodynamic conversion (HCS, report section 4.3, eqs. 4.36-4.37): Morison loads on
the underwater elements of the support structure.

What is modelled
----------------
Each underwater element i (the wet lumped segments of the pile: the foundation segment
S_f between the mudline and the first joint, and the submerged tower elements S_k) of
length L_i and diameter D_i (marine growth included) carries the concentrated Morison
load at its centre (report 5.2: "concentrated loads in the centre points of the
underwater tower elements apply instead of distributed loads-per-unit-span"), in vector
form in the horizontal plane (x fore-aft, y side-side)::

    F_i = rho C_M A_i L_i  a_w,i                    wave inertia (Froude-Krylov + added mass;
                                                    a_w McCamy-Fuchs scaled by the WAV block)
        - rho C_a A_i L_i  a_s,i                    added mass of the tower acceleration
        + 1/2 rho C_D D_i L_i |u_i - v_i| (u_i - v_i)   drag of the relative velocity

with A_i = pi D_i^2 / 4, C_a = C_M - 1, u_i the water velocity (waves + current) and
v_i, a_s,i the structural velocity and acceleration of the element centre.  The report
writes the load in the wave frame and rotates it with eq. 4.37 into fore-aft and
side-side components; the vector form above is the same (its drag magnitude is the
2-D relative speed, as in eq. 4.36).  The transcription of eq. 4.36 shows the tower
acceleration with coefficient 1 inside the C_M bracket ("the inertia coefficient is not
taken into account as to the mass loads from the tower acceleration"); the standard
form for a moving cylinder, used here, has C_a = C_M - 1 on it (DNV-RP-C205 eq. 6.2.2.1),
the same value for C_M = 2.

By default the added mass rho C_a A L is carried by the structural model's mass matrix
(:mod:`wtsim.dynamics.structure.substructure`, ``added_mass_in_structure``) and the
tower-acceleration term is left out here: the structure's accelerations reach this block
one step late (held outputs), and an added mass of three times the steel mass fed back
explicitly makes the step unstable.  The mean values of the report's last paragraph
(equilibrium orientation of the elements) are those of the undeflected tower: the
linear structural model has no mean tower deflection large enough to matter for the
loads (millimetres under the pile head).

Outputs: the forces on the tower elements (``tower_elem_force_fa_n``/``_ss_n``, M - 2 each,
zero on the dry elements; the foundation segment's load goes straight into the ground)
and, for the recorder, the total hydrodynamic base shear and its overturning moment
about the mudline (``hydro_shear_*``, ``hydro_mudline_m*``: the loads of all wet
elements including the foundation segment, moment arms to their centres).

:func:`bench_hydro_update` times waves + Morison per step.

References: report section 4.3 (``04_3_hydrodynamic_conversion.txt``); Morison, O'Brien,
Johnson & Schaaf, "The force exerted by surface waves on piles", Petroleum Transactions
AIME 189 (1950); DNV-RP-C205 (2010) sec. 6.2; OpenFAST HydroDyn (strip theory).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from numba import njit
from pydantic import Field

from wtsim.external.waves.block import wave_output as wave_out
from wtsim.sim.block import Block, Params, Signal

__all__ = ["HydroElements", "hydro_elements", "MorisonParams", "MorisonLoads", "morison_output",
           "bench_hydro_update"]

_HDR = 4


@dataclass(frozen=True, eq=False)
class HydroElements:
    """The wet elements: tower element index (-1: the foundation segment), centre height z
    from the MSL, height above the mudline, length, diameter."""

    tower_index: np.ndarray
    z_m: np.ndarray
    height_m: np.ndarray
    length_m: np.ndarray
    diameter_m: np.ndarray
    n_tower_elements: int
    water_depth_m: float

    @property
    def n(self) -> int:
        return int(self.tower_index.size)


def hydro_elements(sub, n_tower_elements: int) -> HydroElements:
    """Wet elements of a :class:`~wtsim.dynamics.structure.substructure.SubstructureComponent`."""
    idx, z, L = [], [], []
    if sub.foundation_wet_length_m > 0:
        idx.append(-1)
        z.append(sub.foundation_wet_centre_m)
        L.append(sub.foundation_wet_length_m)
    for j in sub.wet_elements:
        idx.append(int(j))
        z.append(float(sub.elem_wet_centre_m[j]))
        L.append(float(sub.elem_wet_length_m[j]))
    z = np.asarray(z, float)
    return HydroElements(tower_index=np.asarray(idx, dtype=np.int64), z_m=z, height_m=z + sub.water_depth_m,
                         length_m=np.asarray(L, float), diameter_m=np.full(z.size, sub.hydro_diameter_m),
                         n_tower_elements=int(n_tower_elements), water_depth_m=float(sub.water_depth_m))


class MorisonParams(Params):
    tower_index: tuple[int, ...] = Field(description="tower element of each wet element (-1: foundation)")
    height_m: tuple[float, ...] = Field(description="element centre above the mudline [m]")
    length_m: tuple[float, ...] = Field(description="wet element length [m]")
    diameter_m: tuple[float, ...] = Field(description="hydrodynamic diameter [m]")
    n_tower_elements: int = Field(ge=1, le=500, description="tower elements of the structural model (M - 2)")
    water_density_kg_m3: float = Field(1025.0, gt=900, le=1100)
    drag_coefficient: float = Field(1.0, ge=0, le=5)
    inertia_coefficient: float = Field(2.0, ge=1, le=5)
    added_mass_in_structure: bool = True
    coupled: bool = Field(True, description="take the structural speeds/accelerations (False: rigid pile)")


@njit(cache=True)
def morison_output(t, x, u, y, p):
    n = int(p[0])
    nt = int(p[1])
    coupled = p[2] > 0.5
    o = _HDR
    for k in range(2 * nt + 4):
        y[k] = 0.0
    sfx = 0.0
    sfy = 0.0
    mmy = 0.0
    mmx = 0.0
    us_ = 4 * n                     # structural inputs after the 4 n water inputs
    for i in range(n):
        j = int(p[o + 5 * i])
        h = p[o + 5 * i + 1]
        c_in = p[o + 5 * i + 2]
        c_am = p[o + 5 * i + 3]
        c_d = p[o + 5 * i + 4]
        rx = u[i]
        ry = u[n + i]
        fx = c_in * u[2 * n + i]
        fy = c_in * u[3 * n + i]
        if coupled and j >= 0:
            rx -= u[us_ + j]
            ry -= u[us_ + nt + j]
            fx -= c_am * u[us_ + 2 * nt + j]
            fy -= c_am * u[us_ + 3 * nt + j]
        mag = math.sqrt(rx * rx + ry * ry)
        fx += c_d * mag * rx
        fy += c_d * mag * ry
        if j >= 0:
            y[j] += fx
            y[nt + j] += fy
        sfx += fx
        sfy += fy
        mmy += h * fx
        mmx -= h * fy
    y[2 * nt] = sfx
    y[2 * nt + 1] = sfy
    y[2 * nt + 2] = mmy
    y[2 * nt + 3] = mmx


class MorisonLoads(Block):
    """Morison loads of the underwater elements (report 4.3)."""

    Params = MorisonParams
    output_kernel = morison_output

    def __init__(self, name: str, params: MorisonParams, rate: int = 1, connect=None) -> None:
        if isinstance(params, MorisonParams):
            p = params
            n = len(p.tower_index)
            if not (len(p.height_m) == len(p.length_m) == len(p.diameter_m) == n) or n < 1:
                raise ValueError(f"block {name!r}: the element tables need equal, non-zero lengths")
            if any(j >= p.n_tower_elements or j < -1 for j in p.tower_index):
                raise ValueError(f"block {name!r}: tower element index out of 0..{p.n_tower_elements - 1}")
            object.__setattr__(self, "params", params)
        super().__init__(name, params, rate, connect)

    @property
    def n_elements(self) -> int:
        return len(self.params.tower_index)

    @property
    def inputs(self):
        n, nt = self.n_elements, self.params.n_tower_elements
        sig = (Signal("water_speed_fa_m_s", "m/s", n, "water particle speed (waves + current), fore-aft"),
               Signal("water_speed_ss_m_s", "m/s", n, "water particle speed (waves + current), side-side"),
               Signal("water_acc_fa_m_s2", "m/s^2", n, "wave particle acceleration, fore-aft"),
               Signal("water_acc_ss_m_s2", "m/s^2", n, "wave particle acceleration, side-side"))
        if self.params.coupled:
            sig += (Signal("tower_elem_speed_fa_m_s", "m/s", nt, "tower element fore-aft speeds"),
                    Signal("tower_elem_speed_ss_m_s", "m/s", nt, "tower element side-side speeds"),
                    Signal("tower_elem_acc_fa_m_s2", "m/s^2", nt, "tower element fore-aft accelerations"),
                    Signal("tower_elem_acc_ss_m_s2", "m/s^2", nt, "tower element side-side accelerations"))
        return sig

    @property
    def feedthrough(self):
        return frozenset(s.name for s in self.inputs)

    @property
    def outputs(self):
        nt = self.params.n_tower_elements
        return (Signal("tower_elem_force_fa_n", "N", nt, "hydrodynamic fore-aft force on each tower element"),
                Signal("tower_elem_force_ss_n", "N", nt, "hydrodynamic side-side force on each tower element"),
                Signal("hydro_shear_fa_n", "N", 1, "total hydrodynamic fore-aft force (base shear)"),
                Signal("hydro_shear_ss_n", "N", 1, "total hydrodynamic side-side force (base shear)"),
                Signal("hydro_mudline_my_n_m", "N*m", 1, "hydrodynamic fore-aft overturning moment at the mudline"),
                Signal("hydro_mudline_mx_n_m", "N*m", 1, "hydrodynamic side-side overturning moment at the mudline"))

    @property
    def states(self):
        return ()

    def n_inputs(self) -> int:
        return int(sum(s.size for s in self.inputs))

    def n_outputs(self) -> int:
        return 2 * self.params.n_tower_elements + 4

    def n_states(self) -> int:
        return 0

    def pack_params(self) -> np.ndarray:
        p = self.params
        rho = p.water_density_kg_m3
        ca = 0.0 if p.added_mass_in_structure else p.inertia_coefficient - 1.0
        rows = []
        for j, h, L, D in zip(p.tower_index, p.height_m, p.length_m, p.diameter_m):
            A = math.pi * D * D / 4.0
            rows.append([float(j), h, rho * p.inertia_coefficient * A * L, rho * ca * A * L,
                         0.5 * rho * p.drag_coefficient * D * L])
        hdr = np.array([self.n_elements, p.n_tower_elements, 1.0 if p.coupled else 0.0, 0.0])
        return np.ascontiguousarray(np.concatenate([hdr, np.asarray(rows, float).ravel()]))

    @classmethod
    def from_elements(cls, el: HydroElements, drag_coefficient: float = 1.0, inertia_coefficient: float = 2.0,
                      water_density_kg_m3: float = 1025.0, added_mass_in_structure: bool = True,
                      coupled: bool = True, name: str = "hydro", rate: int = 1) -> "MorisonLoads":
        return cls(name, MorisonParams(
            tower_index=tuple(int(j) for j in el.tower_index), height_m=tuple(map(float, el.height_m)),
            length_m=tuple(map(float, el.length_m)), diameter_m=tuple(map(float, el.diameter_m)),
            n_tower_elements=el.n_tower_elements, water_density_kg_m3=water_density_kg_m3,
            drag_coefficient=drag_coefficient, inertia_coefficient=inertia_coefficient,
            added_mass_in_structure=added_mass_in_structure, coupled=coupled), rate)

    def evaluate(self, water: dict, structure: dict | None = None) -> dict:
        """Off-line outputs for time histories of the inputs (dict of (T, n) arrays named as the
        inputs; the structural ones default to zero): dict of output arrays."""
        names = [s.name for s in self.inputs]
        sizes = {s.name: s.size for s in self.inputs}
        T = np.asarray(water["water_speed_fa_m_s"]).shape[0]
        cols = []
        for nm in names:
            src = water if nm.startswith("water_") else (structure or {})
            cols.append(np.asarray(src.get(nm, np.zeros((T, sizes[nm]))), float).reshape(T, sizes[nm]))
        u = np.ascontiguousarray(np.hstack(cols))
        y = _evaluate(u, self.pack_params(), self.n_outputs())
        nt = self.params.n_tower_elements
        return {"tower_elem_force_fa_n": y[:, :nt], "tower_elem_force_ss_n": y[:, nt:2 * nt],
                "hydro_shear_fa_n": y[:, 2 * nt], "hydro_shear_ss_n": y[:, 2 * nt + 1],
                "hydro_mudline_my_n_m": y[:, 2 * nt + 2], "hydro_mudline_mx_n_m": y[:, 2 * nt + 3]}


@njit(cache=True)
def _evaluate(u, p, ny):
    out = np.zeros((u.shape[0], ny))
    x = np.zeros(0)
    y = np.zeros(ny)
    for k in range(u.shape[0]):
        morison_output(0.0, x, u[k], y, p)
        out[k, :] = y
    return out


@njit(cache=True)
def _bench_loop(n_steps, dt, pw, pm, nw, nt, nm_in):
    xw = np.zeros(0)
    uw = np.zeros(0)
    yw = np.zeros(nw)
    um = np.zeros(nm_in)
    ym = np.zeros(2 * nt + 4)
    acc = 0.0
    n_h = (nw - 1) // 4
    for k in range(n_steps):
        t = k * dt
        wave_out(t, xw, uw, yw, pw)
        for i in range(4 * n_h):
            um[i] = yw[1 + i]
        for i in range(4 * n_h, nm_in):
            um[i] = 1e-3
        morison_output(t, xw, um, ym, pm)
        acc += ym[2 * nt]
    return acc


def bench_hydro_update(waves, hydro, n: int = 200_000) -> float:
    """Microseconds per step of the wave-kinematics and Morison output kernels together
    (interpolation of the realisation at the wet elements, direction and current, Morison
    drag and inertia, totals) of the blocks ``waves`` and ``hydro`` (e.g. the monopile in a
    JONSWAP sea, :func:`wtsim.model.offshore.hydro_blocks`) at a 0.01 s step."""
    pw, pm = waves.pack_params(), hydro.pack_params()
    args = (0.01, pw, pm, waves.n_outputs(), hydro.params.n_tower_elements, hydro.n_inputs())
    _bench_loop(10, *args)
    best = np.inf
    for _ in range(5):
        t0 = time.perf_counter()
        _bench_loop(max(1, n // 5), *args)
        best = min(best, (time.perf_counter() - t0) / max(1, n // 5))
    return 1e6 * best

"""Aerodynamic drag on the tower (AeroDyn ``TwrAero``): a quasi-steady load per tower element.

The report's aerodynamic conversion (section 4.2) covers the rotor; the wind load on
the tower itself is the standard cylinder drag that OpenFAST AeroDyn applies with
``TwrAero = True`` (the NREL 5-MW reference runs of ``../shared/reference`` have it on; a deck
with ``TwrAero = False``, as the NREL 2.8-MW's, gets a block that loads nothing).  For the
tower element e between heights z_lo and z_hi (the structural model's joints; the
rigid foundation below the first joint carries no deflection and is left out):

    V_e   = U(z_e) (cos delta, -sin delta) - (v_fa,e, v_ss,e)      relative velocity, fixed frame
    U(z)  = U_hub (z / z_hub)^alpha                                 power-law shear (alpha = 0: uniform)
    F_e   = 1/2 rho (int_e C_d D dz) |V_e| V_e                     fore-aft and side-side force

with the wind direction delta in the sense of OpenFAST InflowWind's PropagationDir (the
lateral wind points to -y: y to the left looking downwind), the tower element speeds of
the structural model (so the drag also damps the tower's motion) and C_d, D from the
AeroDyn tower table (``TwrElev``, ``TwrDiam``, ``TwrCd``), integrated over the element by
the trapezoidal rule on a fine grid.  Offshore, only the part above the mean sea level
is in the air: between the sea level and the tower-base flange the pile's diameter
applies (C_d of the table's base), and the onshore table is mapped onto the tower
from the flange to the top.  The tower's influence on the rotor (potential flow,
shadow) is part of the blade-effective wind, not of this block.

Inputs: ``hub_wind_speed_m_s``, ``wind_direction_rad``, ``tower_elem_speed_fa_m_s`` /
``_ss_m_s`` (M - 2 each).  Outputs: ``tower_aero_force_fa_n`` / ``_ss_n`` (M - 2 each, to
:class:`~wtsim.dynamics.structure.structure_block.LinearStructure`) and
``tower_drag_fa_n`` (total fore-aft drag, for the recorder).  No states; the element
speeds are outputs of the structure without feedthrough, so there is no algebraic loop.

References: OpenFAST AeroDyn 15 user guide (tower aerodynamics, ``TwrAero``); Jonkman et al.
2009, NREL/TP-500-38060 (NREL 5-MW tower, C_d = 1.0 in the AeroDyn deck).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit
from pydantic import Field

from wtsim.sim.block import Block, Params, Signal

__all__ = ["TowerDragParams", "TowerDrag", "tower_drag_from_turbine", "tower_aero_on"]


class TowerDragParams(Params):
    air_density_kg_m3: float = Field(gt=0.5, le=1.6, description="air density [kg/m^3]")
    hub_height_m: float = Field(gt=1, le=300, description="reference height of the hub wind [m]")
    shear_exponent: float = Field(0.0, ge=-0.5, le=1.0, description="power-law shear exponent [-]")
    elem_height_m: tuple[float, ...] = Field(description="load point heights of the tower elements [m]")
    elem_cd_d_length_m2: tuple[float, ...] = Field(description="int C_d D dz over each element, in the air [m^2]")


@njit(cache=True)
def tower_drag_output(t, x, u, y, p):
    nt = int(p[0])
    rho, zh, alpha = p[1], p[2], p[3]
    U, delta = u[0], u[1]
    cd, sd = math.cos(delta), math.sin(delta)
    total = 0.0
    for e in range(nt):
        z = p[4 + e]
        k = p[4 + nt + e]
        if k <= 0.0:
            y[e] = 0.0
            y[nt + e] = 0.0
            continue
        Ue = U
        if alpha != 0.0:
            Ue = U * (max(z, 1e-3) / zh) ** alpha
        vfa = Ue * cd - u[2 + e]
        vss = -Ue * sd - u[2 + nt + e]
        q = 0.5 * rho * k * math.sqrt(vfa * vfa + vss * vss)
        y[e] = q * vfa
        y[nt + e] = q * vss
        total += y[e]
    y[2 * nt] = total


class TowerDrag(Block):
    """Quasi-steady cylinder drag on the tower elements (AeroDyn ``TwrAero``)."""

    Params = TowerDragParams
    feedthrough = frozenset({"hub_wind_speed_m_s", "wind_direction_rad", "tower_elem_speed_fa_m_s",
                             "tower_elem_speed_ss_m_s"})
    output_kernel = tower_drag_output

    def __init__(self, name, params, rate: int = 1, connect: dict | None = None) -> None:
        if isinstance(params, TowerDragParams):          # signal sizes depend on the parameters
            object.__setattr__(self, "params", params)
        super().__init__(name, params, rate, connect)

    @property
    def _nt(self) -> int:
        return len(self.params.elem_height_m)

    @property
    def inputs(self):
        nt = self._nt
        return (Signal("hub_wind_speed_m_s", "m/s", 1, "hub-height wind speed"),
                Signal("wind_direction_rad", "rad", 1, "wind direction (PropagationDir sense, nacelle at yaw 0)"),
                Signal("tower_elem_speed_fa_m_s", "m/s", nt, "tower element fore-aft speeds"),
                Signal("tower_elem_speed_ss_m_s", "m/s", nt, "tower element side-side speeds"))

    @property
    def outputs(self):
        nt = self._nt
        return (Signal("tower_aero_force_fa_n", "N", nt, "aerodynamic drag on each tower element, fore-aft"),
                Signal("tower_aero_force_ss_n", "N", nt, "aerodynamic drag on each tower element, side-side"),
                Signal("tower_drag_fa_n", "N", 1, "total aerodynamic fore-aft drag on the tower"))

    def n_inputs(self) -> int:
        return 2 + 2 * self._nt

    def n_outputs(self) -> int:
        return 2 * self._nt + 1

    def pack_params(self) -> np.ndarray:
        p = self.params
        return np.array([self._nt, p.air_density_kg_m3, p.hub_height_m, p.shear_exponent,
                         *p.elem_height_m, *p.elem_cd_d_length_m2], dtype=np.float64)


def tower_aero_on(deck) -> bool:
    """The deck's AeroDyn ``TwrAero`` switch (OpenFAST's default False when the key is missing;
    True/False in any of OpenFAST's spellings)."""
    v = (deck.raw.get("AeroDyn", {}) or {}).get("TwrAero", False)
    if isinstance(v, str):
        return v.strip().strip('"').lower() in ("true", "t", "1")
    return bool(v)


def _table(deck):
    ad = deck.raw.get("AeroDyn", {}) or {}
    z, d, c = (np.asarray(ad.get(k) or [], float) for k in ("TwrElev", "TwrDiam", "TwrCd"))
    if z.size < 2 or d.size != z.size or c.size != z.size:
        raise ValueError("the AeroDyn input has no tower table (TwrElev, TwrDiam, TwrCd)")
    return z, d, c


def tower_drag_from_turbine(turbine, name: str = "tower_drag", shear_exponent: float | None = None,
                            structure_data=None) -> TowerDrag:
    """The block for ``turbine``'s tower on the structural model's element layout
    (``structure_data``: :class:`~wtsim.dynamics.structure.components.StructureData`,
    default built from the turbine)."""
    from wtsim.dynamics.structure.from_deck import structure_from_turbine

    sd = structure_data if structure_data is not None else structure_from_turbine(turbine)
    tw, sub = sd.tower, sd.substructure
    if not tower_aero_on(turbine.deck):          # AeroDyn TwrAero = False: no drag on the tower
        deck = turbine.deck
        return TowerDrag(name, TowerDragParams(
            air_density_kg_m3=deck.air_density_kg_m3, hub_height_m=float(deck.hub_height_m),
            shear_exponent=0.0 if shear_exponent is None else float(shear_exponent),
            elem_height_m=tuple(float(v) for v in tw.elem_cg_height_m),
            elem_cd_d_length_m2=tuple(0.0 for _ in tw.elem_cg_height_m)))
    zt, dt_, ct = _table(turbine.deck)
    joints = np.asarray(tw.joint_height_m, float)
    top = float(tw.top_height_m)
    bounds = np.append(joints, top)
    flange = float(sub.tower_base_elevation_m) if sub is not None else float(zt[0])
    span = zt[-1] - zt[0]

    def cd_d(z):
        """C_d D at height z (0 below the sea level)."""
        out = np.zeros_like(z)
        air = z >= 0.0 if sub is not None else np.ones_like(z, bool)
        on_tower = air & (z >= flange)
        zz = zt[0] + (z[on_tower] - flange) / max(top - flange, 1e-9) * span
        out[on_tower] = np.interp(zz, zt, dt_) * np.interp(zz, zt, ct)
        pile = air & (z < flange)
        if sub is not None:
            out[pile] = float(sub.pile_diameter_m) * float(ct[0])
        return out

    k = []
    for lo, hi in zip(bounds[:-1], bounds[1:]):
        zz = np.linspace(lo, hi, 201)
        k.append(float(np.trapezoid(cd_d(zz), zz)))
    deck = turbine.deck
    return TowerDrag(name, TowerDragParams(
        air_density_kg_m3=deck.air_density_kg_m3, hub_height_m=float(deck.hub_height_m),
        shear_exponent=0.0 if shear_exponent is None else float(shear_exponent),
        elem_height_m=tuple(float(v) for v in tw.elem_cg_height_m[:len(k)]),
        elem_cd_d_length_m2=tuple(k)))

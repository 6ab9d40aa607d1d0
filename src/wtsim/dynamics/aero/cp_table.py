"""Steady rotor performance surface Cp/Ct/Cq(TSR, pitch) from the equilibrium BEM.

Report section 4.2 / eq. 4.15: the equilibrium BEM of :mod:`wtsim.dynamics.aero.bem`
(Ning's residual in the inflow angle, Prandtl tip and hub loss, Buhl's
high-induction correction, drag in the induction and the loads) evaluated over a
grid of tip-speed ratios and pitch angles at one wind speed, written in the text
format of ROSCO's ``Cp_Ct_Cq.<turbine>.txt`` so that ROSCO's tools read it.

The defaults reproduce the assumptions under which the ROSCO toolbox computes
its table with CCBlade (``rosco/toolbox/turbine.py``, ``load_blade_info`` and
``load_from_ccblade``): the blade is evaluated at the AeroDyn blade stations
themselves (each with its own airfoil, no blending) and integrated with the
trapezoidal rule with zero load at the hub and tip radii; precone and tilt from
ElastoDyn; a power-law shear profile with exponent 0.2 over the hub height
TowerHt + Twr2Shft; the loads averaged over 8 azimuth sectors; tip and hub loss,
tangential induction and drag in the induction all on; air density from
AeroDyn; lambda = Omega TipRad / U and coefficients on the swept area
pi (TipRad cos precone)^2.  ``layout="structural"`` (with ``n_elements``) gives
the surface of the block's own discretisation instead.  The airfoils are
quasi-steady (the static polars, as CCBlade): the closed-loop BEM's unsteady airfoil
model (:mod:`wtsim.dynamics.aero.bem`) has a steady state of its own, with a C_P
about 5 % lower at TSR 7.4 on the NREL 5-MW, which this surface does not include.

:func:`cached_cp_table` computes a surface once and then reads it from the disk cache
(:mod:`wtsim.derived_cache`), keyed by the deck's values it is computed from, its grid,
its options and the source of the code that computes it.

References: ROSCO toolbox (``rosco/toolbox/turbine.py``, ``utilities.py``), NREL
CCBlade (``ccblade.py``), Ning 2014, Buhl 2005.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from wtsim import derived_cache
from wtsim.dynamics.aero import bem_steady as K
from wtsim.dynamics.aero.blade import blade_stations_from_deck, discretise_blade, polar_table_from_deck
from wtsim.io.rotor_performance import RotorPerformance, write_rotor_performance

__all__ = ["compute_cp_table", "compute_cp_table_with_states", "cached_cp_table", "write_cp_table",
           "parse_range_spec"]

#: the code a surface is computed by (package folders and files): a change to it computes
#: the cached surfaces afresh
SOURCE = ("dynamics/aero", "numerics", "io/rotor_performance.py")


def parse_range_spec(spec: str) -> np.ndarray:
    """"start:stop:step" -> values start, start+step, ..., stop (stop inclusive if on the grid)."""
    parts = str(spec).split(":")
    if len(parts) != 3:
        raise ValueError(f"range {spec!r}: expected start:stop:step")
    try:
        a, b, h = (float(v) for v in parts)
    except ValueError:
        raise ValueError(f"range {spec!r}: start, stop and step must be numbers") from None
    if not (h > 0) or not (b >= a) or not np.isfinite(a + b + h):
        raise ValueError(f"range {spec!r}: need step > 0 and stop >= start")
    n = int(np.floor((b - a) / h + 1e-9)) + 1
    if n > 100000:
        raise ValueError(f"range {spec!r}: too many points ({n})")
    return np.round(a + h * np.arange(n), 10)


def compute_cp_table_with_states(turbine, tsr_grid, pitch_grid_rad, wind_m_s: float = 11.4, *,
                                 layout: str = "aerodyn_nodes", n_elements: int = 14,
                                 n_sectors: int = 8, shear_exponent: float = 0.2,
                                 hub_height_m: float | None = None, polar_method: str = "linear",
                                 tilt_rad: float | None = None, precone_rad: float | None = None,
                                 hub_loss: int | str = "aerodyn", tip_loss: bool = True,
                                 drag_in_induction: bool = True, tangential_induction: bool = True,
                                 fixed_inductions: bool = False):
    """As :func:`compute_cp_table`, plus the element state counts (n_tsr, n_pitch, 6):
    how many element evaluations (over sectors) ended in each BEM state flag."""
    deck = turbine.deck
    hub_mode = {"off": 0, "aerodyn": 1, "report": 2}.get(hub_loss, hub_loss)
    if hub_mode not in (0, 1, 2):
        raise ValueError(f"hub_loss must be 'off', 'aerodyn', 'report' (or 0, 1, 2), got {hub_loss!r}")
    st = blade_stations_from_deck(deck)
    if precone_rad is not None:
        st = type(st)(st.span_m, st.chord_m, st.twist_rad, st.af_index, st.hub_radius_m,
                      st.tip_radius_m, float(precone_rad))
    el = discretise_blade(st, polar_table_from_deck(deck, polar_method), n_elements, layout)
    ed = deck.raw.get("ElastoDyn", {})
    if hub_height_m is None:
        hub_height_m = float(ed.get("TowerHt", deck.hub_height_m)) + float(ed.get("Twr2Shft", 0.0))
    tilt = -deck.shaft_tilt_rad if tilt_rad is None else float(tilt_rad)
    tsr = np.array(tsr_grid, dtype=float)          # writable copies: one compiled specialisation
    pitch = np.array(pitch_grid_rad, dtype=float)
    if tsr.ndim != 1 or pitch.ndim != 1 or tsr.size < 1 or pitch.size < 1:
        raise ValueError("tsr_grid and pitch_grid_rad must be non-empty 1-D arrays")
    if not wind_m_s > 0:
        raise ValueError("wind_m_s must be > 0")
    # CCBlade solves between the hub and the tip and integrates to zero loads there: without
    # AeroDyn's fixed inductions, stations exactly on the hub or tip radius are left out.  A
    # station just inside (the NREL 5-MW's 61.4999 m, which bem.fixed_induction counts as on
    # the tip) stays: CCBlade solves it with F clipped, and so do ROSCO's tables
    on = np.ones(el.s_m.size, bool) if fixed_inductions else (
        (el.s_m > deck.hub_radius_m + 1e-9) & (el.s_m < deck.tip_radius_m - 1e-9))
    s = np.ascontiguousarray(el.s_m[on])
    sigma = 3.0 * el.chord_m[on] / (2.0 * np.pi * s)
    G = el.cl.shape[1]

    def rows(c):
        return np.ascontiguousarray(c[on].reshape(-1, G).ravel())

    cp, ct, cq, flags = K.steady_rotor_coefficients(
        tsr, pitch, float(wind_m_s), s, np.ascontiguousarray(el.radius_m[on]),
        np.ascontiguousarray(el.width_m[on]), np.ascontiguousarray(el.chord_m[on]),
        np.ascontiguousarray(el.twist_rad[on]), sigma,
        rows(el.cl), rows(el.cd), rows(el.cm), el.table.grid.spec, float(deck.air_density_kg_m3),
        float(deck.tip_radius_m), float(deck.hub_radius_m), float(el.precone_rad), float(tilt),
        float(shear_exponent), float(hub_height_m), int(n_sectors), bool(tip_loss), int(hub_mode),
        bool(drag_in_induction), bool(drag_in_induction), bool(tangential_induction), bool(fixed_inductions))
    perf = RotorPerformance(pitch.copy(), tsr.copy(), np.array([float(wind_m_s)]), cp, ct, cq)
    for a in (perf.pitch_rad, perf.tsr, perf.wind_m_s, perf.cp, perf.ct, perf.cq):
        a.setflags(write=False)
    return perf, flags


def compute_cp_table(turbine, tsr_grid, pitch_grid_rad, wind_m_s: float = 11.4, **options) -> RotorPerformance:
    """Steady Cp, Ct, Cq on the grid (rows TSR, columns pitch [rad]) at ``wind_m_s``.

    ``turbine``: a :class:`~wtsim.model.turbine.Turbine`.  Options (keyword):
    ``layout`` ("aerodyn_nodes" default, "structural", "uniform"), ``n_elements``,
    ``n_sectors`` (8), ``shear_exponent`` (0.2), ``hub_height_m`` (TowerHt +
    Twr2Shft), ``polar_method`` ("linear" or "ccblade_spline"), ``tilt_rad``
    (hub lifted positive; default -ShftTilt), ``precone_rad``, ``hub_loss``
    ("off", "aerodyn" = AeroDyn/CCBlade, "report" = eq. 4.31 as printed), ``tip_loss``,
    ``drag_in_induction``, ``tangential_induction``, ``fixed_inductions`` (False: a node
    on the tip radius is solved as CCBlade does, which ROSCO's tables come from; True:
    AeroDyn's a = 1 there, as the time-domain BEM block, :func:`wtsim.dynamics.aero.bem.fixed_induction`)."""
    return compute_cp_table_with_states(turbine, tsr_grid, pitch_grid_rad, wind_m_s, **options)[0]


def cached_cp_table(turbine, tsr_grid, pitch_grid_rad, wind_m_s: float = 11.4, *, key=None,
                    **options) -> RotorPerformance:
    """:func:`compute_cp_table`, computed once and then read from the disk cache
    (``$WTSIM_CACHE_DIR/aero``, :mod:`wtsim.derived_cache`).

    The cache key: the deck's values the surface is computed from (its AeroDyn, AeroDyn
    blade and ElastoDyn inputs as parsed, and the quantities derived from them), the grid,
    the wind speed, the options, ``key`` (what else the caller's surface stands for, e.g.
    the process file's ``aero`` section) and the source of :data:`SOURCE`."""
    deck = turbine.deck
    inputs = ({f.name: getattr(deck, f.name) for f in dataclasses.fields(deck) if f.name not in ("fst_file", "raw")},
              {k: deck.raw.get(k) for k in ("AeroDyn", "AeroDynBlade", "ElastoDyn")})
    tsr, pitch = np.array(tsr_grid, dtype=float), np.array(pitch_grid_rad, dtype=float)
    name = derived_cache.digest(inputs, tsr, pitch, float(wind_m_s), options, key,
                                derived_cache.source_digest(*SOURCE))
    path = derived_cache.cache_dir("aero") / f"cp-{name}.npz"
    stored = derived_cache.load_cached(path)
    if stored is None:
        perf = compute_cp_table(turbine, tsr, pitch, wind_m_s, **options)
        derived_cache.store_cached(path, {f.name: getattr(perf, f.name) for f in dataclasses.fields(perf)})
        return perf
    perf = RotorPerformance(**stored)
    for a in (perf.pitch_rad, perf.tsr, perf.wind_m_s, perf.cp, perf.ct, perf.cq):
        a.setflags(write=False)
    return perf


def write_cp_table(turbine, tsr_spec: str = "2:14:0.25", pitch_spec: str = "-1:20:0.5",
                   out: str | Path = "Cp_Ct_Cq.txt", wind_m_s: float = 11.4, title: str | None = None,
                   **options) -> RotorPerformance:
    """Compute the surface on "start:stop:step" grids (TSR [-], pitch [deg]) and write it
    to ``out`` in ROSCO's format; returns the surface.  ``turbine``: as :func:`compute_cp_table`."""
    tsr = parse_range_spec(tsr_spec)
    pitch_deg = parse_range_spec(pitch_spec)
    perf = compute_cp_table(turbine, tsr, np.radians(pitch_deg), wind_m_s, **options)
    name = title or getattr(turbine.process, "name", None) or "wind turbine"
    write_rotor_performance(out, perf, f"{name} (wtsim steady BEM)")
    return perf

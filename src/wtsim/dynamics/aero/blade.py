"""Blade discretisation for the BEM model: AeroDyn blade stations onto N elements.

Part of the aerodynamic conversion system (report section 4.2): the rotor is cut
into N annuli, one per blade element, each carrying one induction state (eq.
4.28).  The element layout follows the structural blade model of report section
4.1.2 (figure 4.5): a flange element plus N-1 lumped elements of span
S = S_b / (N - 1) (S_b: blade span from root to tip), whose load points lie at
0, S, 2S, ..., S_b.  The aerodynamic loads of an element are integrated over the
span interval that the structural model attributes to it:

    element 1 (flange)   [0, S/2]                 centre S/4
    element j = 2..N-1   [(j - 3/2) S, (j - 1/2) S] centre (j - 1) S
    element N (tip)      [S_b - S/2, S_b]          centre S_b - S/4

so the element loads (per unit span, evaluated at the interval centre, times the
interval width) map one-to-one onto the structural load points.  The report's
typical value is N = 14, the default here; N is configurable (>= 3).  Two more
layouts are offered: ``"uniform"`` (N equal intervals, centres in their middle)
and ``"aerodyn_nodes"`` (the AeroDyn stations themselves, all of them, with
trapezoidal weights: AeroDyn's line mesh of loads per unit length, linear between
its nodes; where the stations stop short of the root or the tip, a zero load there,
as CCBlade integrates).  A station on the tip or hub radius has AeroDyn's fixed
inductions in the BEM (:func:`wtsim.dynamics.aero.bem.fixed_induction`); the C_P
table, which follows CCBlade, leaves such stations out.

Geometry: ``span`` is measured from the blade root along the (coned) pitch axis,
as AeroDyn's ``BlSpn``; ``s = R_hub + span`` is the distance from the rotor apex
along the blade (CCBlade's ``r``); the radius in the plane of rotation is
``r = s cos(precone)`` (precone as ElastoDyn's ``PreCone``: positive tilts the
blade downwind; the NREL 5-MW has -2.5 deg, upwind).  The tip radius ``R_tip``
and hub radius ``R_hub`` are along the blade as well (ElastoDyn ``TipRad``,
``HubRad``).

References: OpenFAST AeroDyn 15 blade input, ElastoDyn (coning), NREL CCBlade
(``thrustTorque`` integration), report section 4.1.2.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wtsim.dynamics.aero.airfoils import (PolarTable, aoa_grid, polars_from_af_data, resample_polars,
                                          section_properties, section_ua, ua_coefficients_from_af_data)

__all__ = ["BladeStations", "BladeElements", "blade_stations_from_deck", "element_layout",
           "discretise_blade", "polar_table_from_deck", "ua_from_deck"]


@dataclass(frozen=True, eq=False)
class BladeStations:
    """AeroDyn blade stations: span from the root [m], chord [m], twist [rad], 0-based airfoil index."""

    span_m: np.ndarray
    chord_m: np.ndarray
    twist_rad: np.ndarray
    af_index: np.ndarray
    hub_radius_m: float
    tip_radius_m: float
    precone_rad: float


@dataclass(frozen=True, eq=False)
class BladeElements:
    """One blade cut into N elements (all arrays of length N).

    ``s_m``: distance from the apex along the blade; ``span_m = s - R_hub``;
    ``radius_m = s cos(precone)``; ``width_m``: span of the element along the blade
    (integration weight); ``cl/cd/cm``: blended polars (N, n_grid) on ``table.grid``.
    """

    layout: str
    span_m: np.ndarray
    s_m: np.ndarray
    radius_m: np.ndarray
    width_m: np.ndarray
    chord_m: np.ndarray
    twist_rad: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    cm: np.ndarray
    hub_radius_m: float
    tip_radius_m: float
    precone_rad: float
    table: PolarTable
    ua: np.ndarray | None = None          # (10, N) unsteady-airfoil coefficients, airfoils.UA_ROWS
    ua_on: np.ndarray | None = None       # (N,) elements taking part in the unsteady-airfoil model

    @property
    def n(self) -> int:
        return int(self.s_m.size)


def blade_stations_from_deck(deck) -> BladeStations:
    """Blade stations of blade 1 from ``DeckData.raw['AeroDynBlade']`` (all blades alike)."""
    bl = deck.raw["AeroDynBlade"]
    if isinstance(bl, list):
        bl = bl[0]
    span = np.asarray(bl["BlSpn"], float)
    return BladeStations(span, np.asarray(bl["BlChord"], float), np.radians(np.asarray(bl["BlTwist"], float)),
                         np.asarray(bl["BlAFID"], int) - 1, float(deck.hub_radius_m),
                         float(deck.tip_radius_m), float(deck.precone_rad))


def polar_table_from_deck(deck, method: str = "linear", grid=None) -> PolarTable:
    ad = deck.raw["AeroDyn"]
    names = [str(n) for n in ad.get("AFNames", [])] or None
    if names:
        names = [n.replace("\\", "/").rsplit("/", 1)[-1] for n in names]
    return resample_polars(polars_from_af_data(ad["af_data"], names), grid or aoa_grid(), method)


def ua_from_deck(deck) -> tuple[np.ndarray, np.ndarray]:
    """Per-airfoil unsteady-airfoil coefficients of the deck's AeroDyn airfoil files
    (see :func:`wtsim.dynamics.aero.airfoils.ua_coefficients_from_af_data`)."""
    ad = deck.raw["AeroDyn"]
    return ua_coefficients_from_af_data(ad["af_data"], flookup=bool(ad.get("FLookup", True)))


def element_layout(blade_span_m: float, n_elements: int = 14, layout: str = "structural",
                   station_span_m=None, span0_m: float = 0.0):
    """(centre spans, widths) of the elements along the blade [m], spans from the root."""
    if layout == "structural":
        n = int(n_elements)
        if n < 3:
            raise ValueError("the structural layout needs n_elements >= 3")
        S = blade_span_m / (n - 1)
        centres = np.concatenate([[S / 4], S * np.arange(1, n - 1), [blade_span_m - S / 4]])
        widths = np.concatenate([[S / 2], np.full(n - 2, S), [S / 2]])
        return span0_m + centres, widths
    if layout == "uniform":
        n = int(n_elements)
        if n < 1:
            raise ValueError("n_elements must be >= 1")
        w = blade_span_m / n
        return span0_m + (np.arange(n) + 0.5) * w, np.full(n, w)
    if layout == "aerodyn_nodes":
        if station_span_m is None:
            raise ValueError("the aerodyn_nodes layout needs the station spans")
        st = np.asarray(station_span_m, float)
        end = span0_m + blade_span_m
        keep = (st >= span0_m - 1e-9) & (st <= end + 1e-9)
        st = st[keep]
        # zero-load end points where the stations stop short of the root or the tip
        lo = [span0_m] if st[0] > span0_m + 1e-9 else []
        hi = [end] if st[-1] < end - 1e-9 else []
        full = np.concatenate([lo, st, hi])
        wfull = np.zeros(full.size)
        seg = np.diff(full)
        wfull[:-1] += 0.5 * seg
        wfull[1:] += 0.5 * seg
        return st, wfull[len(lo):full.size - len(hi)]
    raise ValueError(f"unknown element layout {layout!r} (structural, uniform, aerodyn_nodes)")


def discretise_blade(stations: BladeStations, table: PolarTable, n_elements: int = 14,
                     layout: str = "structural", ua=None) -> BladeElements:
    """Cut the blade of ``stations`` into elements; section properties from :func:`section_properties`."""
    blade_span = stations.tip_radius_m - stations.hub_radius_m
    if blade_span <= 0:
        raise ValueError("tip radius must exceed hub radius")
    span, width = element_layout(blade_span, n_elements, layout, stations.span_m)
    chord, twist, cl, cd, cm = section_properties(stations.span_m, stations.chord_m, stations.twist_rad,
                                                  stations.af_index, table, span)
    s = stations.hub_radius_m + span
    ua_el = ua_on = None
    if ua is not None:
        ua_el, ua_on = section_ua(stations.span_m, stations.af_index, ua[0], ua[1], span)
    return BladeElements(layout, span, s, s * np.cos(stations.precone_rad), width, chord, twist,
                         cl, cd, cm, stations.hub_radius_m, stations.tip_radius_m,
                         stations.precone_rad, table, ua_el, ua_on)

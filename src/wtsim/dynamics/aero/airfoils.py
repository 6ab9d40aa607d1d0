"""Airfoil polars and blade-element section properties for the BEM model.

Part of the aerodynamic conversion system (report section 4.2): the lift, drag
and pitching-moment coefficients C_L(alpha), C_D(alpha), C_M(alpha) that enter the
element loads of eq. (4.35) and the induction equations (4.15, 4.28).

* Polars come from the AeroDyn airfoil files as openfast_io reads them
  (``DeckData.raw['AeroDyn']['af_data']``: per airfoil a list of tables with
  ``Alpha`` [deg], ``Cl``, ``Cd``, ``Cm``).  With several Reynolds-number tables
  the one nearest to a reference Reynolds number is taken (the centre table when
  none is given, as the ROSCO toolbox does); there is no Reynolds interpolation.
* Every polar is resampled once, at build time, onto ONE common angle-of-attack
  grid covering -180..180 deg: fine (0.1 deg) in -40..40 deg, coarse (1 deg)
  outside.  The grid is piecewise uniform, so the compiled kernels find the
  interval by arithmetic (:func:`aoa_locate`), never by search.  Resampling is
  linear interpolation of the tabulated points (AeroDyn's ``InterpOrd = 1``), so
  on the grid the lookup reproduces the piecewise-linear polar to within the
  0.1 deg spacing.  Optionally (``method="ccblade_spline"``) the polar is first
  passed through the smoothing spline CCBlade fits (cubic in alpha, smoothing
  s = 0.1 for C_L, 0.001 for C_D, 1e-4 for C_M), to reproduce CCBlade results.
* Section properties at arbitrary element positions: chord and twist are
  interpolated linearly in span between the AeroDyn blade stations; the polar of
  an element between two stations is the span-weighted blend of the two
  stations' polars (AeroDyn's ``BlAFID`` names one airfoil per station; where
  neighbouring stations carry different airfoils the element between them gets
  the linear blend, coefficient by coefficient).  At a station the blend is that
  station's own polar.

References: OpenFAST AeroDyn 15 airfoil input (AirfoilInfo), NREL CCBlade
(``CCAirfoil``), Ning 2014 (Wind Energy 17, 1327-1345).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

__all__ = ["AoaGrid", "Polar", "PolarTable", "aoa_grid", "polars_from_af_data",
           "resample_polars", "section_properties", "aoa_locate", "polar_lookup"]


# --------------------------------------------------------------------- the grid
@dataclass(frozen=True, eq=False)
class AoaGrid:
    """Piecewise-uniform angle-of-attack grid [rad] and its packed description.

    ``spec`` = (fine_lo, fine_hi, d_coarse, d_fine, i_fine_lo, i_fine_hi, n) is
    what the kernels need to locate an angle (:func:`aoa_locate`).
    """

    alpha_rad: np.ndarray
    spec: np.ndarray

    @property
    def n(self) -> int:
        return int(self.alpha_rad.size)


def aoa_grid(fine_step_deg: float = 0.1, coarse_step_deg: float = 1.0,
             fine_limit_deg: float = 40.0) -> AoaGrid:
    """The common grid: -180..-lim by ``coarse``, -lim..lim by ``fine``, lim..180 by ``coarse``."""
    n_c = (180.0 - fine_limit_deg) / coarse_step_deg
    n_f = 2.0 * fine_limit_deg / fine_step_deg
    if abs(n_c - round(n_c)) > 1e-9 or abs(n_f - round(n_f)) > 1e-9 or not 0 < fine_limit_deg < 180:
        raise ValueError("grid steps must divide the coarse and fine ranges exactly")
    n_c, n_f = int(round(n_c)), int(round(n_f))
    lo = np.linspace(-180.0, -fine_limit_deg, n_c + 1)
    mid = np.linspace(-fine_limit_deg, fine_limit_deg, n_f + 1)
    hi = np.linspace(fine_limit_deg, 180.0, n_c + 1)
    deg = np.concatenate([lo, mid[1:], hi[1:]])
    spec = np.array([np.radians(-fine_limit_deg), np.radians(fine_limit_deg),
                     np.radians(coarse_step_deg), np.radians(fine_step_deg),
                     n_c, n_c + n_f, deg.size], dtype=np.float64)
    return AoaGrid(np.radians(deg), spec)


@njit(cache=True, inline="always")
def aoa_locate(alpha, spec):
    """(interval index i, fraction f, interval width h) of ``alpha`` [rad] on the grid.

    ``alpha`` is first wrapped to [-pi, pi).
    """
    a = alpha
    if a < -np.pi or a >= np.pi:
        a = (alpha + np.pi) % (2.0 * np.pi) - np.pi
    f_lo = spec[0]
    f_hi = spec[1]
    dc = spec[2]
    df = spec[3]
    i_lo = int(spec[4])
    i_hi = int(spec[5])
    n = int(spec[6])
    if a < f_lo:
        t = (a + np.pi) / dc
        i = int(t)
        if i > i_lo - 1:
            i = i_lo - 1
        if i < 0:
            i = 0
        return i, t - i, dc
    if a < f_hi:
        t = (a - f_lo) / df
        i = int(t)
        if i > i_hi - i_lo - 1:
            i = i_hi - i_lo - 1
        return i + i_lo, t - i, df
    t = (a - f_hi) / dc
    i = int(t)
    if i > n - 2 - i_hi:
        i = n - 2 - i_hi
    return i + i_hi, t - i, dc


@njit(cache=True, inline="always")
def polar_lookup(alpha, cl, cd, cm, spec):
    """C_L, C_D, C_M and the slopes dC_L/dalpha, dC_D/dalpha [1/rad] at ``alpha``.

    ``cl``, ``cd``, ``cm`` are one element's rows on the common grid.
    """
    i, f, h = aoa_locate(alpha, spec)
    c0 = cl[i]
    c1 = cl[i + 1]
    d0 = cd[i]
    d1 = cd[i + 1]
    m0 = cm[i]
    return (c0 + f * (c1 - c0), d0 + f * (d1 - d0), m0 + f * (cm[i + 1] - m0),
            (c1 - c0) / h, (d1 - d0) / h)


# ----------------------------------------------------------------- the polars
@dataclass(frozen=True, eq=False)
class Polar:
    """One airfoil table: angle of attack [rad] with C_L, C_D, C_M."""

    name: str
    alpha_rad: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    cm: np.ndarray
    reynolds: float = 0.0


def polars_from_af_data(af_data, names=None, reynolds: float | None = None) -> list[Polar]:
    """Polars from openfast_io's ``af_data`` (one list of tables per airfoil file)."""
    out = []
    for i, tables in enumerate(af_data):
        tabs = tables if isinstance(tables, (list, tuple)) else [tables]
        if len(tabs) > 1:
            if reynolds:
                res = np.array([float(t["Re"]) for t in tabs])
                tab = tabs[int(np.argmin(np.abs(res - reynolds)))]
            else:
                tab = tabs[len(tabs) // 2]
        else:
            tab = tabs[0]
        alpha = np.radians(np.asarray(tab["Alpha"], dtype=float))
        cl = np.asarray(tab["Cl"], dtype=float)
        cd = np.asarray(tab["Cd"], dtype=float)
        cm = np.asarray(tab["Cm"], dtype=float) if tab.get("Cm") is not None and len(tab["Cm"]) else np.zeros_like(cl)
        if not (alpha.size == cl.size == cd.size == cm.size) or alpha.size < 1:
            raise ValueError(f"airfoil {i}: Alpha/Cl/Cd/Cm lengths differ")
        if alpha.size > 1 and np.any(np.diff(alpha) < 0):
            raise ValueError(f"airfoil {i}: angles of attack must increase")
        name = str(names[i]) if names is not None and i < len(names) else f"airfoil{i + 1}"
        out.append(Polar(name, alpha, cl, cd, cm, float(tab.get("Re", 0.0) or 0.0)))
    return out


UA_ROWS = ("alpha0_rad", "cn_alpha_per_rad", "cd0", "eta_e", "t_f0", "t_p", "a1", "a2", "b1", "b2")
"""Unsteady-airfoil coefficients per airfoil / element, in this row order (AeroDyn
airfoil-file names: alpha0, C_nalpha, Cd0, eta_e, T_f0, T_p, A1, A2, b1, b2)."""
UA_DEFAULTS = {"T_f0": 3.0, "T_p": 1.7, "A1": 0.3, "A2": 0.7, "b1": 0.14, "b2": 0.53}
"""AeroDyn's values for "Default" entries (AirfoilInfo.f90, CalculateUACoeffs)."""


def ua_coefficients_from_af_data(af_data, flookup: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Unsteady-airfoil coefficients of each airfoil file (openfast_io ``af_data``):
    ((n_af, 10) array in :data:`UA_ROWS` order, (n_af,) enabled flags).

    An airfoil takes part when its table includes UA data and has a lift slope
    (C_nalpha > 0; the NREL 5-MW cylinders have 0 and stay quasi-steady, as in
    AeroDyn where their unsteady output equals the static one).  ``flookup``: eta_e
    is set to 1 as AeroDyn does with FLookup = True.  alpha0 and C_nalpha must be
    numbers ("Default", i.e. fitted from the polar, is not supported: an error)."""
    rows, on = [], []
    for i, tables in enumerate(af_data):
        tabs = tables if isinstance(tables, (list, tuple)) else [tables]
        tab = tabs[len(tabs) // 2] if len(tabs) > 1 else tabs[0]
        incl = tab.get("InclUAdata", False)
        incl = incl if isinstance(incl, bool) else str(incl).strip('"').lower().startswith("t")

        def num(key, default=None):
            v = tab.get(key, default)
            if isinstance(v, str):
                if v.strip('"').lower() == "default" and key in UA_DEFAULTS:
                    return UA_DEFAULTS[key]
                try:
                    return float(v.strip('"'))
                except ValueError:
                    raise ValueError(f"airfoil {i + 1}: UA coefficient {key} = {v!r} is not a number") from None
            return float(v) if v is not None else float(UA_DEFAULTS.get(key, 0.0))

        if not incl:
            rows.append(np.zeros(len(UA_ROWS)))
            on.append(False)
            continue
        cna = num("C_nalpha")
        eta = 1.0 if flookup else num("eta_e")
        rows.append(np.array([np.radians(num("alpha0")), cna, num("Cd0"), eta, num("T_f0"), num("T_p"),
                              num("A1"), num("A2"), num("b1"), num("b2")]))
        on.append(cna > 0.0)
    return np.array(rows, dtype=float), np.array(on, dtype=bool)


def _periodic_extend(alpha, values):
    """Tabulated points repeated at -2pi and +2pi, duplicates at +-180 deg removed."""
    a = np.asarray(alpha, float)
    keep = np.ones(a.size, bool)
    # drop exact duplicates of an angle (keep the first)
    keep[1:] = np.diff(a) > 0
    a = a[keep]
    vs = [np.asarray(v, float)[keep] for v in values]
    span = 2.0 * np.pi
    ax = np.concatenate([a - span, a, a + span])
    vx = [np.concatenate([v, v, v]) for v in vs]
    order = np.argsort(ax, kind="stable")
    ax = ax[order]
    vx = [v[order] for v in vx]
    ok = np.ones(ax.size, bool)
    ok[1:] = np.diff(ax) > 1e-12
    return ax[ok], [v[ok] for v in vx]


def _resample_one(p: Polar, grid: AoaGrid, method: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    g = grid.alpha_rad
    if p.alpha_rad.size == 1:
        return (np.full(g.size, p.cl[0]), np.full(g.size, p.cd[0]), np.full(g.size, p.cm[0]))
    if method == "linear":
        ax, (cl, cd, cm) = _periodic_extend(p.alpha_rad, (p.cl, p.cd, p.cm))
        return np.interp(g, ax, cl), np.interp(g, ax, cd), np.interp(g, ax, cm)
    if method == "ccblade_spline":
        from scipy.interpolate import RectBivariateSpline
        a = p.alpha_rad
        kx = min(a.size - 1, 3)
        re = np.array([1e1, 1e15])
        out = []
        for v, s in ((p.cl, 0.1), (p.cd, 0.001), (p.cm, 0.0001)):
            sp = RectBivariateSpline(a, re, np.c_[v, v], kx=kx, ky=1, s=s)
            out.append(sp.ev(np.clip(g, a[0], a[-1]), np.full(g.size, 1e6)))
        return out[0], out[1], out[2]
    raise ValueError(f"unknown polar resampling method {method!r} (linear, ccblade_spline)")


@dataclass(frozen=True, eq=False)
class PolarTable:
    """All airfoils of a blade on the common grid: arrays (n_airfoils, n_grid)."""

    grid: AoaGrid
    names: tuple[str, ...]
    cl: np.ndarray
    cd: np.ndarray
    cm: np.ndarray


def resample_polars(polars: list[Polar], grid: AoaGrid | None = None,
                    method: str = "linear") -> PolarTable:
    grid = grid or aoa_grid()
    rows = [_resample_one(p, grid, method) for p in polars]
    cl = np.array([r[0] for r in rows])
    cd = np.array([r[1] for r in rows])
    cm = np.array([r[2] for r in rows])
    return PolarTable(grid, tuple(p.name for p in polars), cl, cd, cm)


# ------------------------------------------------------- section properties
def section_properties(station_span_m, station_chord_m, station_twist_rad, station_af_index,
                       table: PolarTable, element_span_m):
    """Chord [m], twist [rad] and blended polars (n_elem, n_grid) x 3 at element spans.

    ``station_*`` are the AeroDyn blade stations (span from the blade root along
    the pitch axis), ``station_af_index`` 0-based airfoil numbers into ``table``.
    Between two stations i and i+1 with weight w = (s - s_i)/(s_{i+1} - s_i):
    chord, twist and each coefficient are (1 - w) x station i + w x station i+1.
    Outside the station range the end station's values are used.
    """
    sp = np.asarray(station_span_m, float)
    ch = np.asarray(station_chord_m, float)
    tw = np.asarray(station_twist_rad, float)
    af = np.asarray(station_af_index, int)
    if np.any(np.diff(sp) <= 0):
        raise ValueError("blade station spans must strictly increase")
    if af.min() < 0 or af.max() >= table.cl.shape[0]:
        raise ValueError("blade station airfoil index out of range")
    e = np.asarray(element_span_m, float)
    chord = np.interp(e, sp, ch)
    twist = np.interp(e, sp, tw)
    a0, a1, w = station_blend(sp, af, e)
    blend = [(1.0 - w) * t[a0] + w * t[a1] for t in (table.cl, table.cd, table.cm)]
    return chord, twist, blend[0], blend[1], blend[2]


def station_blend(station_span_m, station_af_index, element_span_m):
    """(airfoil index below, airfoil index above, weight (n, 1)) of each element between
    its two neighbouring stations, as :func:`section_properties` blends them."""
    sp = np.asarray(station_span_m, float)
    af = np.asarray(station_af_index, int)
    e = np.asarray(element_span_m, float)
    j = np.clip(np.searchsorted(sp, e, side="right") - 1, 0, sp.size - 2)
    w = np.clip((e - sp[j]) / (sp[j + 1] - sp[j]), 0.0, 1.0)[:, None]
    return af[j], af[j + 1], w


def section_ua(station_span_m, station_af_index, ua_rows, ua_on, element_span_m):
    """Unsteady-airfoil coefficients at the elements ((10, n) in :data:`UA_ROWS` order,
    enabled flags (n,)): blended with the polars' weights; an element takes part only
    when both neighbouring airfoils do."""
    a0, a1, w = station_blend(station_span_m, station_af_index, element_span_m)
    ua = (1.0 - w) * ua_rows[a0] + w * ua_rows[a1]
    return np.ascontiguousarray(ua.T), ua_on[a0] & ua_on[a1]

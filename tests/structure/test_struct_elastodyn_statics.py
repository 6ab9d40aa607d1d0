"""Verification: the blade's equilibrium deflection of a working point against ElastoDyn's
assumed-mode model under the same loads.

ElastoDyn (OpenFAST ``ElastoDyn.f90``, routine ``Coeff``) represents a blade by the deck's
polynomial mode shapes (BldFl1Sh, BldFl2Sh, BldEdgSh: coefficients of x^2..x^6), their
curvature along the structurally twisted flap / edge directions ("twisted shape
functions"), generalized stiffnesses int EI (phi'')^2 ds and the centrifugal stiffening
Omega^2 int N(s) phi'^2 ds with N(s) = int_s^L m (R_hub + sigma) d sigma.  Here that model
is solved statically (K q = Q) under the working point's mean loads -- the BEM's element
loads, the weight component along the tilted shaft and the centrifugal load normal to the
coned blade -- and compared with the tip deflection of wtsim's lumped, reduced, multi-blade
model at the same working point.

It shows that the two structural models agree.  (It kept the search for the former 20 m/s
OoPDefl1 gap to OpenFAST on the loads, where it was: AeroDyn's fixed inductions on the tip
node, module docstring of ``test_struct_closed_loop.py``.)
"""
from __future__ import annotations

import numpy as np
import pytest

from wtsim.dynamics.aero.bem_block import BEMAero
from wtsim.model.derive import working_point_set


def _cumint(f, ds):
    return np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * ds)])


def elastodyn_static_tip(turbine, fn, fl, load_span, load_width, omega, pitch):
    """(OoP, IP along yc) tip deflection of ElastoDyn's 2 flap + 1 edge mode blade model."""
    raw = turbine.deck.raw
    ed = raw["ElastoDyn"]
    bl = raw["ElastoDynBlade"]
    bl = bl[0] if isinstance(bl, list) else bl
    hub = float(ed["HubRad"])
    L = float(ed["TipRad"]) - hub
    x = np.asarray(bl["BlFract"], float) * L
    s = np.linspace(0.0, L, 3001)
    ds = s[1] - s[0]
    m = np.interp(s, x, np.asarray(bl["BMassDen"], float) * float(bl.get("AdjBlMs", 1.0)))
    eif = np.interp(s, x, np.asarray(bl["FlpStff"], float) * float(bl.get("AdjFlSt", 1.0)))
    eie = np.interp(s, x, np.asarray(bl["EdgStff"], float) * float(bl.get("AdjEdSt", 1.0)))
    th = pitch + np.interp(s, x, np.radians(np.asarray(bl["StrcTwst"], float)))
    g = m * (hub + s)
    N = _cumint(g[::-1], ds)[::-1]                       # int_s^L m (R_hub + sigma) d sigma
    flap = np.stack([np.cos(th), np.sin(th)])           # (out of plane, direction of motion)
    edge_te = np.stack([np.sin(th), -np.cos(th)])        # edgewise, towards the trailing edge
    xx = s / L

    def curvature(key):
        c = [float(v) for v in bl[key]]
        return sum(c[i - 2] * i * (i - 1) * xx ** (i - 2) for i in range(2, 7)) / L ** 2

    modes = [(curvature("BldFl1Sh"), flap, eif), (curvature("BldFl2Sh"), flap, eif),
             (curvature("BldEdgSh"), edge_te, eie)]
    disp, slope = [], []
    for k, d, _ in modes:
        sl = np.stack([_cumint(k * d[0], ds), _cumint(k * d[1], ds)])
        slope.append(sl)
        disp.append(np.stack([_cumint(sl[0], ds), _cumint(sl[1], ds)]))
    beta = float(turbine.deck.precone_rad)
    tilt = abs(float(turbine.deck.shaft_tilt_rad))
    q_extra = m * (turbine.deck.gravity_m_s2 * np.sin(tilt) - omega ** 2 * (hub + s) * np.sin(beta)) * np.cos(beta)
    K = np.zeros((3, 3))
    Q = np.zeros(3)
    for i, (ki, _, ei) in enumerate(modes):
        for j, (kj, _, _) in enumerate(modes):
            if (i < 2) == (j < 2):                       # flap-flap and edge-edge blocks only
                kk = ei * ki * kj + omega ** 2 * N * (slope[i] * slope[j]).sum(0)
                K[i, j] = np.sum(0.5 * (kk[1:] + kk[:-1]) * ds)
        Q[i] = ((fn * load_width) @ np.interp(load_span, s, disp[i][0])
                + (fl * load_width) @ np.interp(load_span, s, disp[i][1])
                + np.sum(0.5 * ((q_extra * disp[i][0])[1:] + (q_extra * disp[i][0])[:-1]) * ds))
    q = np.linalg.solve(K, Q)
    tip = sum(q[i] * disp[i][:, -1] for i in range(3))
    return float(tip[0]), float(-tip[1])


@pytest.mark.parametrize("index", [8, 10, 13, 16])
def test_working_point_tip_deflection_matches_elastodyn_assumed_modes(nrel5mw, index):
    """Working points 8.4 m/s (pitch 0), 11.4 m/s (rated), 15 m/s (10.4 deg) and 21.5 m/s
    (19.1 deg): wtsim's collective out-of-plane tip deflection within 4 % of ElastoDyn's
    assumed-mode statics under the same loads (the modal model is a little stiffer: a
    Ritz model with three shapes), the in-plane one within 10 %."""
    wps = working_point_set(nrel5mw, blade_torsion="elastodyn")
    p = wps.points[index]
    eb, eta = wps.ebar[index], wps.etabar[index]
    n = int(wps.meta["n_blade_elements"])
    fn = eb[wps.input_index("elem_normal")[:n]]
    fl = eb[wps.input_index("elem_lead")[:n]]
    st = BEMAero.elements_from_turbine(nrel5mw, n, "structural")
    oop, ip = elastodyn_static_tip(nrel5mw, fn, fl, st.span_m, st.width_m, p.omega_rad_s, p.pitch_rad)
    got_oop = float(eta[wps.output_index("blade_tip_oop")[0]])
    got_ip = float(eta[wps.output_index("blade_tip_ip")[0]])
    assert oop > 0.5 and ip < 0.0
    assert got_oop == pytest.approx(oop, rel=0.04), (p.wind_m_s, got_oop, oop)
    assert got_ip == pytest.approx(ip, rel=0.10), (p.wind_m_s, got_ip, ip)

"""Working-point set (build time, cache, ``wtsim linearize`` output) and the equilibrium
assessment against the OpenFAST steady means.

Reference: ../shared/reference/openfast_nrel5mw_rosco_steady.csv (rows 8 and 11.4 m/s: mean
RotSpeed, BldPitch1, TTDspFA, OoPDefl1, TwrBsMyt, RootMyc1).
"""
from __future__ import annotations

import csv
import time

import numpy as np
import pytest

from conftest import steady_reference
from wtsim.dynamics.structure.assembly import assemble, equilibrium, mean_aero_loads
from wtsim.dynamics.structure.from_deck import structure_from_turbine
from wtsim.dynamics.structure.mbc import to_fixed_frame
from wtsim.dynamics.structure.working_points import WorkingPointSet
from wtsim.model.derive import default_working_points, linearize, working_point_set


@pytest.mark.slow
def test_struct_default_set_builds_within_two_minutes_and_caches(nrel5mw, tmp_path, monkeypatch):
    monkeypatch.setenv("WTSIM_CACHE_DIR", str(tmp_path / "cache"))
    t0 = time.perf_counter()
    wps = working_point_set(nrel5mw)
    elapsed = time.perf_counter() - t0
    assert elapsed < 120.0, elapsed
    regimes = [p.regime for p in wps.points]
    assert regimes.count("startup") >= 3 and regimes.count("partial") >= 3 and regimes.count("full") >= 4
    assert wps.n_states == 53
    # discrete models are stable (the free rotor is the one eigenvalue on the unit circle)
    for F in wps.F:
        mu = np.sort(np.abs(np.linalg.eigvals(F)))
        assert mu[-1] == pytest.approx(1.0, abs=1e-7) and mu[-2] < 1.0 - 1e-6
    # rated working point: the mean shaft torque carries the mean rotor torque
    i = [k for k, p in enumerate(wps.points) if p.regime == "partial"][-1]
    lss = wps.etabar[i][wps.output_index("lss_torque")[0]]
    hss = wps.ebar[i][wps.input_index("hss_torque")[0]]
    assert lss == pytest.approx(hss * wps.meta["gearbox_ratio"], rel=1e-9)
    # a second build is a cache hit with the same content
    t0 = time.perf_counter()
    again = working_point_set(nrel5mw)
    assert time.perf_counter() - t0 < 10.0
    assert np.array_equal(again.F, wps.F) and np.array_equal(again.etabar, wps.etabar)
    assert len(list((tmp_path / "cache" / "structure").glob("wps-*.npz"))) == 1


def test_struct_linearize_writes_the_set(nrel5mw, tmp_path, monkeypatch):
    monkeypatch.setenv("WTSIM_CACHE_DIR", str(tmp_path / "cache"))
    pts = default_working_points(nrel5mw)
    pts = [p for p in pts if p.regime == "startup"][-1:] + [p for p in pts if p.regime == "partial"][::2] + \
        [p for p in pts if p.regime == "full"][:2]
    wps, path = linearize(nrel5mw, tmp_path / "out", points=pts)
    back = WorkingPointSet.load(path)
    assert np.array_equal(back.G, wps.G) and back.output_names == wps.output_names
    with open(tmp_path / "out" / "working_points.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(pts)
    assert [r["regime"] for r in rows][0] == "startup"
    ttd = [float(r["TTDspFA_m"]) for r in rows]
    # tower-top deflection grows with the thrust through partial load and falls in full load
    n_pa = sum(p.regime == "partial" for p in pts)
    assert ttd[n_pa] > ttd[1] > ttd[0] and ttd[-1] < ttd[n_pa]


@pytest.mark.parametrize("wind", [8.0, 11.4])
def test_struct_equilibrium_compliance_vs_openfast(nrel5mw, wind):
    """Equilibrium of the structure under the steady BEM loads at OpenFAST's mean rotor speed and
    pitch.  The BEM loads are not this module's (they run ~6 % above AeroDyn's here), so the
    structural compliances are compared: blade tip deflection per root moment (OoPDefl1 /
    RootMyc1) within 5 %, tower-top deflection per base moment (TTDspFA / TwrBsMyt) within 10 %
    (ElastoDyn's two assumed tower modes are stiffer than the beam), and the moments per rotor
    thrust within 10 %."""
    ref = steady_reference()[wind]
    sd = structure_from_turbine(nrel5mw)
    om, th = ref["RotSpeed"] * np.pi / 30, np.radians(ref["BldPitch1"])
    loads = mean_aero_loads(nrel5mw, wind, om, th, sd.blade.n_elements)
    pm = assemble(sd, om, th, 0.0, loads=loads)
    nr = to_fixed_frame(pm)
    eta = nr.Cq @ equilibrium(nr)
    on = pm.output_names

    def g(name):
        return eta[on.index(name)]

    oop, myc = g("blade_tip_oop"), g("blade_root_myc") / 1e3
    ttd, myt = g("tower_top_disp_fa"), g("tower_base_my") / 1e3
    assert oop / myc == pytest.approx(ref["OoPDefl1"] / ref["RootMyc1"], rel=0.05)
    assert ttd / myt == pytest.approx(ref["TTDspFA"] / ref["TwrBsMyt"], rel=0.10)
    thrust = loads["thrust"] / 1e3
    ref_thrust = ref["RotThrust"] - 94.0           # RotThrust includes ~94 kN of rotor weight (README)
    assert myt / thrust == pytest.approx(ref["TwrBsMyt"] / ref_thrust, rel=0.10)
    assert myc / thrust == pytest.approx(ref["RootMyc1"] / ref_thrust, rel=0.10)


@pytest.mark.parametrize("wind, pitch_deg", [(11.4, 0.0), (20.0, 17.05)])
def test_struct_elastic_cone_angles_integrate_to_the_tip_deflection(nrel5mw, wind, pitch_deg):
    """The elastic cone angles (``elem_cone_angle``, the bending slope of each element's bar
    towards downwind, which the BEM adds to the precone) are the kinematics of the same
    deflection as ``blade_tip_oop``: the tip deflection is the sum of the bar rotations times
    the bar lengths (the element widths: S/2 at both ends, S between) plus the out-of-plane
    shear of the translation springs (0.05 % of it here).  Each rotation is the full chain of
    the blade's joints inboard of the bar, so the slope grows from root to tip."""
    ref = steady_reference()[wind]
    sd = structure_from_turbine(nrel5mw, blade_torsion="elastodyn")
    om, th = ref["RotSpeed"] * np.pi / 30, np.radians(pitch_deg)
    pm = assemble(sd, om, th, 0.0, loads=mean_aero_loads(nrel5mw, wind, om, th, sd.blade.n_elements))
    nr = to_fixed_frame(pm)
    eta = nr.Cq @ equilibrium(nr)
    on = pm.output_names
    sel = [i for i, nm in enumerate(on) if nm == "elem_cone_angle" and nr.output_mbc[i] == 0]
    cone = eta[sel][np.argsort(nr.output_slot[sel])]
    tip = eta[[i for i, nm in enumerate(on) if nm == "blade_tip_oop" and nr.output_mbc[i] == 0][0]]
    assert cone.size == sd.blade.n_elements
    assert np.all(np.diff(cone) >= -1e-9) and cone[-1] > 0.02
    assert float(cone @ sd.blade.load_width_m) == pytest.approx(tip, rel=0.005)

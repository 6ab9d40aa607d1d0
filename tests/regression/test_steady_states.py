"""Closed-loop steady states against OpenFAST + ROSCO on the same deck.

Reference: ../shared/reference/openfast_nrel5mw_rosco_steady.csv (OpenFAST v5.0.0,
NREL-5MW onshore deck of rosco 2.10.6, ROSCO 2.10.6; means over the last 30 s of
150 s).  wtsim's plant here is the rigid rotor of the foundation issue, so the
tolerances are those the issue sets for it: ROSCO 2 % rotor speed, 5 % power,
1.0 deg pitch; built-in baseline 3 % / 6 % / 1.5 deg.  11.4 m/s is reported only
(ROSCO peak shaving; the rigid model lacks blade flexibility), and 13 m/s is not
used (limit cycle in the reference).
"""
from __future__ import annotations

import numpy as np
import pytest

from conftest import make_run, steady_reference
from wtsim.session import simulate

TOL = {"rosco": (0.02, 0.05, 1.0), "builtin": (0.03, 0.06, 1.5)}


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["builtin", "rosco"])
@pytest.mark.parametrize("wind", [8.0, 16.0, 20.0])
def test_steady_state_matches_openfast(controller, wind, nrel5mw, tmp_path):
    ref = steady_reference()[wind]
    res = simulate(make_run(controller=controller, wind=str(wind), tmax=150.0, stats_from=100.0), tmp_path, turbine=nrel5mw)
    assert res.status == "completed", res.summary["error"]
    ch = res.summary["channels"]
    rs, pw, pt = TOL[controller]
    assert ch["RotSpeed"]["mean"] == pytest.approx(ref["RotSpeed"], rel=rs)
    assert ch["GenPwr"]["mean"] == pytest.approx(ref["GenPwr"], rel=pw)
    assert ch["BldPitch1"]["mean"] == pytest.approx(ref["BldPitch1"], abs=pt)
    # settled: the last 50 s vary little in steady wind
    assert ch["RotSpeed"]["std"] < 0.05 * ref["RotSpeed"]


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["builtin", "rosco"])
def test_rated_wind_is_reported(controller, nrel5mw, tmp_path):
    """11.4 m/s: reported only; checked to be in the right operating region."""
    ref = steady_reference()[11.4]
    res = simulate(make_run(controller=controller, wind="11.4", tmax=150.0, stats_from=100.0), tmp_path, turbine=nrel5mw)
    ch = res.summary["channels"]
    print(f"11.4 m/s {controller}: RotSpeed {ch['RotSpeed']['mean']:.3f} rpm (OpenFAST "
          f"{ref['RotSpeed']:.3f}), GenPwr {ch['GenPwr']['mean']:.0f} kW ({ref['GenPwr']:.0f}), "
          f"BldPitch1 {ch['BldPitch1']['mean']:.2f} deg ({ref['BldPitch1']:.2f})")
    assert 10.5 < ch["RotSpeed"]["mean"] < 12.6
    assert 3500 < ch["GenPwr"]["mean"] < 5100


def test_two_runs_are_bit_identical(nrel5mw, tmp_path):
    a = simulate(make_run(controller="builtin", wind="step:8,14@20", tmax=40.0, seed=3), tmp_path / "a", turbine=nrel5mw)
    b = simulate(make_run(controller="builtin", wind="step:8,14@20", tmax=40.0, seed=3), tmp_path / "b", turbine=nrel5mw)
    assert a.data.shape == b.data.shape == (4000, len(a.names))
    assert (a.data == b.data).all()
    assert a.out_file.read_bytes().split(b"\n")[6:] == b.out_file.read_bytes().split(b"\n")[6:]


def test_step_response_follows_wind(nrel5mw, tmp_path):
    """8 -> 14 m/s step: the baseline reaches rated speed and power and pitches."""
    res = simulate(make_run(controller="builtin", wind="step:8,14@30", tmax=90.0), tmp_path, turbine=nrel5mw)
    t = res.channel("Time")
    before, after = t < 30, t > 70
    assert res.channel("GenPwr")[before].mean() < 2000
    assert res.channel("GenPwr")[after].mean() == pytest.approx(5000, rel=0.02)
    assert res.channel("BldPitch1")[after].mean() > 5.0
    assert res.channel("RotSpeed")[after].max() < 1.15 * 12.1     # overspeed bounded


@pytest.mark.slow
def test_turbulent_closed_loop_is_reproducible_and_regulates(nrel5mw, tmp_path):
    """Class B turbulence at 16 m/s with ROSCO: the same seed gives bit-identical runs,
    another seed another run; rated power and speed are held on average."""
    a = simulate(make_run(controller="rosco", wind="turbulent:16,B,seed=3", tmax=120.0, stats_from=20.0), tmp_path / "a", turbine=nrel5mw)
    b = simulate(make_run(controller="rosco", wind="turbulent:16,B,seed=3", tmax=120.0, stats_from=20.0), tmp_path / "b", turbine=nrel5mw)
    c = simulate(make_run(controller="rosco", wind="turbulent:16,B,seed=4", tmax=120.0, stats_from=20.0), tmp_path / "c", turbine=nrel5mw)
    assert np.array_equal(a.data, b.data) and not np.array_equal(a.data, c.data)
    ch = a.summary["channels"]
    assert ch["Wind1VelX"]["std"] > 0.8                     # the rotor sees turbulence
    assert ch["RotSpeed"]["mean"] == pytest.approx(12.1, rel=0.02)
    assert ch["GenPwr"]["mean"] == pytest.approx(5000, rel=0.03)
    assert ch["RotSpeed"]["max"] < 1.2 * 12.1                # no overspeed trip
    assert a.summary["channels"]["SupState"]["min"] == 2.0

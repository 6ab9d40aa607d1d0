"""A turbine wtsim was not tuned on: the NREL 2.8-MW 127-m deck of the rosco package run
directly (``--turbine DECK.fst``, nothing written by hand) against OpenFAST v5 + ROSCO on the
same deck: ``../shared/reference/openfast_nrel2p8_127_steady.csv`` (means over the last 40 s of
200 s) and the 6 -> 9 -> 12 -> 15 m/s staircase ``openfast_nrel2p8_127_step.csv``.  The
tolerances are the any-turbine issue's: flexible model speed 1 %, power 2 %, pitch 0.5 deg,
thrust 5 %, moments and deflections 10 %; rigid model speed 2 %, power 4 %, pitch 1 deg;
the staircase's last 10 s of each level 2 % (speed) and 3 % (power)."""
from __future__ import annotations

import csv

import numpy as np
import pytest

from conftest import make_run, reference_file
from wtsim.model.process import _rosco_root
from wtsim.model.turbine import load_turbine
from wtsim.session import simulate

FST = _rosco_root() / "Examples" / "Test_Cases" / "NREL_2p8_127" / "NREL-2p8-127.fst"

RIGID = {"RotSpeed": 0.02, "GenPwr": 0.04}
FLEXIBLE = {"RotSpeed": 0.01, "GenPwr": 0.02, "RotThrust": 0.05, "TwrBsMyt": 0.10, "RootMyc1": 0.10}


@pytest.fixture(scope="module")
def nrel2p8():
    return load_turbine(FST)


def _reference(wind: float) -> dict[str, float]:
    with open(reference_file("openfast_nrel2p8_127_steady.csv")) as f:
        rows = {float(r["wind_mps"]): r for r in csv.DictReader(f)}
    return {k[:-5]: float(v) for k, v in rows[wind].items() if k.endswith("_mean")}


def _means(res, names, t0):
    t = res.channel("Time")
    return {n: float(np.mean(res.channel(n)[t >= t0])) for n in names}


@pytest.mark.slow
@pytest.mark.parametrize("wind", [7.0, 12.0, 18.0])
def test_rigid_steady_states(nrel2p8, wind, tmp_path):
    ref = _reference(wind)
    res = simulate(make_run(turbine=str(FST), controller="rosco", wind=str(wind), tmax=120.0, plot=False),
                   tmp_path, turbine=nrel2p8)
    assert res.status == "completed"
    got = _means(res, [*RIGID, "BldPitch1"], 80.0)
    for name, tol in RIGID.items():
        assert got[name] == pytest.approx(ref[name], rel=tol), (wind, name)
    assert got["BldPitch1"] == pytest.approx(ref["BldPitch1"], abs=1.0)


@pytest.mark.slow
@pytest.mark.parametrize("wind", [9.0, 14.0])
def test_flexible_steady_states(nrel2p8, wind, tmp_path):
    ref = _reference(wind)
    res = simulate(make_run(turbine=str(FST), controller="rosco", wind=str(wind), tmax=120.0,
                            structure="linear", plot=False), tmp_path, turbine=nrel2p8)
    assert res.status == "completed"
    got = _means(res, [*FLEXIBLE, "BldPitch1", "OoPDefl1", "TTDspFA"], 80.0)
    for name, tol in FLEXIBLE.items():
        assert got[name] == pytest.approx(ref[name], rel=tol), (wind, name)
    assert got["BldPitch1"] == pytest.approx(ref["BldPitch1"], abs=0.5)
    assert got["OoPDefl1"] == pytest.approx(ref["OoPDefl1"], rel=0.10)
    assert abs(got["TTDspFA"]) < 0.01 * abs(ref["OoPDefl1"])       # the deck's tower is rigid


@pytest.mark.slow
def test_rigid_staircase(nrel2p8, tmp_path):
    ref = np.genfromtxt(reference_file("openfast_nrel2p8_127_step.csv"), delimiter=",", names=True)
    res = simulate(make_run(turbine=str(FST), controller="rosco", wind=str(reference_file("nrel2p8_127_step.wnd")),
                            tmax=240.0, plot=False), tmp_path, turbine=nrel2p8)
    assert res.status == "completed"
    t, tr = res.channel("Time"), ref["Time_s"]
    for end in (60.0, 120.0, 180.0, 240.0):
        m, mr = (t >= end - 10) & (t < end), (tr >= end - 10) & (tr < end)
        assert res.channel("RotSpeed")[m].mean() == pytest.approx(ref["RotSpeed_rpm"][mr].mean(), rel=0.02), end
        assert res.channel("GenPwr")[m].mean() == pytest.approx(ref["GenPwr_kW"][mr].mean(), rel=0.03), end

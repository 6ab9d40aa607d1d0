"""The IEA 15-MW 240-m reference turbine on its monopile, a direct drive, run from the rosco
package's deck with its own DISCON.IN (``--turbine DECK.fst``): it settles with ROSCO, below
rated on ROSCO's own operating curve (VS_TSRopt, minimum speed VS_MinOMSpd) and above rated
at its rated power and speed (VS_RtPwr 15 MW, PC_RefSpd 7.56 rpm), rigid and flexible."""
from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import make_run
from wtsim.model.discon_in import read_discon_in
from wtsim.model.process import _rosco_root
from wtsim.model.turbine import load_turbine
from wtsim.session import simulate

FST = (_rosco_root() / "Examples" / "Test_Cases" / "IEA-15-240-RWT" / "IEA-15-240-RWT-Monopile"
       / "IEA-15-240-RWT-Monopile.fst")


@pytest.fixture(scope="module")
def iea15():
    return load_turbine(FST)


def _settled(res, tmax):
    t = res.channel("Time")
    w = res.channel("RotSpeed")
    a, b = w[(t >= tmax - 40) & (t < tmax - 20)].mean(), w[t >= tmax - 20].mean()
    return abs(b - a), {n: float(res.channel(n)[t >= tmax - 20].mean()) for n in ("RotSpeed", "GenPwr", "BldPitch1")}


@pytest.mark.slow
@pytest.mark.parametrize("wind, structure", [(8.0, "rigid"), (18.0, "rigid"), (5.0, "linear"), (14.0, "linear")])
def test_iea15_settles_on_its_operating_curve(iea15, wind, structure, tmp_path):
    d = read_discon_in(iea15.deck.discon_in)
    res = simulate(make_run(turbine=str(FST), controller="rosco", wind=str(wind), tmax=200.0,
                            structure=structure, plot=False), tmp_path, turbine=iea15)
    assert res.status == "completed"
    drift, m = _settled(res, 200.0)
    assert drift < 0.01                                         # rpm between the last two 20-s windows
    rated_rpm = d.number("PC_RefSpd") * 30 / math.pi
    if wind > 11:
        assert m["RotSpeed"] == pytest.approx(rated_rpm, rel=0.005)
        assert m["GenPwr"] == pytest.approx(d.number("VS_RtPwr") / 1e3, rel=0.01)
        assert 5.0 < m["BldPitch1"] < 25.0
    else:   # below rated: the tip-speed ratio of ROSCO's tuning, held within the speed range
        R = iea15.deck.tip_radius_m * np.cos(iea15.deck.precone_rad)
        w_min = d.number("VS_MinOMSpd") * 30 / math.pi
        expected = min(max(d.number("VS_TSRopt") * wind / R * 30 / math.pi, w_min), rated_rpm)
        assert m["RotSpeed"] == pytest.approx(expected, rel=0.05)
        assert 0.05 * d.number("VS_RtPwr") / 1e3 < m["GenPwr"] < d.number("VS_RtPwr") / 1e3

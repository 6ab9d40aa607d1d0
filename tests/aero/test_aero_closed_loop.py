"""The BEM in the closed loop with ROSCO (rigid blades): steady states against OpenFAST
(../shared/reference/openfast_nrel5mw_rosco_steady.csv, the aerodynamics issue's limits:
thrust 5 %, power 4 %, pitch 0.75 deg; rotor speed 1 %), and the yawed-flow trends."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import make_run, steady_reference
from wtsim.session import simulate


@pytest.mark.slow
@pytest.mark.parametrize("wind", [8.0, 11.4, 16.0, 20.0])
def test_bem_steady_states_against_openfast(wind, nrel5mw, tmp_path):
    ref = steady_reference()[wind]
    r = simulate(make_run(controller="rosco", wind=str(wind), tmax=150.0, stats_from=100.0, aero="bem"), tmp_path, turbine=nrel5mw)
    ch = r.summary["channels"]
    assert ch["BldPitch1"]["mean"] == pytest.approx(ref["BldPitch1"], abs=0.75)
    assert ch["RotThrust"]["mean"] == pytest.approx(ref["RotThrust"], rel=0.05)
    assert ch["GenPwr"]["mean"] == pytest.approx(ref["GenPwr"], rel=0.04)
    assert ch["RotSpeed"]["mean"] == pytest.approx(ref["RotSpeed"], rel=0.01)


@pytest.mark.slow
def test_yawed_flow_trends(nrel5mw, tmp_path):
    def run(wind, yaw, name):
        return simulate(make_run(controller="rosco", wind=str(wind), tmax=100.0, stats_from=60.0, aero="bem", yaw_error=yaw), tmp_path / name, turbine=nrel5mw).summary["channels"]

    p0 = run(8, 0.0, "a")["GenPwr"]["mean"]
    p30 = run(8, 30.0, "b")["GenPwr"]["mean"]
    pm30 = run(8, -30.0, "c")["GenPwr"]["mean"]
    c = np.cos(np.radians(30.0))
    # mean power at 8 m/s drops by roughly cos^2 .. cos^3 of the yaw angle
    assert c ** 3.3 < p30 / p0 < c ** 1.7 and pm30 / p0 == pytest.approx(p30 / p0, rel=0.02)
    s0, s20 = run(16, 0.0, "d"), run(16, 20.0, "e")
    # at 16 m/s the controller's pitch falls and the thrust rises with yaw
    assert s20["BldPitch1"]["mean"] < s0["BldPitch1"]["mean"] - 0.5
    assert s20["RotThrust"]["mean"] > s0["RotThrust"]["mean"]
    assert s20["GenPwr"]["mean"] == pytest.approx(5000, rel=0.01)

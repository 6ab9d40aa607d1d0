"""Yaw control in the loop: the auxiliary status logic yaws the nacelle on the filtered
wind-vane misalignment (start level, delay, brakes released, motors CW/CCW, stop level),
and the nacelle yaw reaches the aerodynamics -- the rotor sees the wind direction minus
the nacelle yaw -- so the power lost to a 20 deg misalignment comes back once the nacelle
has turned.  Closed loop with ROSCO, the BEM and the devices at 8 m/s."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import make_run
from wtsim.session import simulate


def _window(res, name, a, b):
    t = res.channel("Time")
    return float(res.channel(name)[(t >= a) & (t < b)].mean())


@pytest.fixture(scope="module")
def runs(nrel5mw, tmp_path_factory):
    yawed = simulate(make_run(controller="rosco", wind="8", tmax=240.0, aero="bem", devices=True, yaw_error=20.0), tmp_path_factory.mktemp("yawed"), turbine=nrel5mw)
    aligned = simulate(make_run(controller="rosco", wind="8", tmax=240.0, aero="bem", devices=True), tmp_path_factory.mktemp("aligned"), turbine=nrel5mw)
    assert yawed.status == "completed" and aligned.status == "completed"
    return yawed, aligned


@pytest.mark.slow
def test_yaw_control_turns_the_nacelle_into_the_wind(runs):
    yawed, _ = runs
    # before the start delay has run out the nacelle stands still, then it turns clockwise
    assert abs(_window(yawed, "NacYaw", 10, 20)) < 0.1
    assert _window(yawed, "NacYaw", 200, 240) == pytest.approx(20.0, abs=2.0)
    assert abs(_window(yawed, "YawMis", 200, 240)) < 2.0
    # the yaw brakes are released while the nacelle turns and re-pressurised afterwards (bar)
    p = yawed.channel("YawBrP")
    t = yawed.channel("Time")
    assert p[(t > 20) & (t < 80)].min() < 20.0
    assert p[t > 150].min() > 130.0


@pytest.mark.slow
def test_nacelle_yaw_reaches_the_rotor(runs):
    """Misaligned by 20 deg the rotor loses power (the aerodynamic power falls by about
    cos^2..cos^3 at a given speed; with ROSCO's k omega^2 law the rotor also slows down, so
    the electrical power falls further, here to about cos^5); aligned again (residual below
    the stop level), the power is back within 2 %."""
    yawed, aligned = runs
    p_aligned = _window(aligned, "GenPwr", 200, 240)
    p_mis = _window(yawed, "GenPwr", 15, 25)
    c = np.cos(np.radians(20.0))
    assert c ** 6 < p_mis / p_aligned < c ** 2
    assert _window(yawed, "GenPwr", 200, 240) == pytest.approx(p_aligned, rel=0.02)

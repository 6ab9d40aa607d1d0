"""Supervisory control in closed loop: emergency stop, overspeed trip, start-up,
and the state sequence in the output file."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import make_run
from wtsim.control.supervisor import EMERGENCY, NORMAL_STOP, PARKED, PRODUCTION, STARTUP
from wtsim.model.scenario import Command, Fault
from wtsim.session import simulate


def _states(res):
    t, s = res.channel("Time"), res.channel("SupState")
    i = np.where(np.diff(s) != 0)[0] + 1
    return [(float(t[j]), int(s[j])) for j in i]


@pytest.mark.parametrize("controller", ["builtin", "rosco"])
def test_emergency_stop_sequence(controller, nrel5mw, tmp_path):
    res = simulate(make_run(controller=controller, wind="16", tmax=90.0, commands=(Command(at_s=60.0, command="emergency_stop"),)), tmp_path, turbine=nrel5mw)
    t = res.channel("Time")
    st = _states(res)
    # the feathered rotor (BEM) is braked to standstill and parked within the run
    assert st[0] == (pytest.approx(60.01), EMERGENCY) and [s for _, s in st] == [EMERGENCY, PARKED]
    t_park = st[1][0]
    assert 65.0 < t_park < 90.0
    assert res.channel("GenSpeed")[t >= t_park][0] * np.pi / 30 < 1.0      # standstill: below 1 rad/s
    before = t < 60.0
    assert np.all(res.channel("SupState")[before] == PRODUCTION)
    # generator off at once: the torque command is 0 from the next step on, the
    # air-gap torque decays with the converter lag (20 ms)
    assert np.all(res.channel("GenTqCom")[t >= 60.01] == 0.0)
    assert res.channel("GenTq")[t >= 60.2].max() < 1e-3 * res.channel("GenTq")[before].mean()
    # pitch to feather at the emergency rate (8 deg/s, also the actuator limit)
    p = res.channel("BldPitch1")
    ramp = (t > 61.0) & (t < 68.0)
    assert np.polyfit(t[ramp], p[ramp], 1)[0] == pytest.approx(8.0, rel=1e-3)
    assert p[-1] == pytest.approx(90.0)
    # the rotor slows down to rest
    assert res.channel("RotSpeed")[-1] < 0.01 * res.channel("RotSpeed")[before].mean()


def test_normal_stop_keeps_generator_until_min_speed(nrel5mw, tmp_path):
    res = simulate(make_run(controller="builtin", wind="16", tmax=80.0, commands=(Command(at_s=20.0, command="normal_stop"),)), tmp_path, turbine=nrel5mw)
    t = res.channel("Time")
    assert _states(res)[0] == (pytest.approx(20.01), NORMAL_STOP)
    p = res.channel("BldPitch1")
    ramp = (t > 21.0) & (t < 25.0)
    assert np.polyfit(t[ramp], p[ramp], 1)[0] == pytest.approx(4.0, rel=1e-3)
    gen_on = res.channel("GenTq") > 1.0
    # generator torque stays on while the generator speed is above its minimum
    spd = res.channel("GenSpeed") * np.pi / 30
    on_after = gen_on & (t > 20.5)
    assert on_after.any() and spd[on_after].min() > 70.16224 * 0.98


def test_overspeed_trip(nrel5mw, tmp_path):
    """A generator-speed sensor fault (offset +30 rad/s) makes the supervisor see an
    overspeed: it trips to an emergency stop and latches trip code 1."""
    res = simulate(make_run(controller="builtin", wind="14", tmax=30.0, faults=(Fault(kind="sensor_offset", at_s=10.0, signal="meas_gen_speed_rad_s", value=30.0),)), tmp_path, turbine=nrel5mw)
    assert _states(res) == [(pytest.approx(10.01), EMERGENCY)]
    assert res.channel("SupTrip")[-1] == 1.0


def test_start_up_from_parked(nrel5mw, tmp_path):
    """Parked at 10 m/s -- rotor at rest, blades feathered, generator off, brake applied --
    then ``start`` at 5 s: the brake releases, the blades pitch from feather at the start-up
    rate, the rotor accelerates from standstill, and production begins at the generator's
    minimum speed; it ends near the OpenFAST 10 m/s operating point (11.18 rpm, 3206 kW)."""
    res = simulate(make_run(controller="rosco", wind="10", tmax=120.0, initial_state="parked", commands=(Command(at_s=5.0, command="start"),)), tmp_path, turbine=nrel5mw)
    st = _states(res)
    assert st[0] == (pytest.approx(5.01), STARTUP) and st[1][1] == PRODUCTION
    t = res.channel("Time")
    parked = t < 5.0
    assert np.abs(res.channel("RotSpeed")[parked]).max() < 0.01               # rpm: at rest
    assert np.all(res.channel("BldPitch1")[parked] == pytest.approx(90.0))
    assert np.all(res.channel("GenPwr")[parked] == 0.0)
    assert res.channel("HSSBrTq")[parked].min() == pytest.approx(28.1162)    # ServoDyn HSSBrTqF
    assert res.channel("HSSBrTq")[t > 6.0].max() == 0.0
    # pitch from feather at the start-up rate (process file), the rotor speeding up from rest
    p = res.channel("BldPitch1")
    ramp = (t > 7.0) & (t < 20.0)
    rate = nrel5mw.process.supervisor.startup_rate_deg_s
    assert np.polyfit(t[ramp], p[ramp], 1)[0] == pytest.approx(-rate, rel=1e-3)
    spd = res.channel("RotSpeed")
    assert spd[(t > 5.0) & (t < 7.0)].max() < 0.1 and spd[t > 20.0][0] > 0.5
    t_prod = st[1][0]
    gen = res.channel("GenSpeed")[t >= t_prod][0] * np.pi / 30
    assert gen >= nrel5mw.process.operation.min_gen_speed_rad_s
    assert res.channel("RotSpeed")[-1] == pytest.approx(11.18, rel=0.04)
    assert res.channel("GenPwr")[-1] == pytest.approx(3206, rel=0.07)
    assert res.channel("BldPitch1")[-1] < 1.0


@pytest.mark.slow
def test_overspeed_trip_with_stuck_blade_scenario(tmp_path):
    """scenarios/overspeed_pitch_stuck.yaml (BEM aerodynamics): trip, stop, brake, park."""
    from conftest import REPO
    from wtsim.model.run import load_run
    from wtsim.session import simulate

    res = simulate(load_run(REPO / "scenarios" / "overspeed_pitch_stuck.yaml"), tmp_path)
    st = _states(res)
    assert [s for _, s in st] == [EMERGENCY, 0]                 # production -> emergency -> parked
    assert 20.0 < st[0][0] < 23.0 and res.channel("SupTrip")[-1] == 1.0
    assert res.channel("RotSpeed").max() > 1.2 * 12.1           # overspeed above the trip level
    assert res.channel("RotSpeed")[-1] < 0.05
    assert res.channel("HSSBrTq")[-1] == pytest.approx(28.1162)
    t = res.channel("Time")
    assert np.ptp(res.channel("BldPitch1")[t > 10.1]) == 0.0     # the stuck blade never moved
    assert res.channel("BldPitch2")[-1] == pytest.approx(90.0)


def _codes(res):
    t, s, c = res.channel("Time"), res.channel("SupState"), res.channel("SupTrip")
    i = np.where(np.diff(s) != 0)[0] + 1
    return [(float(t[j]), int(s[j]), int(c[j])) for j in i]


def test_low_wind_stop_to_standby_and_automatic_restart(nrel5mw, tmp_path):
    """Wind 6 -> 1.5 -> 8 m/s (steps at 10 and 150 s): once the 30 s filtered wind is below
    cut-in - 0.5 m/s (2.5 m/s) the turbine stops for low wind (code 7) and, feathered, waits
    in standby with the brake released; when the filtered wind is back above cut-in (3 m/s)
    it starts up by itself (the code cleared) and produces at 8 m/s."""
    from wtsim.control.supervisor import STANDBY, TRIP_LOW_WIND
    res = simulate(make_run(controller="rosco", wind="step:6,1.5,8@10,150", tmax=400.0), tmp_path, turbine=nrel5mw)
    seq = _codes(res)
    assert [s for _, s, _ in seq] == [NORMAL_STOP, STANDBY, STARTUP, PRODUCTION]
    # filtered wind 1.5 + 4.5 exp(-(t - 10)/30) = 2.5 at t = 10 + 30 ln(4.5), and
    # 8 - 6.5 exp(-(t - 150)/30) = 3 at t = 150 + 30 ln(6.5/5) (0.1 s step ramps)
    assert seq[0][0] == pytest.approx(10 + 30 * np.log(4.5), abs=0.3) and seq[0][2] == TRIP_LOW_WIND
    assert seq[2][0] == pytest.approx(150 + 30 * np.log(6.5 / 5.0), abs=0.3) and seq[2][2] == 0
    t = res.channel("Time")
    standby = (t > seq[1][0] + 1) & (t < seq[2][0])
    assert res.channel("HSSBrTq")[standby].max() == 0.0
    assert res.channel("BldPitch1")[standby].min() == pytest.approx(90.0)
    assert res.channel("GenPwr")[standby].max() == 0.0
    assert res.channel("GenPwr")[-1] == pytest.approx(1721.0, rel=0.03)


def test_cut_out_stop_and_restart_below_cut_out_minus_hysteresis(nrel5mw, tmp_path):
    """Wind 20 -> 27 -> 18 m/s: a cut-out stop (code 2) ends in standby; the restart waits for
    the filtered wind to fall below cut-out - 3 m/s (22 m/s), the start-up ramp holds its pitch
    above rated speed so that ROSCO takes over without an overspeed trip."""
    from wtsim.control.supervisor import STANDBY, TRIP_HIGH_WIND
    res = simulate(make_run(controller="rosco", wind="step:20,27,18@10,150", tmax=400.0), tmp_path, turbine=nrel5mw)
    seq = _codes(res)
    assert [s for _, s, _ in seq] == [NORMAL_STOP, STANDBY, STARTUP, PRODUCTION]
    assert seq[0][2] == TRIP_HIGH_WIND
    assert seq[0][0] == pytest.approx(10 + 30 * np.log(7.0 / 2.0), abs=0.3)      # 20 + 7(1 - e^-x) = 25
    assert seq[2][0] == pytest.approx(150 + 30 * np.log(9.0 / 4.0), abs=0.3)     # 18 + 9 e^-x = 22
    assert res.channel("SupTrip")[-1] == 0
    assert res.channel("RotSpeed").max() < 1.2 * 12.1                          # below the overspeed trip
    assert res.channel("GenPwr")[-1] == pytest.approx(5000.0, rel=0.01)

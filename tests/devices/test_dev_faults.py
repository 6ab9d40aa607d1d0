"""Scenario device faults in the closed loop (--devices, built-in controller): pump,
motor, brake and filter faults and the pitch faults of the full pitch servo act from
their time on and show in the output channels; bad device faults are rejected."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import make_run
from wtsim.errors import ConfigError
from wtsim.model.run import load_run
from wtsim.model.scenario import FAULT_DEVICES, Fault
from wtsim.session import simulate

HOT = dict(devices=True, ambient=45.0)     # oil above 40 degC: oil pump high, water pump on


def _run(nrel5mw, path, faults=(), wind="11.4", tmax=60.0, **kw):
    return simulate(make_run(controller="builtin", wind=wind, tmax=tmax, faults=tuple(Fault(**f) for f in faults), **kw), path, turbine=nrel5mw)


def _first(t, cond):
    """First time at which ``cond`` holds."""
    assert cond.any()
    return float(t[np.argmax(cond)])


@pytest.fixture(scope="module")
def hot(nrel5mw, tmp_path_factory):
    """Fault-free 60 s at 11.4 m/s from a 45 degC start."""
    return _run(nrel5mw, tmp_path_factory.mktemp("hot"), **HOT)


@pytest.mark.parametrize("device, current_after", [("gearbox_oil_pump", "no_load"),
                                                    ("gearbox_oil_pump_motor", "zero")])
def test_gearbox_oil_pump_or_motor_failure_trips_on_low_oil_pressure(device, current_after, hot, nrel5mw,
                                                                     tmp_path):
    kind = "pump_failure" if current_after == "no_load" else "motor_failure"
    r = _run(nrel5mw, tmp_path, [{"kind": kind, "at_s": 10.0, "device": device}], **HOT)
    t = r.channel("Time")
    assert np.array_equal(r.data[t < 10.0], hot.data[t < 10.0])           # nothing before the fault
    p, q, cur = r.channel("GbxOilP"), r.channel("GbxOilQ"), r.channel("GbxPmpI")
    assert hot.channel("GbxOilP")[t > 10.0].min() == pytest.approx(5.039, abs=0.01)   # bar, fault-free
    # the pressure falls below the 0.5 bar trip level within 1 s, the flow stops
    t_low = _first(t, (t > 10.0) & (p < 0.5))
    assert 10.0 < t_low < 11.0
    assert q[t > 11.0].max() < 1e-6 and p[t > 11.0].max() < 1e-6
    i_rated = hot.channel("GbxPmpI")[t > 10.0].min()
    assert i_rated == pytest.approx(8.53, abs=0.01)                        # A, loaded at high speed
    if current_after == "zero":                                            # supply lost
        assert np.all(cur[t >= 10.0] == 0.0)
    else:                                                                  # broken coupling: running unloaded
        assert 0.4 * i_rated < cur[t > 10.5].min() <= cur[t > 10.5].max() < 0.6 * i_rated
    # low-oil-pressure protection (10 s with the pump at high speed) -> normal stop, trip 5
    trip, st = r.channel("SupTrip"), r.channel("SupState")
    t_trip = _first(t, trip > 0)
    assert trip[-1] == 5.0 and 10.0 <= t_trip - t_low <= 10.2
    assert _first(t, st == 3) == t_trip and np.all(st[t < t_trip] == 2)


def test_generator_water_pump_failure_overheats_the_gearbox_oil(nrel5mw, tmp_path):
    """No cooling water: the HEX no longer takes the oil's heat, so the gearbox oil warms
    faster than without the fault; the water pump motor runs on unloaded."""
    kw = dict(tmax=360.0, dt_out=1.0, **HOT)
    ref = _run(nrel5mw, tmp_path / "ref", **kw)
    r = _run(nrel5mw, tmp_path / "f", [{"kind": "pump_failure", "at_s": 60.0, "device": "generator_water_pump"}], **kw)
    t = r.channel("Time")
    assert np.array_equal(r.data[t < 60.0], ref.data[t < 60.0])
    assert ref.channel("GenWatQ")[t > 60].min() == pytest.approx(300.0, abs=0.1)     # l/min
    assert r.channel("GenWatQ")[t >= 65.0].max() < 1e-3
    assert r.channel("GenWatP")[t >= 65.0].max() < 0.01                               # bar
    i_ref, i = ref.channel("GenPmpI")[t > 60].min(), r.channel("GenPmpI")[t > 61]
    assert 0.3 * i_ref < i.min() <= i.max() < 0.6 * i_ref
    oil_ref, oil = ref.channel("GbxOilT"), r.channel("GbxOilT")
    w = (t >= 120.0) & (t <= 359.0)
    rise_ref = np.polyfit(t[w], oil_ref[w], 1)[0] * 60.0                              # K/min
    rise = np.polyfit(t[w], oil[w], 1)[0] * 60.0
    assert rise_ref == pytest.approx(2.05, abs=0.05)
    assert rise == pytest.approx(3.08, abs=0.05) and rise > 1.4 * rise_ref
    assert oil[-1] > oil_ref[-1] + 3.5                                                # degC


def test_generator_water_pump_motor_failure(hot, nrel5mw, tmp_path):
    r = _run(nrel5mw, tmp_path, [{"kind": "motor_failure", "at_s": 10.0, "device": "generator_water_pump_motor"}],
             **HOT)
    t = r.channel("Time")
    assert hot.channel("GenPmpI")[t >= 10.0].min() > 4.0
    assert np.all(r.channel("GenPmpI")[t >= 10.0] == 0.0)
    q = r.channel("GenWatQ")
    assert np.array_equal(q[t < 10.0], hot.channel("GenWatQ")[t < 10.0])
    assert q[t >= 10.0].max() <= 300.0 and q[t > 15.0].max() < 1e-3              # the pump coasts down


def test_brake_pump_failures_let_the_brake_pressures_fall(hot, nrel5mw, tmp_path):
    """Both brake circuits' pumps fail at 5 s: the accumulators are not recharged at the
    pressure switch's 140 bar, although their pumps are switched on."""
    r = _run(nrel5mw, tmp_path, [{"kind": "pump_failure", "at_s": 5.0, "device": "hss_brake_pump"},
                                 {"kind": "pump_failure", "at_s": 5.0, "device": "yaw_brake_pump"}], **HOT)
    t = r.channel("Time")
    assert np.array_equal(r.data[t < 5.0], hot.data[t < 5.0])
    for p_ch, i_ch in (("HSSBrP", "HSSPmpI"), ("YawBrP", "YawPmpI")):
        p_ref, p, i_ref, i = hot.channel(p_ch), r.channel(p_ch), hot.channel(i_ch), r.channel(i_ch)
        t_on = _first(t, i_ref > 0)                          # the pressure switch calls the pump
        assert 40.0 < t_on < 42.0 and _first(t, i > 0) == t_on
        assert p_ref[t > t_on + 5.0].min() > 150.0           # fault-free: recharged
        assert np.all(np.diff(p[t > 5.0]) < 0.0)             # with the fault: falling all along
        assert p[-1] == pytest.approx(135.7, abs=0.2) and p[-1] < 140.0
        # the pump stays called and its motor runs on unloaded (no-load current), where the
        # fault-free pump, loaded, recharges in under a second and stops
        loaded = i_ref[(t > t_on + 0.15) & (t < t_on + 0.5)].min()
        assert t[(t > t_on) & (i_ref == 0)][0] < t_on + 1.0
        running = i[t > t_on + 0.5]
        assert np.ptp(running) < 1e-9 and 0.4 * loaded < running[0] < 0.7 * loaded


def test_hss_brake_failure_parked_rotor_turns(nrel5mw, tmp_path):
    """Parked: the applied brake holds the rotor; from 10 s it cannot apply, gives no torque
    although commanded, and the rotor is free.  Feathered (90 deg) at 11.4 m/s the BEM's
    rotor makes only a small negative torque (the inner, more twisted sections are
    over-feathered), so the freed rotor creeps backwards until the drive train's losses
    balance it."""
    kw = dict(wind="11.4", tmax=40.0, devices=True, initial_state="parked")
    ref = _run(nrel5mw, tmp_path / "ref", **kw)
    r = _run(nrel5mw, tmp_path / "f", [{"kind": "brake_failure", "at_s": 10.0, "device": "hss_brake"}], **kw)
    t = r.channel("Time")
    assert np.array_equal(r.data[t < 10.0], ref.data[t < 10.0])
    assert np.all(r.channel("SupState") == 0)                               # brake commanded throughout
    # held: the applied brake's friction balances the aerodynamic torque on the HSS (kN m),
    # within its pressure-limited Coulomb level of 26.27 kN m, and the rotor does not creep
    rest = t >= 15.0
    assert ref.channel("HSSBrTq")[rest].mean() == pytest.approx(ref.channel("RtAeroMxh")[rest].mean() / 97.0, rel=0.1)
    assert np.abs(ref.channel("HSSBrTq")[rest]).max() < 26.27
    assert np.ptp(ref.channel("Azimuth")[rest]) < 0.5                       # deg
    assert np.all(ref.channel("GenSpeed")[rest] == 0.0)                     # the disc sticks
    assert np.all(r.channel("HSSBrTq")[t >= 10.0] == 0.0)
    assert np.all(r.channel("HSSBrOn")[t >= 10.0] == 0.0) and np.all(ref.channel("HSSBrOn")[t >= 2.0] == 1.0)
    assert np.abs(ref.channel("RotSpeed")[t >= 15.0]).max() < 0.1              # rpm: held (the shaft swings)
    aero = r.channel("RtAeroMxh")[t >= 30.0].mean()
    assert -20.0 < aero < -2.0                                              # kN m, parked and feathered
    spd = r.channel("RotSpeed")
    assert spd[-1] < -0.02                                                  # rpm: turning backwards
    assert abs(spd[-1] - spd[t >= 30.0][0]) < 0.05 * abs(spd[-1])            # at its creeping speed


def test_yaw_motor_and_yaw_brake_failures(nrel5mw, tmp_path):
    """Wind 17 deg off the nacelle: the default logic yaws from about 38 s.  Yaw motor 1 has
    no supply from the start, motors 2 and 3 lose theirs at 45 s; the yaw brakes cannot
    apply from 20 s."""
    w = tmp_path / "yawed.wnd"                  # 11.4 m/s from 0.3 rad (an InflowWind uniform wind file)
    w.write_text(f"! time speed direction vshear hshear vlinshear gust\n0 11.4 {float(np.degrees(0.3))!r} 0 0 0 0 0\n")
    w = str(w)
    ref = _run(nrel5mw, tmp_path / "ref", wind=w, devices=True)
    r = _run(nrel5mw, tmp_path / "f", [{"kind": "motor_failure", "at_s": 0.0, "device": "yaw_motor_1"},
                                       {"kind": "motor_failure", "at_s": 45.0, "device": "yaw_motor_2"},
                                       {"kind": "motor_failure", "at_s": 45.0, "device": "yaw_motor_3"},
                                       {"kind": "brake_failure", "at_s": 20.0, "device": "yaw_brake"}],
             wind=w, devices=True)
    t = r.channel("Time")
    i1_ref = ref.channel("YawMotI1")
    t_yaw = _first(t, i1_ref > 0)
    assert 37.0 < t_yaw < 40.0 and _first(t, r.channel("YawMotI2") > 0) == t_yaw
    yawing = (t > t_yaw) & (t < 45.0)
    assert np.all(r.channel("YawMotI1") == 0.0)
    assert i1_ref[yawing].min() == pytest.approx(2.60, abs=0.01)            # A, three motors
    i2 = r.channel("YawMotI2")[yawing]
    assert i2.min() == pytest.approx(3.05, abs=0.01)                        # two motors carry the load
    for ch in ("YawMotI2", "YawMotI3"):
        assert np.all(r.channel(ch)[t >= 45.0] == 0.0)
    assert ref.channel("NacYaw")[-1] == pytest.approx(11.39, abs=0.05)      # deg
    assert r.channel("NacYaw")[-1] == pytest.approx(3.63, abs=0.05)         # stopped at 45 s
    assert np.ptp(r.channel("NacYaw")[t > 47.0]) < 1e-6
    # yaw brakes: 14.7 MN m at 147.5 bar fault-free; none after the failure
    assert ref.channel("YawBrTq")[(t > 19.0) & (t < 20.0)].min() > 14000.0
    assert np.all(r.channel("YawBrTq")[t >= 20.0] == 0.0)
    assert np.array_equal(r.channel("YawBrP")[t < 38.0], ref.channel("YawBrP")[t < 38.0])


def test_filter_pollution_timed(hot, nrel5mw, tmp_path):
    """Pollution 3 from 20 s raises the oil pump pressure to the value a run polluted from
    the start has (R_filt (1 + 3))."""
    r = _run(nrel5mw, tmp_path / "t20", [{"kind": "filter_pollution", "at_s": 20.0, "value": 3.0}], **HOT)
    r0 = _run(nrel5mw, tmp_path / "t0", [{"kind": "filter_pollution", "at_s": 0.0, "value": 3.0}], **HOT)
    t = r.channel("Time")
    p, q = r.channel("GbxOilP"), r.channel("GbxOilQ")
    assert np.array_equal(r.data[t < 20.0], hot.data[t < 20.0])
    assert p[t > 30.0].min() == pytest.approx(7.592, abs=0.005)              # bar, from 5.039
    assert q[t > 30.0].max() == pytest.approx(191.7, abs=0.1)               # l/min, from 280.0
    assert p[-1] == pytest.approx(r0.channel("GbxOilP")[-1], rel=1e-9)
    assert r0.channel("GbxOilP")[t > 5.0].min() == pytest.approx(7.592, abs=0.005)


def test_pitch_faults_on_the_full_pitch_servo(nrel5mw, tmp_path):
    """As tests/model's reduced-servo case, with --devices at 14 m/s: blade 2 stuck from
    5 s, blade 3 running away at 0.05 rad/s from 10 s (blade 1 compensates)."""
    r = _run(nrel5mw, tmp_path, [{"kind": "pitch_stuck", "at_s": 5.0, "blade": 2},
                                 {"kind": "pitch_runaway", "at_s": 10.0, "blade": 3, "value": 0.05}],
             wind="14", tmax=20.0, devices=True)
    t = r.channel("Time")
    b1, b2, b3 = (r.channel(f"BldPitch{i}") for i in (1, 2, 3))
    after = t >= 5.01                        # the servo state moves from the fault's step on
    assert np.ptp(b2[t < 5.0]) > 0.0 and np.ptp(b2[after]) == 0.0 and np.ptp(b1[after]) > 1.0
    assert np.all(r.channel("PitMotI2")[after] == 0.0)
    late = t > 10.2
    assert np.polyfit(t[late], b3[late], 1)[0] == pytest.approx(np.degrees(0.05), rel=1e-4)
    assert b3[-1] == pytest.approx(b3[t < 10.0][-1] + np.degrees(0.05) * 10.0, abs=0.1)


def test_pitch_motor_failure(nrel5mw, tmp_path):
    """Steady 14 m/s; the pitch motor of blade 1 loses its supply at 5 s; at 10 s a
    generator-speed sensor offset makes an overspeed trip: blades 2 and 3 feather while
    blade 1, without drive torque, coasts on at the small rate it had (the table
    aerodynamics load no pitch bearing, so there is no friction to stop it)."""
    r = _run(nrel5mw, tmp_path, [{"kind": "motor_failure", "at_s": 5.0, "device": "pitch_motor_1"},
                                 {"kind": "sensor_offset", "at_s": 10.0, "signal": "meas_gen_speed_rad_s",
                                  "value": 30.0}], wind="14", tmax=20.0, devices=True)
    t = r.channel("Time")
    b1, b2 = r.channel("BldPitch1"), r.channel("BldPitch2")
    assert _first(t, r.channel("SupState") == 4) == pytest.approx(10.01)
    assert np.all(r.channel("PitMotI1")[t >= 5.01] == 0.0)
    assert np.abs(r.channel("PitMotI2")[(t > 10.5) & (t < 15.0)]).max() > 1.0
    assert b2[-1] > b2[t < 10.0].mean() + 70.0                              # feathering at 8 deg/s
    rate = np.diff(b1[t >= 5.01]) / 0.01                                    # deg/s
    assert np.ptp(rate) < 1e-6 and abs(rate.mean()) < 0.05


def test_every_declared_device_is_injectable(nrel5mw, tmp_path):
    """Each (kind, device) of FAULT_DEVICES builds a plant (the time parameters reach a block)."""
    from wtsim.model.plant import fault_parameters
    for kind, names in FAULT_DEVICES.items():
        for name in names:
            fx = fault_parameters([Fault(kind=kind, at_s=1.0, device=name)], devices=True)
            set_ = [(b, k) for b, d in fx["devices"].items() for k, v in d.items()
                    if (v == 1.0 if not isinstance(v, tuple) else 1.0 in v)]
            assert len(set_) == 1, (kind, name, set_)


def test_bad_device_faults_rejected(nrel5mw, tmp_path):
    base = "turbine: nrel5mw\ncontroller: builtin\nduration_s: 20\nwind: {spec: '12'}\ndevices: true\n"
    p = tmp_path / "case.yaml"
    p.write_text(base + "faults:\n  - {kind: pump_failure, at_s: 5, device: main_pump}\n")
    with pytest.raises(ConfigError) as e:
        load_run(p)
    m = str(e.value)
    assert str(p) in m and "faults.0.device" in m and "main_pump" in m
    assert all(n in m for n in FAULT_DEVICES["pump_failure"])
    p.write_text(base + "faults:\n  - {kind: brake_failure, at_s: 5}\n")
    with pytest.raises(ConfigError, match=r"faults\.0\.device: brake_failure needs device: one of hss_brake, "
                                          r"yaw_brake \(missing\)"):
        load_run(p)
    p.write_text(base + "faults:\n  - {kind: filter_pollution, at_s: 5, value: 12}\n")
    with pytest.raises(ConfigError, match=r"faults\.0\.value: filter_pollution needs value: pollution 0\.\.10"):
        load_run(p)
    # programmatic faults: the same checks when the plant is built
    with pytest.raises(ConfigError, match=r"faults\.1\.device: motor_failure needs device: one of "
                                          r"gearbox_oil_pump_motor, .*pitch_motor_3 \('yaw_motor_4' is unknown\)"):
        _run(nrel5mw, tmp_path / "x", [{"kind": "pitch_stuck", "at_s": 1.0, "blade": 1},
                                       {"kind": "motor_failure", "at_s": 1.0, "device": "yaw_motor_4"}],
             tmax=2.0, devices=True)
    # device faults need the devices in the plant
    with pytest.raises(ConfigError, match=r"faults\.0\.kind: pump_failure acts on the peripheral device "
                                          r"models: run with the devices in the plant \(--devices"):
        _run(nrel5mw, tmp_path / "y", [{"kind": "pump_failure", "at_s": 1.0, "device": "gearbox_oil_pump"}],
             tmax=2.0)


@pytest.mark.parametrize("mode", ["full", "second_order", "pure_delay"])
def test_pitch_servo_full_faults_in_every_mode(mode):
    """Kernel level, loaded bearings (8 MN m): demand 0.2 rad on all blades; blade 1 stuck at
    0.5 s, blade 2 running away at -0.05 rad/s from 0.5 s, blade 3's motor failing at 0.5 s."""
    from test_dev_helpers import DEV
    from wtsim.devices.pitch_servo_full import (PitchServoFull, PitchServoFullParams, pitch_full_output,
                                                pitch_full_update)
    dt = 0.01
    spec = DEV.pitch_servo.model_copy(update={"mode": mode, "delay_s": 0.02})
    blk = PitchServoFull("pitch", PitchServoFullParams(
        spec=spec, step_s=dt, stuck_at_s=(0.5, np.inf, np.inf), runaway_at_s=(np.inf, 0.5, np.inf),
        runaway_rate_rad_s=(0.0, -0.05, 0.0), drive_failure_at_s=(np.inf, np.inf, 0.5)))
    x, p = blk.initial_state(), blk.pack_params()
    u = np.array([0.2, 0.2, 0.2, 8e6, 8e6, 8e6, 1.0, 1.0, 1.0])
    y = np.zeros(15)
    th, cur = [], []
    for k in range(200):
        t = k * dt
        pitch_full_update(t, dt, x, u, p)
        pitch_full_output(t + dt, x, u, y, p)
        th.append(y[0:3].copy())
        cur.append(y[6:9].copy())
    th, cur = np.array(th), np.array(cur)
    t = (np.arange(200) + 1) * dt
    after = t > 0.5 + 1e-9
    assert 0.0 < th[after, 0][0] < 0.2 and np.ptp(th[after, 0]) == 0.0          # stuck where it was
    w = t > 0.8
    assert np.polyfit(t[w], th[w, 1], 1)[0] == pytest.approx(-0.05, rel=1e-6 if mode != "full" else 2e-3)
    if mode == "full":
        assert np.all(cur[after, 0] == 0.0) and np.all(cur[after, 2] == 0.0)   # no current: stuck, supply lost
        # blade 3 without drive: the loaded bearing's friction brakes it to rest within 0.2 s
        assert th[t > 0.5 + 1e-9, 2][1] > th[t > 0.5 + 1e-9, 2][0]              # still moving at the failure
        assert np.ptp(th[t > 0.7, 2]) == 0.0 and th[-1, 2] < 0.2
    else:
        assert np.ptp(th[t > 0.52, 2]) == 0.0

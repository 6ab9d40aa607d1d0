"""Hydraulic parts (hysteresis, valve travel, pre-pressure leakage, the two-storage
circuit and its equilibrium eqs 3.57/3.58) and the Coulomb/stick friction state
machine of report 3.1.3."""
from __future__ import annotations

import numpy as np
import pytest
import yaml

from conftest import REPO
from wtsim.devices.friction import friction_step, friction_torque
from wtsim.devices.hydraulics import (check_valve_flow, derive_two_storage, hysteresis, pre_pressure_leak,
                                      pressure_switch, two_storage_equilibrium,
                                      two_storage_equilibrium_closed_form, two_storage_step, valve_travel)
from wtsim.devices.motor import derive_motor
from wtsim.devices.params import DevicesSection
from wtsim.devices.pump import derive_pump


def _sections(raw):
    return {k: raw[k] for k in ("devices", "thermal", "sensors")}


DEV = DevicesSection.model_validate(_sections(yaml.safe_load((REPO / "turbines/nrel5mw/process.yaml").read_text()))["devices"])


def test_hysteresis_pressure_switch_and_valve_travel():
    s = 0.0
    seq = []
    for x in (0, 5, 9, 11, 9, 5, 1, 0.5, 3):
        s = hysteresis(x, s, 1.0, 10.0)
        seq.append(s)
    assert seq == [0, 0, 0, 1, 1, 1, 1, 0, 0]
    on = 0.0
    seq = []
    for p in (150e5, 139e5, 150e5, 161e5, 150e5, 139e5):
        on = pressure_switch(p, on, 140e5, 160e5)
        seq.append(on)
    assert seq == [0, 1, 1, 0, 0, 1]
    # finite switching time: 0 -> 1 in exactly 0.2 s, limited
    pos, t = 0.0, 0.0
    while pos < 1.0:
        pos = valve_travel(pos, 1.0, 0.2, 0.01, 0.0, 1.0)
        t += 0.01
    assert t == pytest.approx(0.2, abs=1e-9)
    assert valve_travel(1.0, 1.0, 0.2, 0.01, 0.0, 1.0) == 1.0
    assert valve_travel(0.5, -1.0, 2.0, 0.5, -1.0, 1.0) == pytest.approx(0.0)
    assert pre_pressure_leak(0.0, 2.0, 1e5) == 2.0
    assert pre_pressure_leak(0.5e5, 2.0, 1e5) == pytest.approx(1.0)
    assert pre_pressure_leak(2e5, 2.0, 1e5) == 0.0
    assert check_valve_flow(0.5e5, 1e-9, 1e5, 1.0) == 0.0
    assert check_valve_flow(3e5, 1e-9, 1e5, 1.0) == pytest.approx(2e-4)
    assert check_valve_flow(3e9, 1e-9, 1e5, 0.1) == 0.1


@pytest.mark.parametrize("which", ["yaw", "hss_brake"])
def test_two_storage_equilibrium_matches_eq_3_58(which):
    spec = getattr(DEV, which)
    mc = derive_motor(spec.pump_motor)
    pc = derive_pump(spec.pump, mc, 400.0, 50.0)
    h = spec.hydraulics.model_copy(update={"check_valve_opening_pa": 0.0, "check_valve_max_flow_m3_s": 1.0})
    ts = derive_two_storage(h, spec.pump, 0.0)
    p_p, p_s, phi = two_storage_equilibrium(ts, pc.array(), pc.omega_rat_rad_s)
    cp, cs, cphi = two_storage_equilibrium_closed_form(ts, pc, pc.omega_rat_rad_s)
    assert p_p == pytest.approx(cp, rel=1e-8)
    assert p_s == pytest.approx(cs, rel=1e-8)
    assert phi == pytest.approx(cphi, rel=1e-8)
    # the continuously running pump ends far above its rated pressure: it must cycle
    assert p_s > spec.pump.rated_pressure_pa


def test_two_storage_charging_is_stiff_stable_and_conserves_flow():
    spec = DEV.yaw
    pc = derive_pump(spec.pump, derive_motor(spec.pump_motor), 400.0, 50.0)
    ts = derive_two_storage(spec.hydraulics, spec.pump, 1e-11)
    tsa = ts.array()
    out = np.zeros(8)
    p_p = p_s = 0.0
    relief = 0.0
    hist = []
    for k in range(2000):                                  # 20 s at 10 ms, pump at rated speed
        relief = two_storage_step(p_p, p_s, 0.01, pc.omega_rat_rad_s, pc.array(), tsa, relief, 0.0, out)
        # backward Euler: the storage balances hold exactly with the end-of-step flows
        assert ts.c_p * (out[0] - p_p) / 0.01 == pytest.approx(out[2] - out[6] - out[4] - out[3], abs=1e-12)
        assert ts.c_s * (out[1] - p_s) / 0.01 == pytest.approx(out[3] - out[7] - out[5], abs=1e-12)
        p_p, p_s = out[0], out[1]
        hist.append((p_p, p_s, relief))
    hist = np.array(hist)
    assert np.all(np.diff(hist[:, 1]) >= -1e-3)            # system side charges monotonically
    # the relief valve opened and caps the pump side within its hysteresis band
    sw, hy = spec.hydraulics.relief_switch_pa, spec.hydraulics.relief_hysteresis_pa
    assert hist[:, 2].max() == 1.0
    assert hist[-500:, 0].max() < sw + hy + 0.02e5
    assert p_s > 150e5


@pytest.mark.parametrize("which", ["yaw", "hss_brake"])
def test_two_storage_step_warm_start_finds_the_cold_root(which):
    """The backward-Euler solve starts from the pressure before the step (``_solve``'s
    ``guess``); it must land on the root the search over the whole [0, hi] finds, to the
    solver's tolerance: along a charge at rated speed with the relief valve cycling, a
    discharge through the open control valve, and the stopped pump whose pump-side
    pressure sits at the shut-off pressure of its coasting speed, near zero on the pump
    curve's infinite slope (where the cold search took some 90 residuals a step)."""
    from wtsim.devices.hydraulics import TS_N, TS_P0UV, _pump_side_pressure, _solve

    spec = getattr(DEV, which)
    pc = derive_pump(spec.pump, derive_motor(spec.pump_motor), 400.0, 50.0)
    ts = derive_two_storage(spec.hydraulics, spec.pump, 1e-11).array()
    pump = pc.array()
    out = np.zeros(8)
    a, b = np.empty(TS_N + 7), np.empty(TS_N + 7)
    a[:TS_N] = ts
    b[:TS_N] = ts
    p_p = p_s = relief = 0.0
    n = 0
    for omega, valve, steps in ((pc.omega_rat_rad_s, 0.0, 1500), (0.0, 1.0, 300), (1e-6, 0.0, 3000)):
        for _ in range(steps):
            for state in (0.0, 1.0):                     # both relief-valve openings
                warm = _pump_side_pressure(p_p, p_s, 0.01, omega, pump, ts, state, valve, a, b)
                r = omega / pump[2]
                hi = max(p_p, pump[1] * r * r, p_s + ts[TS_P0UV]) + 1.0
                a[TS_N], a[TS_N + 2], a[TS_N + 3], a[TS_N + 4], a[TS_N + 5], a[TS_N + 6] = (
                    p_p, 0.01, omega, state, p_s, valve)
                cold = _solve(2, 0.0, hi, a, pump, b, 1e-11, -1.0)       # no guess: the whole bracket
                assert warm == pytest.approx(cold, rel=1e-9, abs=2e-11 * (hi + 1.0)), (omega, valve, p_p, p_s)
                n += 1
            relief = two_storage_step(p_p, p_s, 0.01, omega, pump, ts, relief, valve, out)
            p_p, p_s = out[0], out[1]
    assert n == 2 * 4800
    assert 0.0 < p_p < 1e-6                 # the stopped pump's side at its shut-off pressure


def test_friction_sticks_below_and_breaks_away_above_the_stick_level():
    t_c, f_st, j, h, dq = 1000.0, 1.2, 50.0, 0.01, 1e-4
    om, st = 0.0, 0
    for _ in range(100):                                    # 1190 N m < 1200 N m: stuck
        om, t_f, st = friction_step(om, 1190.0, 0.0, t_c, f_st, dq, j, h, st)
        assert om == 0.0 and st == 0 and t_f == 1190.0      # friction balances the drive
    om, t_f, st = friction_step(om, 1210.0, 0.0, t_c, f_st, dq, j, h, st)
    assert st == 1 and t_f == t_c                           # breaks away, drops to Coulomb
    assert om == pytest.approx(h * 210.0 / j)
    for _ in range(99):
        om, t_f, st = friction_step(om, 1210.0, 0.0, t_c, f_st, dq, j, h, st)
    assert om == pytest.approx(100 * h * 210.0 / j, rel=1e-12)   # accelerates with drive - Coulomb
    # the drive falls below Coulomb: decelerates and sticks exactly at zero
    n = 0
    while st != 0:
        om, t_f, st = friction_step(om, 900.0, 0.0, t_c, f_st, dq, j, h, st)
        n += 1
    assert om == 0.0 and n == pytest.approx(4.2 / (100.0 / j) / h, abs=1)   # 4.2 rad/s at 100/50 rad/s^2
    om, t_f, st = friction_step(0.0, -1100.0, 0.0, t_c, f_st, dq, j, h, 0)
    assert st == 0 and om == 0.0                            # below stick in reverse too
    om, t_f, st = friction_step(0.0, -1300.0, 0.0, t_c, f_st, dq, j, h, 0)
    assert st == -1 and t_f == -t_c and om < 0


def test_friction_torque_element_for_an_external_body():
    # stuck with a residual speed: balances drive + J omega / h up to the stick level
    t_f, st = friction_torque(1e-5, 500.0, 1000.0, 1.2, 1e-3, 0, 100.0, 0.01)
    assert st == 0 and t_f == pytest.approx(500.0 + 100.0 * 1e-5 / 0.01)
    t_f, st = friction_torque(0.0, 1500.0, 1000.0, 1.2, 1e-3, 0, 100.0, 0.01)
    assert st == 1 and t_f == 1000.0
    t_f, st = friction_torque(5.0, 0.0, 1000.0, 1.2, 1e-3, 1, 0.0, 0.01)
    assert st == 1 and t_f == 1000.0                        # slipping: Coulomb against the motion
    t_f, st = friction_torque(-5.0, 0.0, 1000.0, 1.2, 1e-3, 1, 0.0, 0.01)
    assert st == -1 and t_f == -1000.0
    t_f, st = friction_torque(1e-4, 0.0, 1000.0, 1.2, 1e-3, 1, 0.0, 0.01)
    assert st == 0 and t_f == 0.0                           # quantised zero while decelerating: stick

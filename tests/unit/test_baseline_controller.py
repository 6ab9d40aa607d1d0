"""The built-in NREL 5-MW baseline: region boundaries and torque law as in
Jonkman et al. 2009 ch. 7 / DISCON.F90, pitch PI with gain scheduling and limits."""
from __future__ import annotations

import numpy as np
import pytest

from wtsim.control.baseline import BaselineController, BaselineParams, baseline_update
from wtsim.control.interface import CMD, MEAS, N_CMD, N_MEAS
from wtsim.model.turbine import load_turbine

P = load_turbine("nrel5mw").process.baseline_controller      # DISCON.F90's constants


def ctrl():
    return BaselineController("c", P)


def test_derived_region_boundaries():
    d = ctrl().derived()
    # Jonkman 2009 ch. 7: synchronous speed 1,056.3 rpm = rated 1,161.963 rpm / 1.1
    assert d["sync_speed"] * 30 / np.pi == pytest.approx(1161.963 / 1.1, rel=1e-5)
    # region 2.5 line meets K w^2 at the transition speed
    w = d["trans_speed"]
    assert P.vs_rgn2_k * w * w == pytest.approx(d["slope25"] * (w - d["sync_speed"]), rel=1e-9)
    assert P.vs_rgn2_speed_rad_s < w < P.vs_rated_gen_speed_rad_s


def _settle(gen_speed, pitch, n=3000, dt=0.01, torque0=0.0):
    c = ctrl()
    x = c.initial_state()
    x[CMD["gen_torque_demand_n_m"]] = torque0
    p = c.pack_params()
    u = np.zeros(N_MEAS)
    u[MEAS["meas_gen_speed_rad_s"]] = gen_speed
    u[MEAS["meas_blade_pitch_rad"]] = pitch
    for k in range(n):
        baseline_update(k * dt, dt, x, u, p)
    return x


@pytest.mark.parametrize("w", [60.0, 80.0, 100.0, 110.0])
def test_torque_law_by_region(w):
    d = ctrl().derived()
    x = _settle(w, 0.0)
    q = x[CMD["gen_torque_demand_n_m"]][0]
    if w <= P.vs_cut_in_speed_rad_s:
        expect = 0.0
    elif w < P.vs_rgn2_speed_rad_s:
        expect = d["slope15"] * (w - P.vs_cut_in_speed_rad_s)
    elif w < d["trans_speed"]:
        expect = P.vs_rgn2_k * w * w
    else:
        expect = d["slope25"] * (w - d["sync_speed"])
    assert q == pytest.approx(expect, rel=1e-9, abs=1e-9)


def test_region3_constant_power_and_torque_rate_limit():
    x = _settle(125.0, 0.1, n=2, torque0=40000.0)
    # rate limit: at most 15 kN m/s * 0.01 s per call
    assert x[CMD["gen_torque_demand_n_m"]][0] == pytest.approx(40000.0 + 2 * 150.0)
    x = _settle(125.0, 0.1, n=5000, torque0=40000.0)
    assert x[CMD["gen_torque_demand_n_m"]][0] == pytest.approx(P.vs_rated_power_w / 125.0, rel=1e-6)


def test_pitch_pi_gain_scheduling_and_limits():
    # overspeed holds the pitch rising at the rate limit, capped at PC_MaxPit
    x = _settle(130.0, 0.2, n=1)
    assert x[CMD["pitch_demand_rad"]][0] == pytest.approx(0.2 + P.pc_max_rate_rad_s * 0.01)
    # underspeed with the blades held at 0.05 rad: the command moves down at the
    # rate limit relative to the measured pitch, and the integrator saturates at
    # the minimum pitch (anti-windup), not below
    x = _settle(100.0, 0.05, n=4000)
    assert x[CMD["pitch_demand_rad"]][0] == pytest.approx(0.05 - P.pc_max_rate_rad_s * 0.01)
    integral = x[N_CMD + 1]
    assert integral == pytest.approx(P.pc_min_pitch_rad, abs=1e-12)

"""The BladeEffectiveWind block in a compiled diagram: contract, outputs,
determinism, periodic components, oblique inflow of the mean wind, events."""
from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit

from wtsim.errors import ConfigError
from wtsim.external.blade_wind import BladeEffectiveWind, bench_sampling, bench_synthesis
from wtsim.external.turbulence.iec_events import eog, ews
from wtsim.external.turbulence.periodic import (oblique_delay_parameters, periodic_components,
                                                rotor_geometry)
from wtsim.io.channels import Channel
from wtsim.sim.block import Block, Params, Signal
from wtsim.sim.runner import Recorder, Simulation
from wtsim.sim.scheduler import Diagram

RPM = 12.1
OMEGA = RPM * math.pi / 30


class SpinP(Params):
    omega_rad_s: float = 1.0


@njit(cache=True)
def _spin_out(t, x, u, y, p):
    y[0] = x[0]
    y[1] = p[0]


@njit(cache=True)
def _spin_upd(t, dt, x, u, p):
    x[0] = (x[0] + p[0] * dt) % (2.0 * math.pi)


class Spin(Block):
    """Constant-speed rotor: wrapped azimuth from its state."""

    outputs = (Signal("rotor_azimuth_rad", "rad"), Signal("rotor_speed_rad_s", "rad/s"))
    states = (Signal("rotor_azimuth_rad", "rad"),)
    Params = SpinP
    output_kernel = _spin_out
    update_kernel = _spin_upd

    def pack_params(self):
        return np.array([self.params.omega_rad_s])


@pytest.fixture(scope="module")
def wind(nrel5mw):
    return BladeEffectiveWind.from_spec(nrel5mw, 16.0, "B", 1, 120.0, 0.02, 0.2,
                                        math.radians(10.0), rpm=RPM)


def test_block_runs_in_a_diagram_and_matches_offline_evaluation(wind):
    dt = 0.01
    d = Diagram([Spin("rotor", SpinP(omega_rad_s=OMEGA)), wind], dt)
    names = [s.name for s in wind.outputs]
    assert {"blade_wind_speed_m_s", "blade_tangential_wind_m_s", "hub_wind_speed_m_s",
            "wind_direction_rad"} <= set(names)
    ch = [Channel(f"B{k}", "m/s", "blade_wind_speed_m_s", k) for k in range(3)] + [
        Channel("T0", "m/s", "blade_tangential_wind_m_s", 0), Channel("H", "m/s", "hub_wind_speed_m_s"),
        Channel("D", "rad", "wind_direction_rad"), Channel("F", "-", "wind_extrapolation_flag"),
        Channel("A", "rad", "rotor_azimuth_rad")]
    rec = Recorder(d, ch, capacity=20000)
    Simulation(d, rec).advance(12000)
    data = rec.data()
    t, psi = data[:, 0], data[:, 8]
    ref = wind.evaluate(t, psi)
    assert np.allclose(data[:, 1:4], ref["blade_wind_speed_m_s"], atol=1e-10)
    assert np.allclose(data[:, 4], ref["blade_tangential_wind_m_s"][:, 0], atol=1e-10)
    assert np.allclose(data[:, 5], ref["hub_wind_speed_m_s"], atol=1e-10)
    assert np.all(data[:, 6] == pytest.approx(math.radians(10.0)))
    assert np.all(data[:, 7] == 0.0)
    assert data[:, 1:4].std(axis=0) == pytest.approx(np.full(3, 2.0), rel=0.25)


def test_determinism_of_the_block(nrel5mw):
    a = BladeEffectiveWind.from_spec(nrel5mw, 12.0, "A", 5, 60.0, 0.02, rpm=RPM).pack_params()
    b = BladeEffectiveWind.from_spec(nrel5mw, 12.0, "A", 5, 60.0, 0.02, rpm=RPM).pack_params()
    c = BladeEffectiveWind.from_spec(nrel5mw, 12.0, "A", 6, 60.0, 0.02, rpm=RPM).pack_params()
    assert np.array_equal(a, b) and a.shape == c.shape and not np.array_equal(a, c)


def test_no_turbulence_gives_the_periodic_components(nrel5mw):
    blk = BladeEffectiveWind.from_spec(nrel5mw, 14.0, None, shear_exp=0.2)
    assert blk.params.helices is None
    g = rotor_geometry(nrel5mw)
    psi = np.radians(np.arange(0, 360, 15.0))
    out = blk.evaluate(np.zeros_like(psi), psi)
    c = periodic_components(g, psi, 14.0, 0.0, 0.2)
    ax = 14.0 * math.cos(g.tilt_up_rad)
    assert np.allclose(out["blade_wind_speed_m_s"][:, 0], ax + c["shear"] + c["tower"], atol=1e-12)
    c2 = periodic_components(g, psi + 2 * math.pi / 3, 14.0, 0.0, 0.2)
    assert np.allclose(out["blade_wind_speed_m_s"][:, 1], ax + c2["shear"] + c2["tower"], atol=1e-12)
    assert np.allclose(out["blade_tangential_wind_m_s"][:, 0], c["tangential"])
    assert np.allclose(out["hub_wind_speed_m_s"], 14.0)
    # blade down: shear deficit plus the tower shadow, about 2.1 m/s below the top value
    k_down = 12
    assert out["blade_wind_speed_m_s"][0, 0] - out["blade_wind_speed_m_s"][k_down, 0] == pytest.approx(
        c["shear"][0] + c["tower"][0] - c["shear"][k_down] - c["tower"][k_down])
    assert c["tower"][k_down] < -0.3


def test_mean_wind_ramp_is_delayed_per_blade_at_yaw(nrel5mw):
    """Taylor's hypothesis applies to the mean wind table too: a ramp of slope s at
    20 deg yaw gives each blade -s dt_max cos(Psi_X - Psi_obl) (eq. 5.71)."""
    from wtsim.external.turbulence.iec_events import ramp
    ev = ramp(10.0, 14.0, 20.0, 60.0)
    yaw = math.radians(20.0)
    blk = BladeEffectiveWind.from_spec(nrel5mw, 12.0, None, shear_exp=0.0, yaw_error_rad=yaw,
                                       tower_shadow=False, event=ev)
    g = rotor_geometry(nrel5mw)
    t = np.arange(30.0, 50.0, 0.01)
    psi = np.mod(OMEGA * t, 2 * math.pi)
    out = blk.evaluate(t, psi)
    cax = math.cos(yaw) * math.cos(g.tilt_up_rad)
    s = 4.0 / 40.0
    for ix in range(3):
        U = np.interp(t, ev.time_s, ev.speed_m_s)
        dtm, pob = np.array([oblique_delay_parameters(u, yaw, g.tilt_up_rad, 42.0, 0.0) for u in U]).T
        expect = cax * (U - s * dtm * np.cos(psi + ix * 2 * math.pi / 3 - pob))
        assert np.allclose(out["blade_wind_speed_m_s"][:, ix], expect, atol=1e-9)


def test_event_shear_columns_reach_the_blades(nrel5mw):
    e = ews(16.0, 126.0, 90.0, "IB", "vertical", +1, t_start_s=10.0)
    blk = BladeEffectiveWind.from_spec(nrel5mw, 16.0, None, event=e, tower_shadow=False)
    out = blk.evaluate(np.array([5.0, 16.0, 16.0]), np.array([0.0, 0.0, math.pi]))
    up, down = out["blade_wind_speed_m_s"][1, 0], out["blade_wind_speed_m_s"][2, 0]
    before = out["blade_wind_speed_m_s"][0, 0]
    amp = e.info["amplitude_m_s"]
    # at T/2 the linear shear adds +/- 2 amp (dz / D) at the 2/3 R points (dz ~ 42 m)
    assert (up - before) == pytest.approx(2 * amp * 42 / 126 * math.cos(0.0873) ** 2, rel=0.03)
    assert up - down > 2 * 2 * amp * 40 / 126
    g = eog(16.0, 126.0, 90.0, "IB", t_start_s=10.0)
    b2 = BladeEffectiveWind.from_spec(nrel5mw, 16.0, "B", 2, 60.0, event=g, rpm=RPM)
    o2 = b2.evaluate(np.array([15.25]), np.array([0.0]))
    assert o2["hub_wind_speed_m_s"][0] == pytest.approx(16 + 0.74 * g.info["v_gust_m_s"], abs=4.0)


def test_configuration_errors(nrel5mw):
    with pytest.raises(ConfigError, match="nominal rotor speed"):
        BladeEffectiveWind.from_spec(nrel5mw, 16.0, "B", rpm=0.0)
    with pytest.raises(ValueError):
        BladeEffectiveWind.from_spec(nrel5mw, 16.0, "Z", rpm=12.1)


def test_benchmark_helpers_return_figures(nrel5mw):
    s = bench_synthesis(nrel5mw, tmax=600.0, dt=0.02)
    assert (s["helices"], s["samples"]) == (6, 30000) and s["total_s"] > 0
    b = bench_sampling(nrel5mw, n_steps=20000)
    assert b["steps"] == 20000 and b["us_per_step"] > 0

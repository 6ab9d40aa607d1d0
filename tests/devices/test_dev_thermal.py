"""Thermal networks (report 4.4): held at rated losses and flows every network
settles to the rated temperatures it was parameterised from (0.1 K); the brake
disc under the design braking reaches its design maximum (2 %)."""
from __future__ import annotations

import numpy as np
import pytest

from test_dev_helpers import DEV, TH, Ramp, RampP, run, sig, source
from wtsim.devices.generator_cooling import GeneratorCooling, GeneratorCoolingParams, generator_rated_losses
from wtsim.devices.motor import motor_operating_point
from wtsim.devices.params import BrakeThermalSpec, MassSpec
from wtsim.dynamics.thermal.brake_thermal import (BrakeThermal, BrakeThermalParams, derive_brake_thermal,
                                                  first_order_max_rise, ramp_response_max)
from wtsim.dynamics.thermal.gearbox_thermal import GearboxThermal, GearboxThermalParams, derive_gearbox_thermal
from wtsim.dynamics.thermal.generator_thermal import (GeneratorThermal, GeneratorThermalParams,
                                                      derive_generator_thermal)
from wtsim.dynamics.thermal.networks import NacelleThermal, NacelleThermalParams
from wtsim.numerics.linalg import expm
from wtsim.numerics.thermal_network import ThermalNetwork


def test_expm_and_network_builder():
    a = np.array([[-3.0, 1.0, 0.0], [2.0, -5.0, 1.0], [0.0, 4.0, -40.0]])
    import scipy.linalg
    assert np.allclose(expm(a * 7.3), scipy.linalg.expm(a * 7.3), rtol=1e-12, atol=1e-15)
    net = ThermalNetwork(["x"], ["t_amb", "q"], outputs=["loss"])
    net.capacity_of("x", 100.0)
    net.conductance("x", "t_amb", 2.0)
    net.heat("x", {"q": 1.0})
    net.output("loss", {"x": 2.0, "t_amb": -2.0})
    b = net.build()
    assert b.steady_state([290.0, 50.0], [])[0] == pytest.approx(315.0)
    assert b.time_constants([])[0] == pytest.approx(50.0)
    with pytest.raises(ValueError, match="capacities missing"):
        ThermalNetwork(["x", "y"], []).build()


GBX = derive_gearbox_thermal(TH.gearbox, DEV.gearbox, DEV.gearbox_oil.oil, DEV.gearbox_oil.pump.rated_flow_m3_s)
RL = generator_rated_losses(DEV.generator)
GEN = derive_generator_thermal(TH.generator, RL, DEV.generator_cooling.water,
                               DEV.generator_cooling.pump.rated_flow_m3_s)


@pytest.fixture(scope="module")
def rated_day():
    """Gearbox, generator, radiator and nacelle networks, held at rated for 24 h."""
    dt = 1.0
    gbx_heat = GBX.network.heat_outputs(GBX.rated_temps_k, GBX.rated_inputs, GBX.rated_coefs)[0]
    gen_heat = GEN.network.heat_outputs(GEN.rated_temps_k, GEN.rated_inputs, GEN.rated_coefs)[0]
    cool = GeneratorCooling("gencool", GeneratorCoolingParams(spec=DEV.generator_cooling, supply=DEV.supply,
                                                              step_s=dt, initial_temp_k=300.0, initial_running=False),
                            connect={"gen_water_out_temp_k": "src.rated_gen_water_out_k"})
    wc = cool.constants
    om = wc.pump.omega_rat_rad_s
    pump_loss = motor_operating_point(400.0, 2 * np.pi * 50, om, 1.0, wc.motor.array())[4] + wc.pump.viscous_n_m_s * om ** 2
    aux = TH.nacelle.rated_heat_w - gbx_heat - gen_heat - pump_loss   # HEX leakage + oil pump: the rest of the rated heat
    w_oil = GBX.rated_coefs[0]
    blocks = [
        source("src", [sig("gbx_mesh_loss_w"), sig("gbx_ssb_loss_w"), sig("gbx_fsb_loss_w"),
                       sig("gbx_oil_capacity_rate_w_k"), sig("gbx_oil_inlet_temp_k"),
                       sig("gen_stator_cu_loss_w", 3), sig("gen_rotor_cu_loss_w", 3),
                       sig("gen_front_bearing_loss_w"), sig("gen_rear_bearing_loss_w"),
                       sig("hex_water_out_temp_k"), sig("gen_speed_rad_s"), sig("ambient_temp_k"),
                       sig("brake_heat_to_nacelle_w"), sig("hex_heat_loss_w"), sig("gbx_oil_pump_loss_w"),
                       sig("gen_water_pump_on"),
                       sig("hub_wind_speed_m_s"), sig("rated_gen_water_out_k")],
               [*GBX.rated_inputs[:3], w_oil, GBX.rated_inputs[3],
                *[RL.stator_cu_per_phase_w] * 3, *[RL.rotor_cu_per_phase_w] * 3, RL.front_bearing_w,
                RL.rear_bearing_w, TH.generator.rated_water_in_temp_k, RL.speed_rad_s,
                DEV.generator_cooling.radiator.rated_ambient_temp_k, 0.0, aux, 0.0, 1.0,
                DEV.generator_cooling.radiator.rated_roof_wind_m_s / DEV.generator_cooling.radiator.roof_wind_factor,
                TH.generator.rated_water_out_temp_k]),
        GearboxThermal("gbxth", GearboxThermalParams(spec=TH.gearbox, losses=DEV.gearbox, oil=DEV.gearbox_oil.oil,
                                                     rated_oil_flow_m3_s=DEV.gearbox_oil.pump.rated_flow_m3_s,
                                                     step_s=dt)),
        GeneratorThermal("genth", GeneratorThermalParams(spec=TH.generator, losses=DEV.generator,
                                                         water=DEV.generator_cooling.water,
                                                         rated_water_flow_m3_s=DEV.generator_cooling.pump.rated_flow_m3_s,
                                                         step_s=dt)),
        cool,
        NacelleThermal("nacelle", NacelleThermalParams(spec=TH.nacelle, step_s=dt, initial_temp_k=298.15)),
    ]
    names = ["gbx_mesh_temp_k", "gbx_oil_sump_temp_k", "gbx_housing_temp_k", "gbx_ssb_temp_k", "gbx_fsb_temp_k",
             "gbx_heat_to_nacelle_w", "gbx_oil_heat_w", "gen_air_gap_temp_k", "gen_housing_temp_k",
             "gen_front_bearing_temp_k", "gen_rear_bearing_temp_k", "gen_water_out_temp_k", "radiator_out_temp_k",
             "nacelle_temp_k", "gen_water_heat_w", "gen_water_flow_m3_s", "radiator_heat_w"]
    names3 = ["gen_stator_winding_temp_k", "gen_rotor_winding_temp_k", "gen_stator_iron_temp_k"]
    t, y = run(blocks, dt, 24 * 3600, [(n, 0) for n in names] + [(n, i) for n in names3 for i in range(3)],
               every=600)
    return t, y


def test_gearbox_network_settles_to_its_rated_temperatures(rated_day):
    t, y = rated_day
    got = [y[(n, 0)][-1] for n in ("gbx_mesh_temp_k", "gbx_oil_sump_temp_k", "gbx_housing_temp_k",
                                   "gbx_ssb_temp_k", "gbx_fsb_temp_k")]
    assert np.max(np.abs(np.array(got) - GBX.rated_temps_k)) < 0.1
    assert y[("gbx_mesh_temp_k", 0)][0] < GBX.rated_temps_k[0] - 20            # it did heat up
    w = GBX.rated_coefs[0]
    assert y[("gbx_oil_heat_w", 0)][-1] == pytest.approx(w * (TH.gearbox.rated_oil_temp_k - TH.gearbox.rated_oil_in_temp_k), rel=1e-3)


def test_generator_network_settles_to_its_rated_temperatures(rated_day):
    t, y = rated_day
    s = TH.generator
    for i in range(3):
        assert y[("gen_stator_winding_temp_k", i)][-1] == pytest.approx(s.rated_stator_cu_temp_k, abs=0.1)
        assert y[("gen_rotor_winding_temp_k", i)][-1] == pytest.approx(s.rated_rotor_cu_temp_k, abs=0.1)
        assert y[("gen_stator_iron_temp_k", i)][-1] == pytest.approx(s.rated_stator_fe_temp_k, abs=0.1)
    for n, v in (("gen_air_gap_temp_k", s.rated_air_out_temp_k), ("gen_housing_temp_k", s.rated_housing_temp_k),
                 ("gen_front_bearing_temp_k", s.rated_front_bearing_temp_k),
                 ("gen_rear_bearing_temp_k", s.rated_rear_bearing_temp_k),
                 ("gen_water_out_temp_k", s.rated_water_out_temp_k)):
        assert y[(n, 0)][-1] == pytest.approx(v, abs=0.1), n
    # the water flow is the pump's own rated flow; the water takes the rated heat
    assert y[("gen_water_flow_m3_s", 0)][-1] == pytest.approx(DEV.generator_cooling.pump.rated_flow_m3_s, rel=1e-6)
    w = GEN.rated_coefs[0]
    assert y[("gen_water_heat_w", 0)][-1] == pytest.approx(w * (s.rated_water_out_temp_k - s.rated_water_in_temp_k), rel=1e-3)


def test_radiator_and_nacelle_settle_to_their_rated_temperatures(rated_day):
    t, y = rated_day
    assert y[("radiator_out_temp_k", 0)][-1] == pytest.approx(DEV.generator_cooling.radiator.rated_out_temp_k, abs=0.1)
    assert y[("nacelle_temp_k", 0)][-1] == pytest.approx(TH.gearbox.rated_surrounding_temp_k, abs=0.1)
    w = GEN.rated_coefs[0]
    assert y[("radiator_heat_w", 0)][-1] == pytest.approx(
        w * (TH.generator.rated_water_out_temp_k - DEV.generator_cooling.radiator.rated_out_temp_k), rel=1e-3)


# --------------------------------------------------------------------------- brake disc


def _brake_case(spec, torque, inertia, rate=10):
    bt = BrakeThermal("brkth", BrakeThermalParams(spec=spec, design_torque_n_m=torque, hss_inertia_kg_m2=inertia,
                                                  step_s=0.01, initial_temp_k=298.15), rate=rate)
    c = bt.constants
    blocks = [Ramp("ramp", RampP(q0=c.braking_power_w, t_end=c.braking_time_s)),
              source("nac", [sig("nacelle_temp_k")], [298.15]), bt]
    t, y = run(blocks, 0.01, 6000, [("brake_disc_outer_temp_k", 0), ("brake_disc_inner_temp_k", 0)])
    return c, t, y


def test_brake_disc_reaches_its_design_maximum_nrel():
    c, t, y = _brake_case(TH.brake, DEV.hss_brake.design_torque_n_m, DEV.hss_brake.hss_inertia_kg_m2)
    rise = y[("brake_disc_outer_temp_k", 0)].max() - 298.15
    assert rise == pytest.approx(TH.brake.design_max_outer_rise_k, rel=0.02)
    assert c.braking_time_s == pytest.approx(DEV.hss_brake.hss_inertia_kg_m2 * 122.9096 / 28116.2, rel=1e-12)
    # the maximum comes before standstill, the inner ring follows
    assert t[np.argmax(y[("brake_disc_outer_temp_k", 0)])] < c.braking_time_s
    assert y[("brake_disc_inner_temp_k", 0)][-1] > 298.15 + 50


def test_brake_disc_design_report_fig_4_25_case():
    """Report Fig. 4.25: t_brk = 21.3 s, P_brk = 1626.1 kW (left) and half power in
    10.6 s (right).  The disc and its design maximum are stated assumptions (the
    figure's temperature axis is not in the transcription)."""
    om, q0, t_brk = 157.08, 1626.1e3, 21.3
    torque = q0 / om
    inertia = t_brk * torque / om
    spec = BrakeThermalSpec(design_max_outer_rise_k=250.0, design_speed_rad_s=om,
                            outer_ring=MassSpec(mass_kg=100.0, specific_heat_j_kg_k=460.0),
                            inner_ring=MassSpec(mass_kg=80.0, specific_heat_j_kg_k=460.0),
                            outer_to_surrounding_fraction=0.1, inner_to_surrounding_fraction=0.2)
    c = derive_brake_thermal(spec, torque, inertia)
    assert c.braking_power_w == pytest.approx(1626.1e3)
    assert c.braking_time_s == pytest.approx(21.3)
    assert c.iterations >= 1
    # the first-order estimate (eq 4.65) alone misses the full model's maximum: why the report iterates
    first = derive_brake_thermal(spec, torque, inertia, iterate=False)
    miss = ramp_response_max(first.network, q0, t_brk) / 250.0 - 1
    assert abs(miss) > 0.02
    assert first_order_max_rise(first.tau_o_first_order_s, q0, 46000.0, 1 / t_brk) == pytest.approx(250.0, rel=1e-9)
    # simulated in the block (0.1 s step): design maximum within 2 %
    c2, t, y = _brake_case(spec, torque, inertia)
    assert y[("brake_disc_outer_temp_k", 0)].max() - 298.15 == pytest.approx(250.0, rel=0.02)
    # right half of Fig. 4.25: same torque from half the speed, 813 kW for 10.6 s: a lower peak
    half = ramp_response_max(c.network, q0 / 2, t_brk / 2)
    assert 0.2 * 250.0 < half < 0.5 * 250.0
    with pytest.raises(ValueError, match="adiabatic"):
        derive_brake_thermal(spec.model_copy(update={"design_max_outer_rise_k": 400.0}), torque, inertia)

"""The peripheral-device plant (--devices) of a direct drive, a turbine without a gearbox:
the IEA 15-MW monopile deck (ElastoDyn GBRatio 1) as ``--turbine DECK.fst`` derives it.

(a) The derived process file holds devices, thermal and sensors sections without the
    gearbox, its oil system and its thermal network, and they validate together (the
    water chain radiator -> generator -> radiator); the gearbox entries go together and
    a gearbox signal on a sensor is refused, at load of the sections and when the plant
    is built;
(b) 60 s at 10 m/s with the devices (rigid structure, ROSCO) run without a trip, the
    generator thermal network heats from ambient toward its rated temperatures, and no
    gearbox channel is reported;
(c) a gearbox-oil pump, motor or filter fault on this turbine is one ConfigError, and one
    line with exit code 2 from ``wtsim run SCENARIO``.
"""
from __future__ import annotations

import copy

import numpy as np
import pytest
import yaml
from pydantic import ValidationError
from typer.testing import CliRunner

from conftest import make_run
from wtsim.errors import ConfigError
from wtsim.model.process import (DevicesFile, _rosco_root, check_device_sections, device_sections_problem,
                                 rated_chain_mismatches)

IEA15_FST = "Examples/Test_Cases/IEA-15-240-RWT/IEA-15-240-RWT-Monopile/IEA-15-240-RWT-Monopile.fst"
C0 = 273.15


@pytest.fixture(scope="module")
def fst():
    return _rosco_root() / IEA15_FST


@pytest.fixture(scope="module")
def iea15(fst):
    from wtsim.model.turbine import load_turbine
    return load_turbine(fst)


def _sections(turbine) -> dict:
    return {k: getattr(turbine.process, k).model_dump() for k in ("devices", "thermal", "sensors")}


# --------------------------------------------------------------------------- (a) the sections


def test_derived_direct_drive_has_device_sections_without_a_gearbox(iea15):
    p = iea15.process
    assert iea15.deck.direct_drive and iea15.deck.gearbox_ratio == 1.0
    assert p.devices is not None and p.thermal is not None and p.sensors is not None
    assert p.devices.gearbox is None and p.devices.gearbox_oil is None and p.thermal.gearbox is None
    assert not p.devices.has_gearbox
    assert not any(c.signal.startswith(("gbx_", "hex_")) for c in p.sensors.channels)
    assert "radiator_out_temp_k" in [c.signal for c in p.sensors.channels]    # the generator water inlet
    f = DevicesFile.model_validate(_sections(iea15))
    assert rated_chain_mismatches(f, tol_k=1e-3) == [] and device_sections_problem(p) is None
    g, rad = p.thermal.generator, p.devices.generator_cooling.radiator
    assert g.rated_water_in_temp_k == rad.rated_out_temp_k
    assert g.rated_water_out_temp_k == pytest.approx(rad.rated_in_temp_k, abs=1e-3)


def test_gearbox_entries_go_together_and_no_gearbox_signal_is_measured(iea15, nrel5mw):
    raw = _sections(iea15)
    ged = _sections(nrel5mw)
    # devices: gearbox without gearbox_oil
    r = copy.deepcopy(raw)
    r["devices"]["gearbox"] = ged["devices"]["gearbox"]
    with pytest.raises(ValidationError, match="gearbox_oil is missing: give gearbox and gearbox_oil together"):
        DevicesFile.model_validate(r)
    # a gearbox thermal network without the gearbox, and the gearbox without its thermal network
    r = copy.deepcopy(raw)
    r["thermal"]["gearbox"] = ged["thermal"]["gearbox"]
    with pytest.raises(ValidationError, match=r"thermal\.gearbox: expected none: the devices section has no "
                                              r"gearbox"):
        DevicesFile.model_validate(r)
    r = copy.deepcopy(ged)
    r["thermal"]["gearbox"] = None
    with pytest.raises(ValidationError, match=r"thermal\.gearbox: required key is missing"):
        DevicesFile.model_validate(r)
    # the water chain without the HEX
    r = copy.deepcopy(raw)
    r["thermal"]["generator"]["rated_water_in_temp_k"] += 1.0
    with pytest.raises(ValidationError, match=r"rated cooling chain inconsistent: thermal\.generator\."
                                              r"rated_water_in_temp_k = .* but devices\.generator_cooling\."
                                              r"radiator\.rated_out_temp_k"):
        DevicesFile.model_validate(r)
    # a sensor on a gearbox signal
    r = copy.deepcopy(raw)
    r["sensors"]["channels"][4]["signal"] = "hex_water_out_temp_k"
    with pytest.raises(ValidationError, match=r"sensors\.channels\.4\.signal: expected a signal of a turbine "
                                              r"without a gearbox .*; got 'hex_water_out_temp_k'"):
        DevicesFile.model_validate(r)
    # the process file's sections are checked together when the plant is built with the devices:
    # one ConfigError naming the process file and the key
    from wtsim.devices.params import SensorsSection
    bad = iea15.process.model_copy(update={"sensors": SensorsSection.model_validate(r["sensors"])})
    with pytest.raises(ConfigError) as e:
        check_device_sections(bad, iea15.process_file)
    assert e.value.file == str(iea15.process_file) and e.value.key == "sensors.channels.4.signal"
    hot = iea15.process.thermal.generator.model_copy(update={"rated_water_out_temp_k": 330.0})
    bad = iea15.process.model_copy(update={"thermal": iea15.process.thermal.model_copy(update={"generator": hot})})
    with pytest.raises(ConfigError, match=r"thermal\.generator\.rated_water_out_temp_k: expected 320\.650 K, the "
                                          r"rated cooling chain's devices\.generator_cooling\.radiator\.rated_in_temp_k "
                                          r".*; got 330\.000 K"):
        check_device_sections(bad, iea15.process_file)
    check_device_sections(nrel5mw.process, nrel5mw.process_file)        # the geared chain passes


# --------------------------------------------------------------------------- (b) the plant


@pytest.mark.slow
def test_direct_drive_device_plant_runs_and_heats_the_generator(iea15, fst, tmp_path):
    """60 s at 10 m/s (just below the 10.59 m/s rated wind), ambient 25 degC (the chain's
    rated ambient), cold start: production throughout, no trip; the stator windings, the
    bearings and the nacelle warm from ambient toward their rated temperatures."""
    from wtsim.session import simulate

    res = simulate(make_run(turbine=str(fst), controller="rosco", structure="rigid", aero="rotor_effective",
                            wind="10", tmax=60.0, devices=True, ambient=25.0, dt_out=0.5, stats_from=30.0),
                   tmp_path, turbine=iea15)
    assert res.error is None, res.error
    ch = res.summary["channels"]
    assert not [n for n in res.names if n.startswith("Gbx")] and not [n for n in ch if n.startswith("Gbx")]
    assert ch["SupTrip"]["max"] == 0 and ch["SupState"]["min"] == ch["SupState"]["max"] == 2
    assert ch["HSSBrTq"]["max"] == 0.0
    assert 10.0e3 < ch["GenPwr"]["mean"] < 15.0e3                              # kW
    g, t = iea15.process.thermal.generator, res.channel("Time")
    for name, rated in (("GenStatT1", g.rated_stator_cu_temp_k), ("GenBrgFT", g.rated_front_bearing_temp_k),
                        ("GenBrgRT", g.rated_rear_bearing_temp_k), ("NacT", g.rated_surrounding_temp_k)):
        x = res.channel(name)
        assert x[0] == pytest.approx(25.0, abs=0.5), name                        # cold start at ambient
        assert np.all(np.diff(x[t >= 2.0]) >= -1e-6), (name, "heats monotonically")
        assert 25.0 < x[-1] < rated - C0, (name, x[-1], rated - C0)              # on the way to rated
    # the windings heat at the rate of their copper loss in the copper alone (cold start, all storages at
    # ambient): 3 I_s^2 R_s / (m c), I_s = P_el / (3 U_ph cos phi) -- 0.011 K/s at 12.7 MW
    d = iea15.process.devices.generator
    p_el = res.channel("GenPwr")[t >= 10.0].mean() * 1e3
    q_cu = p_el ** 2 * d.stator_resistance_ohm / (d.stator_voltage_v * d.stator_cos_phi) ** 2
    rate = q_cu / (g.stator_cu.mass_kg * g.stator_cu.specific_heat_j_kg_k)
    x = res.channel("GenStatT1")
    slope = np.polyfit(t[t >= 10.0], x[t >= 10.0], 1)[0]
    assert 0.85 * rate < slope < 1.01 * rate, (slope, rate)
    # water pump off below 40 degC in the windings (the absent gearbox oil never switches it)
    assert ch["GenWatQ"]["max"] == 0.0


# --------------------------------------------------------------------------- (c) gearbox faults


@pytest.mark.parametrize("fault, key, names", [
    ({"kind": "pump_failure", "at_s": 5.0, "device": "gearbox_oil_pump"}, "faults.1.device",
     "expected one of generator_water_pump, yaw_brake_pump, hss_brake_pump"),
    ({"kind": "motor_failure", "at_s": 5.0, "device": "gearbox_oil_pump_motor"}, "faults.1.device",
     "expected one of generator_water_pump_motor, yaw_brake_pump_motor"),
    ({"kind": "filter_pollution", "at_s": 5.0, "value": 2.0}, "faults.1.kind",
     "expected a fault of a device this turbine has"),
])
def test_gearbox_oil_fault_on_a_direct_drive_is_a_config_error(iea15, fst, tmp_path, fault, key, names):
    from wtsim.model.plant import build_plant
    faults = [{"kind": "motor_failure", "at_s": 1.0, "device": "yaw_motor_2"}, fault]
    run = make_run(turbine=str(fst), structure="rigid", aero="rotor_effective", wind="10", tmax=10.0,
                   devices=True, faults=faults)
    with pytest.raises(ConfigError) as e:
        build_plant(iea15, run, tmp_path)
    assert e.value.key == key and e.value.problem.startswith(names), e.value.problem
    assert "direct drive: no gearbox oil system" in e.value.problem
    assert ("got 'filter_pollution'" if fault["kind"] == "filter_pollution" else f"got {fault['device']!r}") \
        in e.value.problem


def test_gearbox_oil_fault_in_a_scenario_is_one_line_and_exit_2(fst, tmp_path):
    from wtsim.cli import app
    p = tmp_path / "case.yaml"
    p.write_text(yaml.safe_dump({
        "turbine": str(fst), "controller": "rosco", "structure": "rigid", "aero": "rotor_effective",
        "duration_s": 20.0, "wind": {"spec": "10"}, "devices": True,
        "faults": [{"kind": "pump_failure", "at_s": 5.0, "device": "gearbox_oil_pump"}]}))
    r = CliRunner().invoke(app, ["run", str(p), "--out", str(tmp_path / "o")])
    out = r.output.strip()
    assert r.exit_code == 2, out
    assert len(out.splitlines()) == 1 and out.startswith(f"error: {p}: faults.0.device: "), out
    assert "faults.0.device: expected one of generator_water_pump, yaw_brake_pump, hss_brake_pump" in out
    assert out.endswith("got 'gearbox_oil_pump'") and "Traceback" not in out
    assert not (tmp_path / "o" / "wtsim.out").exists()

"""Sizing the devices, thermal networks, sensors and DFIG section from rated data
(wtsim.model.sizing).

(a) The NREL 5-MW rated data reproduce the hand-written sections of
    turbines/nrel5mw/process.yaml within stated tolerances;
(b) the NREL 2.8-MW and the IEA 15-MW (direct drive) are sized into valid sections
    that every device derivation accepts, scale with the stated laws, and render to
    YAML that reads back to the same values;
(c) every leaf line of the YAML carries its note;
(d) the NREL 5-MW plant with the sized sections runs with the devices at rated wind
    without a trip, its temperatures holding at their rated values.

The rated data are literal numbers: ../shared/reference/nrel5mw.md and the decks
under .venv/.../Examples/Test_Cases (ElastoDyn, ServoDyn, AeroDyn tower, DISCON.IN;
rated wind and thrust of the 2.8 and 15 MW from their Cp/Ct tables at fine pitch and
rated rotor speed).
"""
from __future__ import annotations

import dataclasses
import math
import re

import numpy as np
import pytest
import yaml

from conftest import REPO
from wtsim.devices import params as P
from wtsim.dynamics.electric.dfig_params import ElectricalSpec
from wtsim.model.process import DevicesFile, rated_chain_mismatches
from wtsim.model.sizing import RatedData, Sized, leaves, plain, render_yaml, size_devices
from wtsim.model.sizing.base import format_number, format_scalar, given

# NREL 5-MW: nrel5mw.md (Jonkman 2009, DISCON.F90 baseline, turbine-models operating data at
# 11.4 m/s), ElastoDyn (blade mass integrated as ElastoDyn does), AeroDyn tower top 3.87 m
NREL5 = RatedData(
    rated_power_w=5.0e6, rated_gen_speed_rad_s=122.9096, min_gen_speed_rad_s=70.16224, gear_ratio=97.0,
    gearbox_efficiency=1.0, generator_efficiency=0.944, rotor_diameter_m=126.0, hub_height_m=90.0, n_blades=3,
    blade_mass_kg=17536.6, hub_mass_kg=56780.0, rotor_inertia_kg_m2=3.8759e7, gen_inertia_kg_m2=534.116,
    nacelle_mass_kg=240000.0, nacelle_yaw_inertia_kg_m2=2.60789e6, tower_top_diameter_m=3.87,
    hss_brake_torque_n_m=28116.2, hss_brake_deploy_s=0.6, max_pitch_rate_rad_s=0.1396263, min_pitch_rad=0.0,
    max_pitch_rad=1.570796, rated_wind_m_s=11.4, rated_thrust_n=805.1e3)
# NREL 2.8-127: GBRatio 97, GBoxEff 95.5 %, GenEff 93.948 %, no HSS brake in ServoDyn (HSSBrMode 0)
NREL2P8 = RatedData(
    rated_power_w=2.8e6, rated_gen_speed_rad_s=122.90967, min_gen_speed_rad_s=37.63564, gear_ratio=97.0,
    gearbox_efficiency=0.955, generator_efficiency=0.9394773, rotor_diameter_m=126.9136, hub_height_m=88.05,
    n_blades=3, blade_mass_kg=12937.0, hub_mass_kg=7482.26, rotor_inertia_kg_m2=1.98582e7,
    gen_inertia_kg_m2=4940.94, nacelle_mass_kg=113487.3, nacelle_yaw_inertia_kg_m2=693579.6,
    tower_top_diameter_m=2.3249, max_pitch_rate_rad_s=0.1745, min_pitch_rad=-0.17453, max_pitch_rad=1.57,
    rated_wind_m_s=9.535, rated_thrust_n=593.5e3)
# IEA 15-MW monopile: direct drive (GBRatio 1), rated rotor speed 7.56 rpm, GenEff 95.756 %
IEA15 = RatedData(
    rated_power_w=15.0e6, rated_gen_speed_rad_s=0.79168, min_gen_speed_rad_s=0.5236, gear_ratio=1.0,
    gearbox_efficiency=1.0, generator_efficiency=0.95756, rotor_diameter_m=241.94, hub_height_m=150.0, n_blades=3,
    blade_mass_kg=68507.6, hub_mass_kg=69131.0, rotor_inertia_kg_m2=3.508e8, gen_inertia_kg_m2=1836784.0,
    nacelle_mass_kg=644857.0, nacelle_yaw_inertia_kg_m2=32929058.0, tower_top_diameter_m=6.5,
    max_pitch_rate_rad_s=0.0349, min_pitch_rad=0.0, max_pitch_rad=1.57, rated_wind_m_s=10.588, rated_thrust_n=2.5125e6)

SECTIONS = ("devices", "thermal", "sensors", "electrical")


@pytest.fixture(scope="module")
def sized():
    return {name: size_devices(r) for name, r in (("nrel5", NREL5), ("nrel2p8", NREL2P8), ("iea15", IEA15))}


def values(sections) -> dict:
    return {k: plain(v) for k, v in sections.items() if v is not None}


def flat(d, prefix=""):
    """dotted key -> value of a plain nested mapping (lists as key.i)."""
    if isinstance(d, dict):
        out = {}
        for k, v in d.items():
            out.update(flat(v, f"{prefix}.{k}" if prefix else k))
        return out
    if isinstance(d, list) and d and isinstance(d[0], dict):
        out = {}
        for i, v in enumerate(d):
            out.update(flat(v, f"{prefix}.{i}"))
        return out
    return {prefix: d}


def leaf(sections, key: str):
    return dict(leaves(sections))[key].value


# --------------------------------------------------------------------------- (a) NREL 5-MW


def tolerance(key: str) -> tuple[str, float]:
    """The stated tolerance of a key: (kind, size)."""
    if key.endswith("_temp_k"):
        return "abs", 1.0                       # K
    if key.startswith("electrical."):
        return "rel", 0.01
    if "motor" in key.split(".")[-2] or key.endswith("pipe_inertia_kg_m2"):
        return "rel", 0.20                      # catalogue-law motor data (and the inertia that follows them)
    return "rel", 0.05                          # flows, torques, masses, heat, geometry


def test_nrel5mw_reproduces_the_hand_written_sections(sized):
    hand = yaml.safe_load((REPO / "turbines/nrel5mw/process.yaml").read_text())
    got = flat(values(sized["nrel5"]))
    want = flat({k: hand[k] for k in SECTIONS})
    assert set(got) == set(want), (sorted(set(got) - set(want)), sorted(set(want) - set(got)))
    bad = []
    for k, w in want.items():
        g = got[k]
        if isinstance(w, str) and re.fullmatch(r"[-+]?[0-9.]+e[-+]?[0-9]+", w):
            w = float(w)            # PyYAML reads 2.0e6 (no exponent sign) as a string; pydantic as the float
        if isinstance(w, (str, bool)) or isinstance(g, (str, bool)):
            if g != w:
                bad.append(f"{k}: {g!r} != {w!r}")
            continue
        if isinstance(w, list):
            assert g == pytest.approx(w, rel=1e-6), k
            continue
        kind, tol = tolerance(k)
        dev = abs(g - w) if kind == "abs" else abs(g - w) / abs(w) if w else abs(g)
        if dev > tol:
            bad.append(f"{k}: sized {g:.6g}, hand {w:.6g} ({kind} deviation {dev:.3g} > {tol})")
    assert not bad, "\n".join(bad)
    # the motor ratings and the pump flows: the same catalogue sizes, flows within 1.5 %
    for k in [k for k in want if "motor" in k and k.endswith("rated_power_w")]:
        assert got[k] == float(want[k]), k
    for k in [k for k in want if k.endswith("pump.rated_flow_m3_s")]:
        assert got[k] == pytest.approx(float(want[k]), rel=0.015), k


def test_nrel5mw_sized_sections_validate_with_a_consistent_chain(sized):
    v = values(sized["nrel5"])
    f = DevicesFile.model_validate({k: v[k] for k in ("devices", "thermal", "sensors")})
    assert rated_chain_mismatches(f, tol_k=1e-3) == []
    e = ElectricalSpec.model_validate(v["electrical"])
    assert e.pole_pairs == 3 and e.synchronous_speed_rad_s == pytest.approx(2 * math.pi * 50 / 3)


# --------------------------------------------------------------------------- (b) other turbines


def _derive_all(v: dict) -> None:
    """Every device and thermal derivation accepts the sized data (as the plant builds them)."""
    from wtsim.devices.brake import derive_hss_brake
    from wtsim.devices.gearbox import derive_oil_circuit
    from wtsim.devices.generator_cooling import derive_water_circuit, generator_rated_losses
    from wtsim.devices.pitch_servo_full import derive_pitch_servo
    from wtsim.devices.yaw import derive_yaw
    from wtsim.dynamics.thermal.brake_thermal import derive_brake_thermal
    from wtsim.dynamics.thermal.gearbox_thermal import derive_gearbox_thermal
    from wtsim.dynamics.thermal.generator_thermal import derive_generator_thermal
    d, t = v["devices"], v["thermal"]
    sup = P.SupplySpec.model_validate(d["supply"])
    if "gearbox" in d:
        oil = P.GearboxOilSpec.model_validate(d["gearbox_oil"])
        c = derive_oil_circuit(oil, sup)
        assert 0.9 * c.motor_high.omega_rat_rad_s < c.pump.omega_rat_rad_s < 2 * math.pi * 25   # on the motor curve
        derive_gearbox_thermal(P.GearboxThermalSpec.model_validate(t["gearbox"]),
                               P.GearboxLossSpec.model_validate(d["gearbox"]), oil.oil, oil.pump.rated_flow_m3_s)
    gc = P.GeneratorCoolingSpec.model_validate(d["generator_cooling"])
    derive_water_circuit(gc, sup)
    rl = generator_rated_losses(P.GeneratorLossSpec.model_validate(d["generator"]))
    derive_generator_thermal(P.GeneratorThermalSpec.model_validate(t["generator"]), rl, gc.water,
                             gc.pump.rated_flow_m3_s)
    derive_yaw(P.YawSpec.model_validate(d["yaw"]), sup)
    hb = P.HssBrakeSpec.model_validate(d["hss_brake"])
    derive_hss_brake(hb, sup)
    derive_pitch_servo(P.PitchServoFullSpec.model_validate(d["pitch_servo"]))
    derive_brake_thermal(P.BrakeThermalSpec.model_validate(t["brake"]), hb.design_torque_n_m, hb.hss_inertia_kg_m2)


@pytest.mark.parametrize("name, fst", [
    ("nrel2p8", "NREL_2p8_127/NREL-2p8-127.fst"),
    ("iea15", "IEA-15-240-RWT/IEA-15-240-RWT-Monopile/IEA-15-240-RWT-Monopile.fst")])
def test_literal_rated_data_are_the_decks(name, fst):
    """The literal rated data above are what the decks hold (ElastoDyn, ServoDyn, AeroDyn)."""
    from wtsim.model.deck import read_deck
    r = {"nrel2p8": NREL2P8, "iea15": IEA15}[name]
    d = read_deck(REPO / ".venv/lib/python3.11/site-packages/Examples/Test_Cases" / fst)
    ed = d.raw["ElastoDyn"]
    assert (d.gearbox_ratio, d.n_blades) == (r.gear_ratio, r.n_blades)
    for got, want in ((2 * d.tip_radius_m, r.rotor_diameter_m), (d.hub_height_m, r.hub_height_m),
                      (d.blade_mass_kg, r.blade_mass_kg), (d.hub_mass_kg, r.hub_mass_kg),
                      (d.gen_inertia_kg_m2, r.gen_inertia_kg_m2), (d.gearbox_efficiency, r.gearbox_efficiency),
                      (d.gen_efficiency, r.generator_efficiency), (float(ed["NacMass"]), r.nacelle_mass_kg),
                      (float(ed["NacYIner"]), r.nacelle_yaw_inertia_kg_m2),
                      (float(d.raw["AeroDyn"]["TwrDiam"][-1]), r.tower_top_diameter_m)):
        assert got == pytest.approx(want, rel=1e-4)
    assert d.rotor_inertia_kg_m2 == pytest.approx(r.rotor_inertia_kg_m2, rel=1e-3)


def test_nrel2p8_sections_validate_and_derive(sized):
    v = values(sized["nrel2p8"])
    f = DevicesFile.model_validate({k: v[k] for k in ("devices", "thermal", "sensors")})
    assert rated_chain_mismatches(f, tol_k=1e-3) == []
    e = ElectricalSpec.model_validate(v["electrical"])
    # 37.6 .. 122.9 rad/s: 4 pole pairs would centre the range better but put rated speed at slip -0.56,
    # beyond the 1/3 converter; 3 pole pairs keep rated at -0.17
    assert e.pole_pairs == 3
    _derive_all(v)
    # the deck's own gearbox efficiency; the generator keeps GenEff; no HSSBrTqF: 0.652 x rated torque
    assert v["devices"]["gearbox"]["rated_efficiency"] == 0.955
    assert v["devices"]["generator"]["rated_efficiency"] == pytest.approx(0.9394773, rel=1e-6)
    assert v["devices"]["hss_brake"]["design_torque_n_m"] == pytest.approx(
        28116.2 / 43093.55 * NREL2P8.rated_torque_n_m, rel=1e-4)


def test_iea15_direct_drive_sections_validate_and_derive(sized):
    s = sized["iea15"]
    assert s["electrical"] is None                     # no DFIG (the PMSG is a later issue)
    v = values(s)
    d, t = v["devices"], v["thermal"]
    assert "gearbox" not in d and "gearbox_oil" not in d and "gearbox" not in t
    # every section validates on its own, and all together as the device file of a direct drive
    for k, cls in (("supply", P.SupplySpec), ("generator", P.GeneratorLossSpec),
                   ("generator_cooling", P.GeneratorCoolingSpec), ("yaw", P.YawSpec), ("hss_brake", P.HssBrakeSpec),
                   ("pitch_servo", P.PitchServoFullSpec), ("auxiliary_logic", P.AuxiliaryLogicSpec)):
        cls.model_validate(d[k])
    for k, cls in (("nacelle", P.NacelleThermalSpec), ("generator", P.GeneratorThermalSpec),
                   ("brake", P.BrakeThermalSpec)):
        cls.model_validate(t[k])
    P.SensorsSection.model_validate(v["sensors"])
    assert not any(c["signal"].startswith("gbx_") for c in v["sensors"]["channels"])
    _derive_all(v)
    from wtsim.model.process import DevicesFile
    DevicesFile.model_validate({k: v[k] for k in ("devices", "thermal", "sensors")})
    # the water chain without the gearbox HEX: generator inlet = radiator outlet
    assert t["generator"]["rated_water_in_temp_k"] == d["generator_cooling"]["radiator"]["rated_out_temp_k"]
    assert t["generator"]["rated_water_out_temp_k"] == pytest.approx(
        d["generator_cooling"]["radiator"]["rated_in_temp_k"], abs=1e-3)
    assert d["generator"]["stator_voltage_v"] == 3300.0       # 15 MW at 690 V would be 13 kA
    assert d["hss_brake"]["hss_inertia_kg_m2"] == pytest.approx(3.508e8 + 1836784.0, rel=1e-5)


def test_laws_scale_with_the_stated_exponents(sized):
    a, b, c = sized["nrel2p8"], sized["nrel5"], sized["iea15"]
    # generator storages ~ P^0.9223 (geared): 2.8 vs 5 MW
    for k in ("thermal.generator.stator_fe.mass_kg", "thermal.generator.housing.mass_kg"):
        assert leaf(a, k) / leaf(b, k) == pytest.approx((2.8 / 5.0) ** 0.9223, rel=1e-5), k
    # gearbox storages ~ rated LSS torque^0.759
    assert leaf(a, "thermal.gearbox.housing.mass_kg") / leaf(b, "thermal.gearbox.housing.mass_kg") == pytest.approx(
        (NREL2P8.rated_lss_torque_n_m / NREL5.rated_lss_torque_n_m) ** 0.759, rel=1e-5)
    # gearbox oil flow ~ rated gearbox loss (exponent 1)
    loss = {x: (1 - leaf(s, "devices.gearbox.rated_efficiency")) * r.rated_gen_mech_power_w
            for x, s, r in (("a", a, NREL2P8), ("b", b, NREL5))}
    assert leaf(a, "devices.gearbox_oil.pump.rated_flow_m3_s") / leaf(b, "devices.gearbox_oil.pump.rated_flow_m3_s") \
        == pytest.approx(loss["a"] / loss["b"], rel=1e-5)
    # yaw brake ~ thrust x radius; pitch inertia ~ blade mass x R^2; brake rings ~ stop energy;
    # nacelle capacity ~ nacelle mass
    for s1, s2, r1, r2 in ((a, b, NREL2P8, NREL5), (b, c, NREL5, IEA15)):
        assert leaf(s2, "devices.yaw.brake.design_torque_n_m") / leaf(s1, "devices.yaw.brake.design_torque_n_m") \
            == pytest.approx(r2.rated_thrust_n * r2.rotor_diameter_m / (r1.rated_thrust_n * r1.rotor_diameter_m),
                             rel=1e-5)
        assert leaf(s2, "devices.pitch_servo.blade_pitch_inertia_kg_m2") / leaf(
            s1, "devices.pitch_servo.blade_pitch_inertia_kg_m2") == pytest.approx(
            r2.blade_mass_kg * r2.rotor_diameter_m ** 2 / (r1.blade_mass_kg * r1.rotor_diameter_m ** 2), rel=1e-5)
        assert leaf(s2, "thermal.brake.outer_ring.mass_kg") / leaf(s1, "thermal.brake.outer_ring.mass_kg") \
            == pytest.approx(r2.stop_energy_j / r1.stop_energy_j, rel=1e-5)
        assert leaf(s2, "thermal.nacelle.capacity_j_k") / leaf(s1, "thermal.nacelle.capacity_j_k") \
            == pytest.approx(r2.nacelle_mass_kg / r1.nacelle_mass_kg, rel=1e-5)


def test_size_driven_quantities_grow_with_power(sized):
    order = [sized["nrel2p8"], sized["nrel5"], sized["iea15"]]          # 2.8, 5, 15 MW
    for k in ("devices.generator.rated_mech_power_w", "thermal.generator.stator_fe.mass_kg",
              "devices.yaw.brake.design_torque_n_m", "devices.yaw.drives.motor.rated_power_w",
              "devices.pitch_servo.rated_bending_moment_n_m", "devices.pitch_servo.blade_pitch_inertia_kg_m2",
              "devices.hss_brake.pump_motor.rated_power_w", "devices.generator_cooling.motor.rated_power_w",
              "thermal.nacelle.capacity_j_k"):
        x = [leaf(s, k) for s in order]
        assert x[0] <= x[1] <= x[2] and x[0] < x[2], (k, x)
    # (the brake rings follow the stop energy, not the rating: the 2.8-MW deck's GenIner is 9 x the 5-MW's)
    # geared only: the gearbox side and the DFIG transformer
    for k in ("thermal.gearbox.housing.mass_kg", "electrical.transformer_rating_va"):
        assert leaf(order[0], k) < leaf(order[1], k), k
    # the yaw rate falls with the rotor size (blade tips at 0.55 m/s, within 0.3 .. 0.5 deg/s)
    rates = [math.degrees(leaf(s, "devices.yaw.drives.motor.rated_speed_rad_s")
                          / leaf(s, "devices.yaw.drives.gear_ratio")) for s in order]
    assert rates[0] == pytest.approx(math.degrees(0.55 / (126.9136 / 2)), rel=1e-3)
    assert rates[1] == pytest.approx(0.5, rel=1e-3)
    assert rates[2] == pytest.approx(0.3, rel=1e-3)


def _rated_loss_w(s) -> float:
    """Gearbox + generator loss at rated, from the sized sections."""
    g = (1 - leaf(s, "devices.generator.rated_efficiency")) * leaf(s, "devices.generator.rated_mech_power_w")
    if "gearbox" not in s["devices"]:
        return g
    return g + (1 - leaf(s, "devices.gearbox.rated_efficiency")) * leaf(s, "devices.gearbox.rated_torque_n_m") \
        * leaf(s, "devices.gearbox.rated_speed_rad_s")


def test_loss_driven_quantities_follow_the_rated_loss(sized):
    """The heat to remove follows the losses, not the rating: the NREL 2.8-MW deck's
    efficiencies (95.5 % x 93.9 %) lose more at 2.8 MW than the NREL 5-MW at 5 MW."""
    order = sorted(sized.values(), key=_rated_loss_w)
    heat = [leaf(s, "thermal.nacelle.rated_heat_w") for s in order]
    assert heat == sorted(heat)
    for s in order:
        share = leaf(s, "thermal.nacelle.rated_heat_w") / _rated_loss_w(s)
        assert 0.25 < share < 0.6, share            # the rest goes out by the radiator (or is windage)
        # water flow ~ the heat it carries at the 9.5 K circuit rise (exponent 1)
        rad = s["devices"]["generator_cooling"]["radiator"]
        q = leaf(s, "devices.generator_cooling.pump.rated_flow_m3_s") * 1040 * 3700 * (
            rad["rated_in_temp_k"].v - rad["rated_out_temp_k"].v)
        assert q == pytest.approx(1040 * 3700 * 9.5 * leaf(s, "devices.generator_cooling.pump.rated_flow_m3_s"),
                                  rel=1e-4)
        # the pump motors: the first standard rating above 1.2 x their pump's shaft power
        from wtsim.model.sizing.motors import STANDARD_KW
        for dev, mot in (("generator_cooling", "motor"), ("yaw", "pump_motor"), ("hss_brake", "pump_motor"),
                         ("gearbox_oil", "motor_high")):
            if dev not in s["devices"]:
                continue
            pump = s["devices"][dev]["pump"]
            need = 1.2 * pump["rated_pressure_pa"].v * pump["rated_flow_m3_s"].v / pump["drive_efficiency"].v / 1e3
            kw = s["devices"][dev][mot]["rated_power_w"].v / 1e3
            assert kw >= need and max(x for x in STANDARD_KW if x < kw) < need, (dev, kw, need)


@pytest.mark.parametrize("name", ["nrel5", "nrel2p8", "iea15"])
def test_rendered_yaml_reads_back_to_the_same_values(sized, name):
    text = render_yaml(sized[name], header=f"{name}: sized from rated data\nsecond line")
    assert text.startswith(f"# {name}: sized from rated data\n# second line\n")
    back = yaml.safe_load(text)
    assert back == values(sized[name])
    for k, v in flat(back).items():      # plain types only, floats stay floats
        assert type(v) in (int, float, str, bool, list), (k, type(v))


# --------------------------------------------------------------------------- (c) notes


_LEAF_LINE = re.compile(r"^\s*(- )?[A-Za-z_][A-Za-z0-9_]*: (?P<value>[^#]*?)\s*(# (?P<note>.*))?$")


@pytest.mark.parametrize("name", ["nrel5", "iea15"])
def test_every_leaf_line_carries_its_note(sized, name):
    text = render_yaml(sized[name])
    n_leaf = 0
    for line in text.splitlines():
        m = _LEAF_LINE.match(line)
        assert m is not None or not line.strip() or line.rstrip().endswith(":") or re.match(
            r"^\s*[A-Za-z_]\w*:\s+# ", line), line
        if m and m["value"]:
            n_leaf += 1
            assert m["note"] and m["note"].strip(), f"leaf without a note: {line!r}"
    assert n_leaf == sum(1 for _ in leaves(sized[name]))


def test_sized_value_and_number_format():
    with pytest.raises(ValueError):
        Sized(1.0, " ")
    s = Sized(np.float64(4.1666666667e-3), "x")
    assert type(s.value) is float and s.value == 0.00416667
    assert Sized(np.int64(3), "x").value == 3 and type(Sized(np.int64(3), "x").value) is int
    for v in (5e6, 1.6e7, 1e-5, 0.0, 298.15, 123456.0, -0.0872665, 2.5e-10):
        t = format_number(v)
        assert yaml.safe_load(f"a: {t}")["a"] == v and isinstance(yaml.safe_load(f"a: {t}")["a"], float), t
    assert format_number(5e6) == "5.0e+06"
    # computed values at 6 digits, values taken over from the deck unchanged
    assert given(122.9096, "x").value == 122.9096 and Sized(122.9096, "x").value == 122.91
    assert format_scalar(given(0.9394772808556249, "x").value, 10) == "0.9394772809"


def test_deck_values_pass_through_unchanged(sized):
    s = sized["nrel5"]
    assert leaf(s, "devices.generator.rated_speed_rad_s") == 122.9096
    assert leaf(s, "devices.yaw.nacelle_inertia_kg_m2") == 2.60789e6
    assert leaf(s, "devices.hss_brake.design_torque_n_m") == 28116.2
    assert leaf(s, "devices.pitch_servo.max_rate_rad_s") == 0.1396263


def test_rated_data_checks_its_fields():
    with pytest.raises(ValueError, match="min_gen_speed"):
        dataclasses.replace(NREL5, min_gen_speed_rad_s=130.0)
    with pytest.raises(ValueError, match="gear_ratio"):
        dataclasses.replace(NREL5, gear_ratio=0.5)
    with pytest.raises(ValueError, match="rated_thrust_n"):
        dataclasses.replace(NREL5, rated_thrust_n=float("nan"))
    assert NREL5.rated_torque_n_m == pytest.approx(43093.55, rel=1e-5)          # VS_RtTq
    assert NREL5.hss_inertia_kg_m2 == pytest.approx(4653.47, rel=1e-5)         # the hand file's
    assert IEA15.direct_drive and not NREL5.direct_drive


# --------------------------------------------------------------------------- (d) the plant


def _warm_start(blocks, th):
    """The device blocks started at their rated state: thermal networks at their rated
    temperatures, pumps running, thermostat open (the plant itself starts cold at ambient)."""
    from wtsim.devices.gearbox import GearboxLubrication
    from wtsim.devices.generator_cooling import GeneratorCooling
    from wtsim.dynamics.thermal.brake_thermal import BrakeThermal
    from wtsim.dynamics.thermal.gearbox_thermal import GearboxThermal
    from wtsim.dynamics.thermal.generator_thermal import GeneratorThermal
    from wtsim.dynamics.thermal.networks import NacelleThermal

    def at_rated(self):
        c = self.constants
        x = c.network.initial_state(c.rated_temps_k, self.params.step_s * self.rate, c.rated_coefs)
        return np.concatenate([x, c.network.heat_outputs(c.rated_temps_k, c.rated_inputs, c.rated_coefs)])

    out = []
    for b in blocks:
        if isinstance(b, (GearboxThermal, GeneratorThermal)):
            cls = type(f"Rated{type(b).__name__}", (type(b),), {"initial_state": at_rated})
            b = cls(b.name, b.params, rate=b.rate, connect=b.connect)
        elif isinstance(b, GearboxLubrication):
            b = type(b)(b.name, b.params.model_copy(update={
                "initial_running": True, "initial_temp_k": th.gearbox.rated_oil_in_temp_k}), rate=b.rate,
                connect=b.connect)
        elif isinstance(b, GeneratorCooling):
            b = type(b)(b.name, b.params.model_copy(update={
                "initial_running": True, "initial_temp_k": b.params.spec.radiator.rated_out_temp_k}),
                rate=b.rate, connect=b.connect)
        elif isinstance(b, (NacelleThermal, BrakeThermal)):
            b = type(b)(b.name, b.params.model_copy(update={"initial_temp_k": th.gearbox.rated_surrounding_temp_k}),
                        rate=b.rate, connect=b.connect)
        out.append(b)
    return out


@pytest.mark.slow
def test_nrel5mw_plant_runs_on_the_sized_devices(nrel5mw, sized, tmp_path, monkeypatch):
    """60 s at 11.4 m/s with the sized sections in place of the hand-written ones (ambient
    25 degC, the chain's rated ambient; blocks started at their rated state): no trip,
    production throughout, the pumps deliver, the temperatures stay at their rated values."""
    import wtsim.session as session
    from conftest import make_run

    v = values(sized["nrel5"])
    proc = nrel5mw.process.model_copy(update={
        "devices": P.DevicesSection.model_validate(v["devices"]),
        "thermal": P.ThermalSection.model_validate(v["thermal"]),
        "sensors": P.SensorsSection.model_validate(v["sensors"]),
        "electrical": ElectricalSpec.model_validate(v["electrical"])})
    turbine = dataclasses.replace(nrel5mw, process=proc)
    th = proc.thermal
    build = session.build_plant

    def build_warm(tb, run, run_dir=None):
        plant = build(tb, run, run_dir)
        return dataclasses.replace(plant, blocks=_warm_start(plant.blocks, th))

    monkeypatch.setattr(session, "build_plant", build_warm)
    res = session.simulate(make_run(controller="builtin", wind="11.4", tmax=60.0, devices=True, ambient=25.0,
                                    dt_out=0.5, stats_from=30.0), tmp_path, turbine=turbine)
    assert res.error is None, res.error
    ch = res.summary["channels"]
    assert ch["SupTrip"]["max"] == 0 and ch["SupState"]["min"] == ch["SupState"]["max"] == 2
    assert 4.8e3 < ch["GenPwr"]["mean"] < 5.4e3                                       # kW
    d = v["devices"]
    assert ch["GbxOilQ"]["mean"] == pytest.approx(d["gearbox_oil"]["pump"]["rated_flow_m3_s"] * 6e4, rel=0.05)
    assert ch["GenWatQ"]["mean"] == pytest.approx(d["generator_cooling"]["pump"]["rated_flow_m3_s"] * 6e4, rel=0.05)
    c0 = 273.15
    for name, rated, tol in (("GbxOilT", th.gearbox.rated_oil_temp_k, 1.5), ("GbxMeshT", th.gearbox.rated_mesh_temp_k, 1.5),
                             ("GenStatT1", th.generator.rated_stator_cu_temp_k, 3.0),
                             ("GenWatT", th.generator.rated_water_out_temp_k, 1.0),
                             ("NacT", th.gearbox.rated_surrounding_temp_k, 0.5)):
        x = res.channel(name)
        assert abs(x[-1] - (rated - c0)) < tol, (name, x[-1], rated - c0)
        assert abs(x[-1] - x[len(x) // 2]) < 0.5 * tol, (name, "drifts", x[len(x) // 2], x[-1])

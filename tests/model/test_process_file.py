"""Process-file validation: every bad input stops with file, key and expectation."""
from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from wtsim.errors import ConfigError
from wtsim.model.process import load_process_file
from wtsim.model.turbine import find_process_file, load_turbine

SHIPPED = find_process_file("nrel5mw")


def _write(tmp_path: Path, mutate) -> Path:
    raw = yaml.safe_load(SHIPPED.read_text())
    mutate(raw)
    p = tmp_path / "process.yaml"
    # keep the deck references resolvable from the copy
    p.write_text(yaml.safe_dump(raw))
    return p


def test_shipped_file_is_valid():
    pf = load_process_file(SHIPPED)
    assert pf.operation.rated_power_w == 5.0e6
    assert pf.pitch_actuator.natural_frequency_rad_s == 300.0


def test_unknown_key(tmp_path):
    p = _write(tmp_path, lambda r: r["pitch_actuator"].update(natrual_frequency_rad_s=3.0))
    with pytest.raises(ConfigError) as e:
        load_process_file(p)
    msg = str(e.value)
    assert str(p) in msg and "pitch_actuator.natrual_frequency_rad_s" in msg
    assert "unknown key" in msg and "natural_frequency_rad_s" in msg


def test_unknown_top_level_key(tmp_path):
    p = _write(tmp_path, lambda r: r.update(colour="red"))
    with pytest.raises(ConfigError, match=r"colour: unknown key"):
        load_process_file(p)


def test_out_of_range_names_bound(tmp_path):
    p = _write(tmp_path, lambda r: r["generator"].update(torque_time_constant_s=-1))
    with pytest.raises(ConfigError) as e:
        load_process_file(p)
    msg = str(e.value)
    assert "generator.torque_time_constant_s" in msg and "> 0" in msg and "-1" in msg


def test_wrong_type(tmp_path):
    p = _write(tmp_path, lambda r: r["operation"].update(rated_power_w="lots"))
    with pytest.raises(ConfigError, match=r"operation\.rated_power_w.*'lots'"):
        load_process_file(p)


def test_missing_key(tmp_path):
    p = _write(tmp_path, lambda r: r.pop("generator"))
    with pytest.raises(ConfigError, match=r"generator: required key is missing"):
        load_process_file(p)


def test_missing_deck_file(tmp_path):
    p = _write(tmp_path, lambda r: r.update(deck="no/such/deck.fst"))
    with pytest.raises(ConfigError, match=r"deck: file not found"):
        load_turbine(p)


def test_unknown_turbine_name():
    with pytest.raises(ConfigError, match=r"--turbine.*nrel5mw"):
        find_process_file("no_such_turbine")


def test_deck_values(nrel5mw):
    d = nrel5mw.deck
    # ElastoDyn's summary of this deck: rotor inertia 3.8677e7 kg m^2 (also ROSCO's
    # WE_Jtot 43702538 = J_rotor + 97^2 GenIner); nrel5mw.md: GBRatio 97, GenEff 94.4 %
    assert d.rotor_inertia_kg_m2 == pytest.approx(43702538.057 - 97**2 * 534.116, rel=1e-4)
    assert d.gearbox_ratio == 97 and d.gen_efficiency == pytest.approx(0.944)
    assert d.hub_height_m == pytest.approx(90.0, abs=0.01)
    assert d.shaft_stiffness_n_m_rad == pytest.approx(8.67637e8)


def test_with_process_replaces_one_section_and_validates_it(nrel5mw):
    """Programmatic overrides of a process-file section go through the same schema: the
    value is taken, an unknown key or an out-of-range value names the section and key."""
    from wtsim.model.turbine import with_process

    tb = with_process(nrel5mw, "aero", layout="aerodyn_nodes")
    assert tb.process.aero.layout == "aerodyn_nodes" and nrel5mw.process.aero.layout == "structural"
    assert tb.process.aero.n_elements == nrel5mw.process.aero.n_elements and tb.deck is nrel5mw.deck
    with pytest.raises(ConfigError, match=r"aero\.layout"):
        with_process(nrel5mw, "aero", layout="everywhere")
    with pytest.raises(ConfigError, match=r"aero\.n_elments"):
        with_process(nrel5mw, "aero", n_elments=12)
    with pytest.raises(ConfigError, match=r"aero\.n_elements"):
        with_process(nrel5mw, "aero", n_elements=2)
    with pytest.raises(ConfigError, match="no such section"):
        with_process(nrel5mw, "aerodynamics", layout="structural")

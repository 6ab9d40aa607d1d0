"""The ``electrical:`` process-file section and the derivation of the 5 MW-class DFIG
parameters (dfig_params.py)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from pydantic import ValidationError

from wtsim.dynamics.electric.dfig import DFIGenerator
from wtsim.dynamics.electric.dfig_machine import P_IRMAX, machine_currents
from wtsim.dynamics.electric.dfig_params import ElectricalSpec, derive_dfig_params

REPO = Path(__file__).resolve().parents[2]
RPM = np.pi / 30
#: the NREL 5-MW's rated data (the fields without defaults)
RATED = dict(rated_power_w=5.0e6, transformer_rating_va=5.5e6)


def test_nrel5mw_electrical_section_is_the_documented_default():
    raw = yaml.safe_load((REPO / "turbines" / "nrel5mw" / "process.yaml").read_text())
    spec = ElectricalSpec.model_validate(raw["electrical"])
    assert spec == ElectricalSpec(**RATED)
    assert set(raw["electrical"]) == set(ElectricalSpec.model_fields)   # every key written out


def test_schema_is_strict_with_units_and_bounds():
    with pytest.raises(ValidationError, match="extra"):
        ElectricalSpec(pole_pair=3, **RATED)
    with pytest.raises(ValidationError):
        ElectricalSpec(pole_pairs=0, **RATED)
    with pytest.raises(ValidationError):
        ElectricalSpec(transformer_leakage_pu=(0.03, -0.01, 0.03), **RATED)
    with pytest.raises(ValidationError, match="chopper"):
        ElectricalSpec(chopper_on_pu=1.02, **RATED)
    spec = ElectricalSpec(**RATED)
    with pytest.raises(ValidationError):
        spec.pole_pairs = 2                                          # frozen
    for name, f in ElectricalSpec.model_fields.items():
        assert f.description and "[" in f.description and f.description.endswith("]"), name
        if f.annotation in (float, int):
            assert any(hasattr(m, k) for m in f.metadata for k in ("gt", "ge", "lt", "le")), name


def test_speed_range_and_pole_pairs():
    spec = ElectricalSpec(**RATED)
    assert spec.synchronous_speed_rad_s / RPM == pytest.approx(1000.0)
    slip = lambda rpm: 1 - rpm / 1000.0                                  # noqa: E731
    assert slip(670.0) == pytest.approx(0.33) and slip(1173.7) == pytest.approx(-0.1737)
    assert max(abs(slip(670.0)), abs(slip(1173.7))) < 0.35


def test_derivation_from_per_unit_data():
    # the per-unit defaults reproduce Abad et al.'s 2 MW example machine in SI
    two = derive_dfig_params(ElectricalSpec(rated_power_w=2e6, transformer_rating_va=2.2e6), max_torque_n_m=1.4e4,
                             initial_gen_speed_rad_s=100.0)
    assert two.stator_resistance_ohm == pytest.approx(2.6e-3, rel=2e-3)
    assert two.rotor_resistance_ohm == pytest.approx(2.9e-3, rel=2e-3)
    assert two.stator_leakage_inductance_h == pytest.approx(87e-6, rel=2e-3)
    assert two.magnetizing_inductance_h == pytest.approx(2.5e-3, rel=2e-3)
    # the 5 MW set
    spec = ElectricalSpec(**RATED)
    pr = derive_dfig_params(spec, max_torque_n_m=47402.91, initial_gen_speed_rad_s=120.0)
    zb = 690.0 ** 2 / 5e6
    assert pr.stator_resistance_ohm == pytest.approx(0.01092 * zb)
    assert pr.magnetizing_inductance_h == pytest.approx(3.299 * zb / (2 * np.pi * 50))
    sc = 5e6 / 3
    assert pr.gsc_current_limit_a == pytest.approx(1.1 * sc / 690, rel=1e-3)
    assert 0.5 * pr.dc_link_capacitance_f * 1150 ** 2 / sc == pytest.approx(0.01, rel=1e-3)
    assert pr.dc_link_capacitance_f == pytest.approx(0.0252, rel=0.01)
    a2 = (33000 / 690) ** 2
    assert pr.cable_capacitance_f == pytest.approx(0.25e-6 * a2)
    assert pr.cable_inductance_h == pytest.approx(0.35e-3 / a2)
    assert pr.transformer_leakage_inductance_h[0] == pytest.approx(0.03 * 690 ** 2 / 5.5e6 / (2 * np.pi * 50))
    assert pr.substep_hz == 5000.0
    assert derive_dfig_params(spec.model_copy(update={"reduced": True}), max_torque_n_m=1.0,
                              initial_gen_speed_rad_s=120.0).substep_hz == 1000.0


@pytest.mark.parametrize("rpm,torque", [(670.0, 2.332287 * (670 * RPM) ** 2), (1173.7, 43093.55),
                                        (1300.0, 47402.91)])
def test_nrel5mw_operating_range_fits_the_converter(rpm, torque):
    """Region-2 start, rated and 10 % overspeed at maximum torque: steady states inside
    the converter's current and voltage limits, rotor current about 1 pu at rated."""
    pr = derive_dfig_params(ElectricalSpec(**RATED), max_torque_n_m=47402.91, initial_torque_n_m=torque,
                            initial_gen_speed_rad_s=rpm * RPM)
    b = DFIGenerator("g", pr)
    x = b.initial_state()                              # raises outside the limits
    p = b.pack_params()
    isd, isq, ird, irq = machine_currents(p, x)
    if rpm == 1173.7:
        assert np.hypot(ird, irq) / (5e6 / 690) == pytest.approx(0.97, abs=0.05)
        assert np.hypot(isd, isq) / (5e6 / 690) == pytest.approx(0.9, abs=0.05)
    assert np.hypot(ird, irq) < p[P_IRMAX]

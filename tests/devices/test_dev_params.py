"""Process-file schemas of the devices, thermal and sensor sections: the NREL 5-MW
file validates, the rated cooling chain is checked, every numeric field carries
its unit and bounds, unknown keys and inconsistent nameplates are rejected."""
from __future__ import annotations

import copy
import inspect
import types
import typing

import pytest
from pydantic import BaseModel, ValidationError

from test_dev_helpers import NREL, RAW
from wtsim.devices import params as P
from wtsim.model.process import DevicesFile, rated_chain_mismatches


def _models():
    return [c for _, c in inspect.getmembers(P, inspect.isclass)
            if issubclass(c, BaseModel) and c.__module__ == P.__name__]


def _numeric(ann) -> bool:
    if ann in (float, int):
        return True
    if typing.get_origin(ann) in (typing.Union, types.UnionType):
        return any(a in (float, int) for a in typing.get_args(ann))
    return False


def test_every_numeric_field_has_a_unit_and_bounds():
    missing = []
    for cls in _models():
        assert cls.model_config.get("frozen") and cls.model_config.get("extra") == "forbid", cls
        for name, info in cls.model_fields.items():
            if not _numeric(info.annotation):
                continue
            d = info.description or ""
            bounded = any(hasattr(m, k) for m in info.metadata for k in ("gt", "ge", "lt", "le"))
            if "[" not in d or "]" not in d or not bounded:
                missing.append(f"{cls.__name__}.{name}")
    assert not missing, missing


def test_nrel_file_validates_with_the_rated_values():
    d, t = NREL.devices, NREL.thermal
    assert d.gearbox.rated_torque_n_m == pytest.approx(43093.55 * 97)
    assert d.hss_brake.design_torque_n_m == 28116.2 and d.hss_brake.apply_time_s == 0.6
    assert d.yaw.nacelle_inertia_kg_m2 == 2.60789e6
    assert d.pitch_servo.natural_frequency_rad_s == 300.0 and d.pitch_servo.damping_ratio == 0.5
    assert d.gearbox.rated_efficiency * d.generator.rated_efficiency == pytest.approx(0.944, abs=1e-4)
    assert rated_chain_mismatches(NREL) == []
    assert len(NREL.sensors.channels) > 20


def test_inconsistent_rated_chain_is_rejected():
    raw = copy.deepcopy(RAW)
    raw["thermal"]["generator"]["rated_water_in_temp_k"] += 1.0
    with pytest.raises(ValidationError, match="rated cooling chain inconsistent.*rated_water_in_temp_k"):
        DevicesFile.model_validate(raw)


def test_unknown_keys_bad_nameplates_and_frozen_models():
    raw = copy.deepcopy(RAW)
    raw["devices"]["yaw"]["brakes"] = 1
    with pytest.raises(ValidationError, match="Extra inputs"):
        DevicesFile.model_validate(raw)
    m = dict(RAW["devices"]["yaw"]["pump_motor"])
    m["rated_current_a"] = 1.0                              # efficiency > 1 - s
    with pytest.raises(ValidationError, match="efficiency"):
        P.MotorSpec.model_validate(m)
    m = dict(RAW["devices"]["yaw"]["pump_motor"], rated_speed_rad_s=160.0)   # above synchronous
    with pytest.raises(ValidationError, match="rated slip"):
        P.MotorSpec.model_validate(m)
    with pytest.raises(ValidationError):
        NREL.devices.gearbox.rated_efficiency = 0.9
    g = dict(RAW["devices"]["gearbox"], torque_loss_fraction=0.05)
    with pytest.raises(ValidationError, match="C_Omega"):
        P.GearboxLossSpec.model_validate(g)
    a = dict(RAW["devices"]["auxiliary_logic"], yaw_pressure_on_pa=1.7e7)
    with pytest.raises(ValidationError, match="hysteresis"):
        P.AuxiliaryLogicSpec.model_validate(a)

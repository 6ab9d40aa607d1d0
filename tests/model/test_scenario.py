"""Scenario files: validation messages and the effect of each injectable fault."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import make_run
from wtsim.errors import ConfigError
from wtsim.model.run import load_run
from wtsim.model.scenario import Fault
from wtsim.session import simulate

BASE = "turbine: nrel5mw\ncontroller: builtin\nduration_s: 20\nwind: {spec: '12'}\n"


def _file(tmp_path, text):
    p = tmp_path / "case.yaml"
    p.write_text(text)
    return p


def test_unknown_fault_name_rejected(tmp_path):
    p = _file(tmp_path, BASE + "faults:\n  - {kind: pitch_jammed, at_s: 5, blade: 1}\n")
    with pytest.raises(ConfigError) as e:
        load_run(p)
    m = str(e.value)
    assert str(p) in m and "faults.0" in m and "pitch_jammed" in m and "pitch_stuck" in m


def test_fault_time_beyond_duration_rejected(tmp_path):
    p = _file(tmp_path, BASE + "faults:\n  - {kind: pitch_stuck, at_s: 25, blade: 1}\n")
    with pytest.raises(ConfigError, match=r"faults\.0\.at_s = 25.0 s lies beyond the duration 20.0 s"):
        load_run(p)


def test_unknown_key_and_bad_signal(tmp_path):
    with pytest.raises(ConfigError, match=r"durration_s: unknown key"):
        load_run(_file(tmp_path, BASE + "durration_s: 3\n"))
    with pytest.raises(ConfigError, match=r"needs signal"):
        load_run(_file(tmp_path, BASE + "faults:\n  - {kind: sensor_offset, at_s: 1, signal: rpm, value: 1}\n"))


def _run(nrel5mw, tmp_path, faults, wind="14", tmax=20.0):
    return simulate(make_run(controller="builtin", wind=wind, tmax=tmax, faults=tuple(Fault(**f) for f in faults)), tmp_path, turbine=nrel5mw)


def test_pitch_stuck_and_runaway(nrel5mw, tmp_path):
    r = _run(nrel5mw, tmp_path / "a", [{"kind": "pitch_stuck", "at_s": 5.0, "blade": 2},
                                       {"kind": "pitch_runaway", "at_s": 10.0, "blade": 3, "value": 0.05}],
             wind="step:14,18@6")
    t = r.channel("Time")
    b2, b3, b1 = r.channel("BldPitch2"), r.channel("BldPitch3"), r.channel("BldPitch1")
    after = t >= 5.02
    assert np.ptp(b2[after]) == 0.0 and np.ptp(b1[after]) > 1.0
    late = t > 11.0
    slope = np.polyfit(t[late], b3[late], 1)[0]
    assert slope == pytest.approx(np.degrees(0.05), rel=1e-6)


def test_sensor_faults_change_only_the_measurement(nrel5mw, tmp_path):
    ref = _run(nrel5mw, tmp_path / "ref", [])
    off = _run(nrel5mw, tmp_path / "off", [{"kind": "sensor_offset", "at_s": 10.0,
                                            "signal": "meas_gen_speed_rad_s", "value": 3.0}])
    t = ref.channel("Time")
    assert np.array_equal(ref.data[t < 10.0], off.data[t < 10.0])
    # the baseline sees 3 rad/s more generator speed: it pitches and slows the rotor
    assert off.channel("RotSpeed")[-1] < ref.channel("RotSpeed")[-1] - 0.1
    n1 = _run(nrel5mw, tmp_path / "n1", [{"kind": "sensor_noise", "at_s": 0.0,
                                          "signal": "meas_gen_speed_rad_s", "value": 1.0}])
    n2 = _run(nrel5mw, tmp_path / "n2", [{"kind": "sensor_noise", "at_s": 0.0,
                                          "signal": "meas_gen_speed_rad_s", "value": 1.0}])
    assert np.array_equal(n1.data, n2.data) and not np.array_equal(n1.data, ref.data)


def test_grid_loss_removes_generator_torque(nrel5mw, tmp_path):
    r = _run(nrel5mw, tmp_path, [{"kind": "grid_loss", "at_s": 5.0}], wind="12", tmax=10.0)
    t = r.channel("Time")
    assert r.channel("GenTq")[t > 5.5].max() < 0.01 * r.channel("GenTq")[t < 5].mean()
    spd = r.channel("RotSpeed")
    assert spd[(t > 5.0) & (t < 6.0)].max() > spd[t < 5].mean() + 0.1   # rotor speeds up ...
    assert r.channel("SupTrip")[-1] == 6.0 and spd[-1] < spd[t < 5].mean()   # ... until the grid trip stops it


def test_noise_generator_statistics():
    from wtsim.devices.sensors import gaussian
    z = np.array([gaussian(7, k, 3) for k in range(20000)])
    assert abs(z.mean()) < 0.03 and z.std() == pytest.approx(1.0, abs=0.03)
    assert abs(np.corrcoef(z[:-1], z[1:])[0, 1]) < 0.03


def test_device_fault_needs_device(nrel5mw, tmp_path):
    with pytest.raises(ConfigError, match=r"faults\.0\.kind: pump_failure acts on the peripheral device models"):
        _run(nrel5mw, tmp_path, [{"kind": "pump_failure", "at_s": 1.0, "device": "gearbox_oil_pump"}])


def test_shipped_scenarios_are_valid():
    from conftest import REPO
    files = sorted((REPO / "scenarios").glob("*.yaml"))
    assert len(files) >= 6
    kinds = {f.kind for p in files for f in load_run(p).faults}
    assert {"grid_loss", "pump_failure", "pitch_stuck"} <= kinds

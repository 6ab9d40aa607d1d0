"""Device protection trips (over-temperature, low oil pressure) and the supervisor's
reaction with the peripheral devices in the plant."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import make_run
from wtsim.control.protection import DeviceProtection, ProtectionParams, protection_update
from wtsim.session import simulate


def _trip(u, n=2000, dt=0.01):
    b = DeviceProtection("p", ProtectionParams())
    x, p = b.initial_state(), b.pack_params()
    for k in range(n):
        protection_update(k * dt, dt, x, np.asarray(u, float), p)
    return x[0], x[1]


def test_trip_levels():
    ok = [330.0, 350.0, 350.0, 350.0, 5e5, 1.2, 1.0]
    assert _trip(ok)[0] == 0.0
    assert _trip([360.0, 350.0, 350.0, 350.0, 5e5, 1.2, 1.0])[0] == 3.0
    assert _trip([330.0, 350.0, 430.0, 350.0, 5e5, 1.2, 1.0])[0] == 4.0
    # low pressure: only while the pump runs at high speed and the rotor turns, after 10 s
    assert _trip([330.0, 350.0, 350.0, 350.0, 0.2e5, 1.2, 1.0], n=900)[0] == 0.0
    assert _trip([330.0, 350.0, 350.0, 350.0, 0.2e5, 1.2, 1.0], n=1100)[0] == 5.0
    assert _trip([330.0, 350.0, 350.0, 350.0, 0.2e5, 1.2, 0.0], n=3000)[0] == 0.0
    assert _trip([330.0, 350.0, 350.0, 350.0, 0.2e5, 0.0, 1.0], n=3000)[0] == 0.0


@pytest.mark.slow
def test_hot_ambient_over_temperature_trip_stops_the_turbine(nrel5mw, tmp_path):
    """Protection acting in closed loop: a low gearbox-oil trip level (40 degC) is
    crossed as the oil warms up from a 25 degC start; the supervisor makes a normal stop."""
    import yaml
    from wtsim.model.turbine import find_process_file, load_turbine
    raw = yaml.safe_load(find_process_file("nrel5mw").read_text())
    raw["supervisor"]["max_gbx_oil_temp_c"] = 40.0
    pf = tmp_path / "process.yaml"
    pf.write_text(yaml.safe_dump(raw))
    r = simulate(make_run(controller="builtin", wind="11.4", tmax=1800.0, devices=True, ambient=25.0, dt_out=1.0), tmp_path / "run", turbine=load_turbine(pf))
    st, trip, oil = r.channel("SupState"), r.channel("SupTrip"), r.channel("GbxOilT")
    i = int(np.argmax(st == 3))
    assert i > 0 and trip[-1] == 3.0
    assert oil[i] == pytest.approx(40.0, abs=0.5)
    assert st[-1] in (0.0, 3.0) and r.channel("GenPwr")[-1] < 100.0

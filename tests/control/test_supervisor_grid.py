"""Grid-fault trip of the supervisor (trip code 6): the low-voltage ride-through
envelope, over-voltage and frequency relays on the kernel, and a grid loss in the
closed loop ending in an emergency stop."""
from __future__ import annotations

import numpy as np
import pytest
import yaml

from conftest import make_run
from wtsim.control.interface import N_CMD
from wtsim.control.supervisor import (EMERGENCY, NORMAL_STOP, PARKED, PRODUCTION, Supervisor,
                                      SupervisorParams, supervisor_update)
from wtsim.errors import ConfigError
from wtsim.model.scenario import Fault
from wtsim.session import simulate

DT = 0.01


def _supervise(volts=lambda t: 1.0, freq=lambda t: 50.0, t_end=8.0, state=PRODUCTION, **kw):
    """Run the supervisor kernel at rated speed and wind; (time of the trip or None,
    state sequence [(t, state)], final state vector)."""
    b = Supervisor("s", SupervisorParams(overspeed_gen_speed_rad_s=147.5, min_gen_speed_rad_s=70.2,
                                         brake_gen_speed_rad_s=12.3, cut_out_wind_m_s=25.0,
                                         initial_state=state, initial_wind_m_s=11.4, **kw))
    x, p = b.initial_state(), b.pack_params()
    u = np.zeros(b.n_inputs())
    u[N_CMD + 0], u[N_CMD + 1], u[N_CMD + 8] = 122.9, 1.267, 11.4     # gen speed, rotor speed, wind
    trip, seq = None, []
    for k in range(int(round(t_end / DT))):
        t = k * DT
        u[-2], u[-1] = volts(t), freq(t)
        s0 = x[0]
        supervisor_update(t, DT, x, u, p)
        if trip is None and x[4] == 6.0:
            trip = t
        if x[0] != s0:
            seq.append((round(t, 6), int(x[0])))
    return trip, seq, x


def _from(t0, level, until=np.inf):
    return lambda t: level if t0 - 1e-9 <= t < until - 1e-9 else 1.0


def test_low_voltage_ride_through_envelope():
    # grid lost (0 pu): zero-voltage ride-through for 0.15 s, then the trip
    trip, seq, x = _supervise(_from(1.0, 0.0))
    assert trip == pytest.approx(1.15) and seq == [(pytest.approx(1.15), EMERGENCY)] and x[4] == 6.0
    # 0.2 pu for 0.5 s, or 0 pu for 0.14 s, is ridden through
    assert _supervise(_from(1.0, 0.2, 1.5))[0] is None
    assert _supervise(_from(1.0, 0.0, 1.14))[0] is None
    # held under-voltage trips where the envelope (0.15 pu at 0.625 s -> 0.9 pu at 3 s) passes it:
    # tau = 0.625 + (V - 0.15) / 0.75 * 2.375 s, on the next 10 ms step
    for v, tau in ((0.5, 1.7333), (0.85, 2.8417), (0.1, 0.15)):
        trip = _supervise(_from(1.0, v))[0]
        assert trip - 1.0 == pytest.approx(tau, abs=DT + 1e-6), v
    # the continuous band (>= 0.9 pu) never trips
    assert _supervise(_from(1.0, 0.9))[0] is None and _supervise(_from(1.0, 0.95))[0] is None


def test_over_voltage_and_frequency_relays():
    assert _supervise(_from(1.0, 1.15))[0] == pytest.approx(2.0)            # > 1.1 pu for 1 s
    assert _supervise(_from(1.0, 1.15, 1.9))[0] is None
    assert _supervise(_from(1.0, 1.09))[0] is None
    # 47.5 .. 51.5 Hz at 50 Hz, 0.5 s delay
    assert _supervise(freq=lambda t: 47.0 if t >= 1.0 - 1e-9 else 50.0)[0] == pytest.approx(1.5)
    assert _supervise(freq=lambda t: 52.0 if t >= 1.0 - 1e-9 else 50.0)[0] == pytest.approx(1.5)
    assert _supervise(freq=lambda t: 47.6 if t >= 1.0 - 1e-9 else 50.0)[0] is None
    # 60 Hz grid: the band scales with the nominal frequency
    assert _supervise(freq=lambda t: 57.5, nominal_frequency_hz=60.0)[0] is None
    assert _supervise(freq=lambda t: 56.9, nominal_frequency_hz=60.0)[0] == pytest.approx(0.5)


def test_grid_trip_in_other_states():
    # a normal stop in progress becomes an emergency stop
    trip, seq, x = _supervise(_from(1.0, 0.0), state=NORMAL_STOP)
    assert trip == pytest.approx(1.15) and seq[0] == (pytest.approx(1.15), EMERGENCY)
    # parked: the trip is latched and a start command is refused until a reset
    trip, seq, x = _supervise(_from(1.0, 0.0), state=PARKED, command_times_s=(3.0,), command_codes=(1,))
    assert trip == pytest.approx(1.15) and seq == [] and x[0] == PARKED and x[4] == 6.0
    trip, seq, x = _supervise(_from(1.0, 0.0, 2.0), state=PARKED, command_times_s=(3.0, 4.0),
                              command_codes=(4, 1))
    # reset, then start (start-up ends at once: the kernel sees the generator at rated speed)
    assert seq == [(pytest.approx(4.0), PRODUCTION)] and x[4] == 0.0


def test_lvrt_curve_validated(tmp_path):
    from wtsim.model.turbine import find_process_file, load_turbine
    raw = yaml.safe_load(find_process_file("nrel5mw").read_text())
    raw["supervisor"]["grid"] = {"lvrt_curve": [[0.0, 0.0], [0.5, 0.2], [0.4, 0.9]]}
    pf = tmp_path / "process.yaml"
    pf.write_text(yaml.safe_dump(raw))
    with pytest.raises(ConfigError, match=r"supervisor\.grid\.lvrt_curve: corner times must start at 0 and "
                                          r"not decrease"):
        load_turbine(pf)


def test_grid_loss_trips_to_an_emergency_stop(nrel5mw, tmp_path):
    """Grid lost at 10 s at 14 m/s: voltage 0, generator torque gone; the supervisor rides
    through for 0.15 s, then trips (code 6) to an emergency stop before the rotor reaches
    the overspeed trip level.  With a process file allowing 0.5 s of zero voltage, the trip
    comes 0.35 s later."""
    from wtsim.model.turbine import find_process_file, load_turbine
    r = simulate(make_run(controller="builtin", wind="14", tmax=40.0, faults=(Fault(kind="grid_loss", at_s=10.0),)), tmp_path / "a", turbine=nrel5mw)
    t, st, trip = r.channel("Time"), r.channel("SupState"), r.channel("SupTrip")
    assert np.all(r.channel("GridV")[t < 10.0] == 1.0) and np.all(r.channel("GridV")[t >= 10.0] == 0.0)
    assert np.all(r.channel("GridF") == 50.0)
    changes = [(float(t[j]), int(st[j])) for j in np.where(np.diff(st) != 0)[0] + 1]
    assert changes[0] == (pytest.approx(10.16), EMERGENCY)
    # braked to standstill and parked (feathered BEM rotor), 12.6 s after the trip
    assert [c for _, c in changes] == [EMERGENCY, PARKED] and 15.0 < changes[1][0] < 40.0
    assert r.channel("GenSpeed")[t >= changes[1][0]][0] * np.pi / 30 < 1.0
    assert np.all(trip[t < 10.16 - 1e-9] == 0.0) and np.all(trip[t >= 10.16 - 1e-9] == 6.0)
    assert np.all(r.channel("GenTqCom")[t >= 10.16 - 1e-9] == 0.0)
    spd = r.channel("RotSpeed")
    assert 12.3 < spd.max() < 1.2 * 12.1       # rpm: speeds up without its torque, no overspeed trip
    assert spd[-1] < 0.5 * spd[t < 10.0].mean()
    assert r.channel("BldPitch1")[-1] == pytest.approx(90.0)

    raw = yaml.safe_load(find_process_file("nrel5mw").read_text())
    raw["supervisor"]["grid"] = {"lvrt_curve": [[0.0, 0.0], [0.5, 0.0], [0.5, 0.15], [1.0, 0.15], [3.0, 0.9]]}
    pf = tmp_path / "process.yaml"
    pf.write_text(yaml.safe_dump(raw))
    r2 = simulate(make_run(controller="builtin", wind="14", tmax=20.0, faults=(Fault(kind="grid_loss", at_s=10.0),)), tmp_path / "b", turbine=load_turbine(pf))
    t2, st2 = r2.channel("Time"), r2.channel("SupState")
    assert float(t2[np.argmax(st2 == EMERGENCY)]) == pytest.approx(10.51)
    assert r2.channel("SupTrip")[-1] == 6.0


@pytest.mark.parametrize("generator", ["torque_lag", "dfig_reduced"])
def test_converter_trip_trips_to_an_emergency_stop(nrel5mw, tmp_path, generator):
    """Converter trip at 10 s at 14 m/s: the generator torque goes, and the converter's trip
    status makes the supervisor stop at once (trip code 8) -- the grid is still there, so
    the grid relays see nothing.  The rotor is pitched to feather, braked and parked.
    Without the status the torque-lag plant ran on in 'production' without torque, its speed
    held by the pitch loop (no overspeed trip either).  With the DFIG the plant models the
    trip as the loss of the converter's grid, so its relays see 0 pu, but the converter's
    own trip comes first."""
    r = simulate(make_run(controller="builtin", wind="14", tmax=40.0, faults=(Fault(kind="converter_trip", at_s=10.0),), generator=generator), tmp_path, turbine=nrel5mw)
    t, st, trip = r.channel("Time"), r.channel("SupState"), r.channel("SupTrip")
    changes = [(float(t[j]), int(st[j])) for j in np.where(np.diff(st) != 0)[0] + 1]
    assert changes[0] == (pytest.approx(10.01), EMERGENCY)
    assert [c for _, c in changes] == [EMERGENCY, PARKED]
    assert np.all(trip[t < 10.0] == 0.0) and np.all(trip[t >= 10.01 - 1e-9] == 8.0)
    assert np.all(r.channel("GenTqCom")[t >= 10.01 - 1e-9] == 0.0)
    assert r.channel("GenTq")[t >= 10.5].max() < 0.05 * r.channel("GenTq")[t < 10.0].mean()
    spd = r.channel("RotSpeed")
    assert spd.max() < 1.2 * 12.1 and spd[-1] < 0.5 * spd[t < 10.0].mean()
    assert r.channel("BldPitch1")[-1] == pytest.approx(90.0)

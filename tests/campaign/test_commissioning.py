"""The commissioning suite's device-fault scenarios test what they claim: the brake
scenarios carry the fault, a yaw manoeuvre for the yaw brakes, and a check that the failed
brake gave no torque; their checks fail on the runs they must fail on (a rotor turning
backwards past the brake speed, a brake that did apply), evaluated on synthetic channels."""
from __future__ import annotations

import numpy as np
import pytest

from wtsim.campaign.commissioning import commissioning_cases
from wtsim.model.turbine import load_turbine
from wtsim.post.requirements import RunData, parse_check


@pytest.fixture(scope="module")
def cases():
    tb = load_turbine("nrel5mw")
    return {c.name: c for c in commissioning_cases("nrel5mw", "rosco", tb)}, tb


def _verdicts(case, time, rated, **channels):
    sc = case.scenario
    rd = RunData(np.asarray(time, float), {k: np.asarray(v, float) for k, v in channels.items()}, rated=rated,
                 fault_times=tuple(f["at_s"] for f in sc.get("faults", ())),
                 command_times=tuple(c["at_s"] for c in sc.get("commands", ())))
    return {c: parse_check(c).evaluate(rd) for c in case.checks if "trip" not in c}


def test_hss_brake_failure_checks(cases):
    by_name, tb = cases
    c = by_name["hss_brake_failure_stop"]
    sc = c.scenario
    assert sc["devices"] and sc["faults"] == [{"kind": "brake_failure", "at_s": 5.0, "device": "hss_brake"}]
    assert sc["commands"] == [{"at_s": 10.0, "command": "normal_stop"}]
    brake = tb.process.supervisor.brake_speed_ratio
    assert c.checks == ["no trip", f"max(abs(GenSpeed)) < {brake:g} * rated(GenSpeed) within 70 s after command",
                        "max(abs(HSSBrTq)) <= 0 within 1 s after fault"]
    rated = {"GenSpeed": 1173.7}
    t = np.arange(0.0, 100.0, 0.5)
    coast = np.where(t < 10, 1100.0, np.maximum(1100.0 - 30.0 * (t - 10), 0.0))     # stopped by 47 s
    ok = _verdicts(c, t, rated, GenSpeed=coast - 2.6 * (t > 47), HSSBrTq=0 * t)      # drifts back at 2.6 rpm
    assert all(v.passed for v in ok.values()), ok
    # turning backwards at 400 rpm (above the brake speed, 117 rpm): fails (max(GenSpeed) alone passed it)
    back = _verdicts(c, t, rated, GenSpeed=np.where(t > 60, -400.0, coast), HSSBrTq=0 * t)
    v = back[c.checks[1]]
    assert not v.passed and v.measured == pytest.approx(400.0)
    # a brake that applied (the fault not in effect): the scenario would not test a stop by pitch alone
    applied = _verdicts(c, t, rated, GenSpeed=coast, HSSBrTq=np.where(t > 30, 26.3, 0.0))
    v = applied[c.checks[2]]
    assert not v.passed and v.measured == pytest.approx(26.3)


def test_yaw_brake_failure_checks(cases):
    by_name, _ = cases
    c = by_name["yaw_brake_failure"]
    sc = c.scenario
    assert sc["devices"] and sc["faults"] == [{"kind": "brake_failure", "at_s": 5.0, "device": "yaw_brake"}]
    assert sc["wind"]["yaw_error_deg"] == 20.0 and sc["duration_s"] == 120.0       # a manoeuvre to make
    assert c.checks == ["no trip", "abs(YawMis) < 5 within 100 s", "max(abs(YawBrTq)) <= 0 within 1 s after fault"]
    t = np.arange(0.0, 120.0, 0.5)
    mis = np.clip(20.0 - 0.5 * np.maximum(t - 35.0, 0.0), 0.9, 20.0)                  # aligned by 73 s
    ok = _verdicts(c, t, {}, YawMis=mis, YawBrTq=0 * t)
    assert all(v.passed for v in ok.values()), ok
    # not aligned (the yaw system stuck without its brakes): fails
    stuck = _verdicts(c, t, {}, YawMis=np.full_like(t, 19.0), YawBrTq=0 * t)
    assert not stuck[c.checks[1]].passed and stuck[c.checks[1]].measured == pytest.approx(19.0)
    # the brakes held (the fault not in effect): fails
    held = _verdicts(c, t, {}, YawMis=mis, YawBrTq=np.where((t > 5) & (t < 38), 14800.0, 0.0))
    assert not held[c.checks[2]].passed and held[c.checks[2]].measured == pytest.approx(14800.0)


def test_oil_pump_failure_checks(cases):
    by_name, tb = cases
    c = by_name["gearbox_oil_pump_failure"]
    assert c.scenario["faults"] == [{"kind": "pump_failure", "at_s": 10.0, "device": "gearbox_oil_pump"}]
    assert c.checks[:2] == ["trip == low_oil_pressure within 15 s after fault", "state == parked within 70 s after fault"]

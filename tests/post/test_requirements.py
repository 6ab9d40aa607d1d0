"""The expect: grammar (wtsim.post.requirements): parsing, errors, and evaluation on
synthetic arrays with known answers."""
from __future__ import annotations

import math

import numpy as np
import pytest

from wtsim.errors import ConfigError
from wtsim.model.run import load_run
from wtsim.post.requirements import CheckError, RequirementError, RunData, parse_check

ISSUE_EXAMPLES = [
    "max(RotSpeed) < 1.15 * rated(RotSpeed)",
    "state == parked within 60 s after fault",
    "trip == overspeed within 2 s after t=30",
    "no trip",
    "mean(GenPwr, 100..150) within 2 % of 5000",
    "max(abs(rate(BldPitch1))) <= 8",
    "abs(YawMis) < 5 within 120 s",
    "min(GbxOilP) > 0.5 while state == production",
]


def _run(**channels) -> RunData:
    t = np.arange(0.0, 200.0 + 1e-9, 0.5)
    base = {"SupState": np.full(t.size, 2.0), "SupTrip": np.zeros(t.size)}
    base.update({k: (v(t) if callable(v) else np.asarray(v, float)) for k, v in channels.items()})
    return RunData(t, base, rated={"RotSpeed": 12.0, "GenPwr": 5000.0}, fault_times=(40.0,), command_times=(50.0,))


@pytest.mark.parametrize("text", ISSUE_EXAMPLES)
def test_issue_examples_parse(text):
    c = parse_check(text)
    assert c.text == text
    assert c.channels()


@pytest.mark.parametrize("text, col, fragment", [
    ("max(RotSpd) < 3", 5, "unknown channel 'RotSpd'"),
    ("max(RotSpeed) < < 3", 17, "expected a number, a channel"),
    ("max(RotSpeed)", 14, "expected a comparison"),
    ("state == flying", 10, "expected a supervisor state"),
    ("trip == meltdown within 2 s", 9, "expected a trip code"),
    ("no trip within 5", 17, "expected 's'"),
    ("mean(GenPwr, 150..100) < 3", 14, "0 <= A < B"),
    ("max(3) < 4", 1, "time series"),
    ("rated(BldPitch1) > 0", 7, "a channel with a rated value"),
    ("no trip after fault", 9, "the end of the check"),
    ("GenPwr > 0 within 5 s after lunch", 29, "an event"),
    ("GenPwr > 0 while state == production while state == parked", 38, "one 'while'"),
    ("GenPwr $ 3", 8, "got '$'"),
    ("", 1, "expected a check"),
])
def test_malformed_checks_say_where_and_what(text, col, fragment):
    with pytest.raises(RequirementError) as e:
        parse_check(text)
    msg = str(e.value)
    assert msg.startswith(f"column {col}:"), msg
    assert fragment in msg


def test_not_text_is_rejected():
    with pytest.raises(RequirementError, match="expected a check as text"):
        parse_check(3)


def test_aggregate_comparison_with_rated_value():
    run = _run(RotSpeed=lambda t: 12.0 + np.where(np.abs(t - 80.0) < 1e-9, 2.0, 0.0))
    v = parse_check("max(RotSpeed) < 1.15 * rated(RotSpeed)").evaluate(run)
    assert not v.passed
    assert v.measured == pytest.approx(14.0)
    assert v.limit == "< 13.8"
    assert v.at_s == pytest.approx(80.0)
    assert parse_check("max(RotSpeed) < 1.2 * rated(RotSpeed)").evaluate(run).passed


def test_mean_over_window_within_percent():
    run = _run(GenPwr=lambda t: np.where(t < 100, 1000.0, 4950.0))
    v = parse_check("mean(GenPwr, 100..150) within 2 % of 5000").evaluate(run)
    assert v.passed and v.measured == pytest.approx(4950.0)
    v = parse_check("mean(GenPwr, 90..150) within 2 % of 5000").evaluate(run)
    # 20 of 121 samples at 1000: mean 4950 - 3950 * 20/121
    assert not v.passed and v.measured == pytest.approx(4950.0 - 3950.0 * 20 / 121)
    v = parse_check("mean(GenPwr, 100..150) within 0.5 % of rated(GenPwr)").evaluate(run)
    assert not v.passed and "-1.00 %" in v.message


def test_rate_abs_std_and_arithmetic():
    # a ramp of 4 deg/s from 10 to 20 s, else constant
    run = _run(BldPitch1=lambda t: np.clip(4.0 * (t - 10.0), 0.0, 40.0))
    assert parse_check("max(abs(rate(BldPitch1))) <= 4.0001").evaluate(run).passed
    v = parse_check("max(abs(rate(BldPitch1))) <= 3.9").evaluate(run)
    assert not v.passed and v.measured == pytest.approx(4.0)
    assert 10.0 <= v.at_s <= 20.0
    v = parse_check("std(BldPitch1, 30..200) < 1e-12").evaluate(run)
    assert v.passed and v.measured == 0.0
    v = parse_check("max(BldPitch1) - min(BldPitch1) == 2 * 20").evaluate(run)
    assert v.passed and v.measured == pytest.approx(40.0)
    v = parse_check("max(-BldPitch1 / 2) <= -0.0").evaluate(run)
    assert v.passed


def test_series_within_holds_from_then_on():
    # misalignment decays from 20 deg with a time constant of 30 s: below 5 deg from 30 ln 4 = 41.6 s
    run = _run(YawMis=lambda t: 20.0 * np.exp(-t / 30.0))
    assert parse_check("abs(YawMis) < 5 within 45 s").evaluate(run).passed
    v = parse_check("abs(YawMis) < 5 within 40 s").evaluate(run)
    assert not v.passed
    assert v.at_s == pytest.approx(40.0)
    assert v.measured == pytest.approx(20.0 * math.exp(-40.0 / 30.0))
    v = parse_check("abs(YawMis) < 5").evaluate(run)
    assert not v.passed and v.at_s == 0.0 and v.measured == pytest.approx(20.0)


def test_state_reached_within_after_fault_command_and_time():
    st = lambda t: np.where(t < 40, 2.0, np.where(t < 75, 4.0, 0.0))   # noqa: E731
    tr = lambda t: np.where(t < 41, 0.0, 1.0)                           # noqa: E731
    run = _run(SupState=st, SupTrip=tr)
    v = parse_check("state == parked within 60 s after fault").evaluate(run)
    assert v.passed and v.measured == pytest.approx(35.0)
    v = parse_check("state == parked within 30 s after fault").evaluate(run)
    assert not v.passed and v.measured == pytest.approx(35.0) and "only 35.00 s" in v.message
    assert parse_check("state == parked within 25 s after command").evaluate(run).passed
    assert not parse_check("state == parked within 20 s after command").evaluate(run).passed
    v = parse_check("trip == overspeed within 2 s after t=40").evaluate(run)
    assert v.passed and v.measured == pytest.approx(1.0)
    assert not parse_check("trip == overspeed within 0.5 s after t=40").evaluate(run).passed
    v = parse_check("state == parked within 34 s after trip").evaluate(run)
    assert v.passed and v.measured == pytest.approx(34.0)
    v = parse_check("state == standby within 100 s after t=10").evaluate(run)
    assert not v.passed and math.isinf(v.measured) and "never reached" in v.message


def test_no_trip_and_state_over_the_whole_run():
    run = _run(SupTrip=lambda t: np.where(t < 120, 0.0, 6.0))
    v = parse_check("no trip").evaluate(run)
    assert not v.passed and v.measured == 6.0 and v.at_s == pytest.approx(120.0) and "grid" in v.message
    assert parse_check("state == production").evaluate(run).passed
    assert not parse_check("state != production").evaluate(run).passed
    assert parse_check("trip != converter").evaluate(run).passed


def test_while_state_restricts_the_domain():
    st = lambda t: np.where(t < 100, 2.0, 3.0)                       # noqa: E731
    p = lambda t: np.where(t < 100, 1.5, 0.1)                        # noqa: E731
    run = _run(SupState=st, GbxOilP=p)
    v = parse_check("min(GbxOilP) > 0.5 while state == production").evaluate(run)
    assert v.passed and v.measured == pytest.approx(1.5)
    v = parse_check("min(GbxOilP) > 0.5").evaluate(run)
    assert not v.passed and v.measured == pytest.approx(0.1) and v.at_s == pytest.approx(100.0)
    assert parse_check("GbxOilP > 0.5 while state == production").evaluate(run).passed
    assert not parse_check("GbxOilP > 0.5 while state != production").evaluate(run).passed


def test_missing_channel_and_missing_event():
    run = _run()
    with pytest.raises(CheckError, match="GbxOilP is not recorded"):
        parse_check("min(GbxOilP) > 0.5").evaluate(run)
    empty = RunData(run.time, run.channels)
    v = parse_check("state == parked within 5 s after fault").evaluate(empty)
    assert not v.passed and "did not happen" in v.message


def _scenario(tmp_path, entries: list[str], extra: str = "") -> str:
    f = tmp_path / "s.yaml"
    body = "\n".join(f"  - {e}" for e in entries)
    f.write_text(f"turbine: nrel5mw\nduration_s: 30\nwind: {{spec: '12'}}\n{extra}expect:\n{body}\n")
    return f


def test_scenario_file_errors_name_file_entry_and_line(tmp_path):
    f = _scenario(tmp_path, ["no trip", "max(GenSpd) < 3"])
    with pytest.raises(ConfigError) as e:
        load_run(f)
    assert str(e.value).startswith(f"{f}: expect.1 (line 6): column 5: expected a channel")
    f = _scenario(tmp_path, ["state == parked within 5 s after fault"])
    with pytest.raises(ConfigError, match=r"expect.0 \(line 5\): 'after fault' needs a fault"):
        load_run(f)
    f = _scenario(tmp_path, ["trip == grid within 1 s after t=40"])
    with pytest.raises(ConfigError, match="beyond the duration 30 s"):
        load_run(f)
    f = _scenario(tmp_path, ["mean(GenPwr, 40..50) > 0"])
    with pytest.raises(ConfigError, match="window 40..50 s starts beyond"):
        load_run(f)
    f = _scenario(tmp_path, ["no trip"], "expectations: 3\n")
    with pytest.raises(ConfigError, match="unknown key"):
        load_run(f)


def test_valid_scenario_keeps_its_checks_in_the_record(tmp_path):
    f = _scenario(tmp_path, ["no trip", "state == parked within 5 s after fault"],
                  "faults:\n  - {kind: grid_loss, at_s: 10}\n")
    run = load_run(f)
    assert run.expect == ("no trip", "state == parked within 5 s after fault")
    assert run.record()["expect"] == list(run.expect)
    plain = load_run(_scenario(tmp_path, ["no trip"])).model_copy(update={"expect": ()})
    assert "expect" not in plain.record()

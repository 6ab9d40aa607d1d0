"""``wtsim test``: exit codes 0 / 1 / 2, the verdict table, the JUnit XML's structure
(parsed back with xml.etree, and validated against the JUnit schemas of
tests/post/junit_schema.py) and the HTML report with its failure plot."""
from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest
from junit_schema import assert_valid_junit
from typer.testing import CliRunner

from wtsim.cli import app

#: a short, cheap run: built-in controller, Cp-table rotor, 12 m/s (region 2.5 of any example turbine)
HEAD = "turbine: nrel5mw\ncontroller: builtin\naero: rotor_effective\nduration_s: 6\nwind: {spec: '12'}\n"


def _file(tmp_path, name, entries, extra=""):
    f = tmp_path / f"{name}.yaml"
    f.write_text(HEAD + extra + "expect:\n" + "".join(f"  - {e}\n" for e in entries))
    return f


def _one_line_error(r, exit_code=2):
    out = r.output.strip()
    assert r.exit_code == exit_code, out
    assert len(out.splitlines()) == 1 and out.startswith("error: "), out
    assert "Traceback" not in out
    return out


def test_malformed_entry_unknown_channel_and_missing_paths_exit_2(tmp_path):
    f = _file(tmp_path, "bad", ["no trip", "max(GenSpeed) <= "])
    out = _one_line_error(CliRunner().invoke(app, ["test", str(f), "--out", str(tmp_path / "o")]))
    assert out.startswith(f"error: {f}: expect.1 (line 8): column 17: expected a number, a channel")
    f = _file(tmp_path, "unknown", ["max(GenSped) < 3"])
    out = _one_line_error(CliRunner().invoke(app, ["test", str(f), "--out", str(tmp_path / "o")]))
    assert "expect.0 (line 7)" in out and "unknown channel 'GenSped'" in out and "GenSpeed" in out
    out = _one_line_error(CliRunner().invoke(app, ["test", str(tmp_path / "nope.yaml")]))
    assert "expected a scenario file or a folder" in out
    out = _one_line_error(CliRunner().invoke(app, ["test", "--suite", "acceptance"]))
    assert out == "error: --suite: expected commissioning; got 'acceptance'"
    assert not (tmp_path / "o" / "runs").exists()                    # refused before anything ran


@pytest.mark.slow
def test_pass_fail_junit_and_html(tmp_path):
    """Two scenarios (run on the LocalCluster): one passes, one fails a check; exit 1, and
    the JUnit file and the report say which."""
    ok = _file(tmp_path, "ok", ["no trip", "state == production", "max(GenSpeed) < 1.1 * rated(GenSpeed)",
                                "mean(GenPwr, 2..6) > 0"])
    bad = _file(tmp_path, "bad", ["no trip", "max(GenSpeed) < 0.5 * rated(GenSpeed)",
                                  "trip == grid within 1 s after fault"],
                "faults:\n  - {kind: grid_loss, at_s: 3}\n")
    junit = tmp_path / "ci" / "j.xml"
    out = tmp_path / "o"
    r = CliRunner().invoke(app, ["test", str(ok), str(bad), "--out", str(out), "--junit", str(junit)])
    assert r.exit_code == 1, r.output
    assert "7 checks in 2 scenarios: 5 passed, 2 failed, 0 errors" in r.output
    assert_valid_junit(junit)                                       # the schemas CI servers read
    root = ET.parse(junit).getroot()
    assert root.tag == "testsuites"
    assert (root.get("tests"), root.get("failures"), root.get("errors")) == ("7", "2", "0")
    suites = {s.get("name"): s for s in root.findall("testsuite")}
    assert set(suites) == {"ok", "bad"}
    for name, n, nf in (("ok", 4, 0), ("bad", 3, 2)):
        s = suites[name]
        assert (s.get("tests"), s.get("failures"), s.get("errors"), s.get("skipped")) == (str(n), str(nf), "0", "0")
        assert float(s.get("time")) > 0 and s.get("timestamp")
        cases = s.findall("testcase")
        assert len(cases) == n
        for c in cases:
            assert c.get("classname") == f"wtsim.{name}" and c.get("name") and float(c.get("time")) >= 0
    failed = {c.get("name"): c.find("failure") for c in suites["bad"].findall("testcase")}
    # the grid loss trips (code 6) at 3.15 s: 'no trip' fails, the grid trip passes
    assert failed["no trip"] is not None and "trip grid at t = 3.1" in failed["no trip"].get("message")
    assert failed["trip == grid within 1 s after fault"] is None
    f = failed["max(GenSpeed) < 0.5 * rated(GenSpeed)"]
    assert f is not None and f.get("type") == "RequirementFailed" and "measured" in f.get("message")
    html = (out / "report.html").read_text()
    assert html.count("data:image/png;base64,") == 2                # one plot per failed check
    assert "http://" not in html and "https://" not in html         # no external assets
    assert (out / "runs" / "ok" / "wtsim.out").is_file() and (out / "verdicts.json").is_file()


def test_all_pass_exit_0_and_unrecorded_channel_exit_2(tmp_path):
    ok = _file(tmp_path, "ok", ["no trip", "max(abs(rate(BldPitch1))) <= 8.5"])
    r = CliRunner().invoke(app, ["test", str(ok), "--out", str(tmp_path / "o")])
    assert r.exit_code == 0, r.output
    assert "2 checks in 1 scenarios: 2 passed, 0 failed, 0 errors" in r.output
    dev = _file(tmp_path, "dev", ["min(GbxOilP) > 0.5 while state == production"])
    out = _one_line_error(CliRunner().invoke(app, ["test", str(dev), "--out", str(tmp_path / "o2")]))
    assert out.startswith(f"error: {dev}: expect.0 (line 7): channel GbxOilP is not recorded by this plant")
    assert (tmp_path / "o2" / "runs" / "dev" / "wtsim.out").is_file()    # what ran is kept


def test_suite_list_shows_checks_with_limits_from_rated_data():
    r = CliRunner().invoke(app, ["test", "--suite", "commissioning", "--turbine", "nrel2p8_127", "--list"])
    assert r.exit_code == 0, r.output
    lines = r.output.splitlines()
    names = [ln.split(":")[0] for ln in lines if not ln.startswith(" ")]
    for n in ("startup_low_wind", "startup_rated_wind", "startup_high_wind", "normal_stop_full_load",
              "emergency_stop_partial_load", "overspeed_stuck_blade", "grid_loss_full_load", "cut_out_and_restart",
              "eog_rated_wind", "yaw_misalignment_recovery", "gen_speed_sensor_stuck", "gen_speed_sensor_noise",
              "pitch_sensor_offset", "gearbox_oil_pump_failure", "hss_brake_failure_stop", "yaw_brake_failure"):
        assert n in names
    assert "    trip == overspeed within 40 s after fault" in lines
    assert any(ln.startswith("    max(GenSpeed) < 1.1 * rated(GenSpeed)") for ln in lines)


@pytest.mark.parametrize("turbine", ["nrel5mw", "iea15mw_monopile"])
def test_suite_files_parse_and_carry_rated_winds(turbine, tmp_path):
    from wtsim.campaign.commissioning import commissioning_cases, write_suite
    from wtsim.model.run import load_run
    from wtsim.model.turbine import load_turbine
    from wtsim.post.verdicts import rated_values
    tb = load_turbine(turbine)
    cases = commissioning_cases(turbine, "rosco", tb)
    paths = write_suite(cases, tmp_path)
    runs = {p.stem: load_run(p) for p in paths}
    u_r = rated_values(tb)["Wind1VelX"]
    op = tb.process.operation
    assert op.cut_in_wind_m_s < u_r < op.cut_out_wind_m_s
    assert runs["startup_rated_wind"].wind.spec == f"{round(u_r, 1):g}"
    assert runs["eog_rated_wind"].wind.spec == f"eog:{round(u_r, 1):g}@10"
    # the start-up window: the supervisor's ramp from feather and the spin-up allowance, or the least
    import re
    from wtsim.campaign.commissioning import START_ALLOWANCE_S, START_WINDOW_MIN_S
    sup = tb.process.supervisor
    ramp = sup.feather_deg / sup.startup_rate_deg_s
    check = next(e for e in runs["startup_rated_wind"].expect if e.startswith("state == production"))
    window = float(re.search(r"within (\S+) s", check).group(1))
    assert window == START_WINDOW_MIN_S or ramp + START_ALLOWANCE_S <= window < ramp + START_ALLOWANCE_S + 10
    assert runs["startup_rated_wind"].duration_s == window + 20
    # the cut-out case's windows: the wind filter's crossing and the ramp to feather at the normal
    # stop's rate (standby), the ramp from feather at the start-up rate (restart), or the least
    co = [e for e in runs["cut_out_and_restart"].expect if " within " in e]
    standby = float(re.search(r"within (\S+) s", co[1]).group(1))
    restart = float(re.search(r"within (\S+) s", co[2]).group(1))
    assert standby >= max(45.0, 0.7 * sup.wind_filter_s + sup.feather_deg / sup.normal_stop_rate_deg_s - 5.0)
    assert restart >= max(60.0, ramp + 10.0)
    if turbine == "nrel5mw":
        assert (standby, restart) == (46.0, 77.2)        # the fixed windows, unchanged by the ramps
    assert all(r.duration_s <= 400 for r in runs.values())
    assert runs["yaw_misalignment_recovery"].devices and runs["yaw_misalignment_recovery"].wind.yaw_error_deg == 20
    assert "# wtsim commissioning suite" in paths[0].read_text()

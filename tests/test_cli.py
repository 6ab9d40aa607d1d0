"""CLI entry points a user types: options reach the run and are recorded."""
from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from wtsim.cli import app


def test_turbulence_option_builds_turbulent_wind(tmp_path):
    r = CliRunner().invoke(app, ["run", "--controller", "builtin", "--wind", "16", "--turbulence", "B",
                                 "--tmax", "20", "--out", str(tmp_path), "--no-plot"])
    assert r.exit_code == 0, r.output
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["wind"] == "turbulent:16,B,seed=1"
    assert s["channels"]["Wind1VelX"]["std"] > 0.3


def test_cp_table_command_writes_rosco_format(tmp_path):
    out = tmp_path / "cp.txt"
    r = CliRunner().invoke(app, ["cp-table", "--tsr", "6:9:0.5", "--pitch", "0:2:1", "--out", str(out)])
    assert r.exit_code == 0, r.output
    from wtsim.io.rotor_performance import read_rotor_performance
    perf = read_rotor_performance(out)
    assert perf.tsr.size == 7 and perf.pitch_rad.size == 3
    assert 0.44 < perf.cp.max() < 0.49 and "max Cp" in r.output


def test_dlc_command_writes_manifest(tmp_path):
    r = CliRunner().invoke(app, ["dlc", "--set", "iec-basic", "--quick", "--out", str(tmp_path)])
    assert r.exit_code == 0, r.output
    man = json.loads((tmp_path / "manifest.json").read_text())
    assert len(man["cases"]) >= 15
    r = CliRunner().invoke(app, ["dlc", "--set", "nope", "--out", str(tmp_path / "x")])
    assert r.exit_code == 2 and "iec-basic" in r.output


def test_modes_command_against_jonkman_table(tmp_path):
    """wtsim modes --rpm 0 --generator locked vs nrel5mw_natural_frequencies.csv (FAST column)."""
    import csv
    from conftest import reference_file
    out = tmp_path / "f.csv"
    r = CliRunner().invoke(app, ["modes", "--rpm", "0", "--generator", "locked", "--out", str(out)])
    assert r.exit_code == 0, r.output
    rows = list(csv.DictReader(open(out)))
    assert set(rows[0]) == {"mode", "frequency_hz", "damping_ratio"}
    with open(reference_file("nrel5mw_natural_frequencies.csv")) as f:
        ref = {row["mode"]: float(row["fast_hz"]) for row in csv.DictReader(f)}
    freqs = sorted(float(x["frequency_hz"]) for x in rows)
    # the two first modes are the tower side-side and fore-aft modes, within 5 %
    assert freqs[0] == pytest.approx(ref["1st tower side-to-side"], rel=0.05)
    assert freqs[1] == pytest.approx(ref["1st tower fore-aft"], rel=0.05)


@pytest.mark.slow
def test_sea_option_runs_the_monopile_and_is_recorded(tmp_path):
    """`wtsim run --turbine nrel5mw_monopile --sea 6,10`: waves act through the flexible
    monopile (Wave1Elev, hydrodynamic force, mudline moment in the file); the same option on
    the onshore turbine is a clear error."""
    r = CliRunner().invoke(app, ["run", "--turbine", "nrel5mw_monopile", "--controller", "builtin",
                                 "--wind", "11.4", "--sea", "6,10", "--tmax", "60", "--out", str(tmp_path),
                                 "--no-plot"])
    assert r.exit_code == 0, r.output
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["run"]["sea"] == "6,10" and s["structure"] == "linear"
    ch = s["channels"]
    assert 0.8 < ch["Wave1Elev"]["std"] < 2.2            # Hs 6 m: std(eta) = 1.5 m over a long record
    assert ch["HydroFxi"]["std"] > 1e5 and ch["MudMyt"]["mean"] > ch["TwrBsMyt"]["mean"]
    r = CliRunner().invoke(app, ["run", "--controller", "builtin", "--sea", "6,10", "--tmax", "5",
                                 "--out", str(tmp_path / "onshore"), "--no-plot"])
    assert r.exit_code == 2 and "substructure" in r.output


def test_run_reports_stepping_and_end_to_end_times_with_their_split(tmp_path):
    """summary.json and the final line: the stepping's and the end-to-end real-time
    factor, and the split of the end-to-end time, whose parts add up to it."""
    import time
    t0 = time.perf_counter()
    r = CliRunner().invoke(app, ["run", "--controller", "builtin", "--aero", "rotor_effective", "--wind", "8",
                                 "--tmax", "2", "--out", str(tmp_path)])
    wall = time.perf_counter() - t0
    assert r.exit_code == 0, r.output
    s = json.loads((tmp_path / "summary.json").read_text())
    split = s["time_split"]
    assert set(split) == {"imports_s", "model_build_s", "compile_s", "stepping_s", "writing_s"}
    assert all(v >= 0.0 for v in split.values()), split
    e2e = s["end_to_end_time_s"]
    assert sum(split.values()) == pytest.approx(e2e, abs=1e-6)
    assert split["stepping_s"] == s["wall_time_s"] and s["wall_time_s"] <= e2e <= wall
    assert s["end_to_end_real_time_factor"] == pytest.approx(s["sim_time_s"] / e2e)
    assert (tmp_path / "plot.png").is_file()
    line = r.output.splitlines()[0]
    assert "of stepping" in line and f"{e2e:.2f} s end to end" in line and "compile" in line

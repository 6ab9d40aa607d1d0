"""The run description: one validated object from the command line, scenario files and
earlier runs; repeated runs are bit-identical."""
from __future__ import annotations

import json

import pytest
import typer
from typer.testing import CliRunner

from conftest import REPO, make_run
from wtsim.cli import app
from wtsim.errors import ConfigError
from wtsim.model.run import OPTIONS, Run, load_run, run_from_options

BASE = "turbine: nrel5mw\ncontroller: builtin\nduration_s: 20\nwind: {spec: '12', shear_exp: 0.1}\nseed: 4\n"


def _file(tmp_path, text, name="case.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_options_override_the_file_field_by_field(tmp_path):
    p = _file(tmp_path, BASE)
    from wtsim.model.run import read_run_file
    run = run_from_options({"wind": "14", "tmax": 30.0, "devices": True}, read_run_file(p), p)
    assert run.wind.spec == "14" and run.wind.shear_exp == 0.1        # the rest of wind: from the file
    assert run.duration_s == 30.0 and run.devices and run.seed == 4 and run.controller == "builtin"
    assert load_run(p) == run_from_options({"wind": "12"}, read_run_file(p), p)


def test_every_option_sets_one_run_field_and_is_a_cli_option():
    """The option table, the Run model and ``wtsim run``'s options agree: adding a run option
    is a field of the model, its entry in the table and the CLI option."""
    for name, path in OPTIONS.items():
        model = Run
        for part in path[:-1]:
            model = model.model_fields[part].annotation
        assert path[-1] in model.model_fields, (name, path)
    cmd = typer.main.get_command(app).commands["run"]
    # how the command executes the run, not the run: outputs, checkpoints, the operator page
    command_only = {"from_", "out", "turbulence", "checkpoint_every", "resume", "ui"}
    cli = {p.name for p in cmd.params if p.param_type_name == "option"} - command_only
    assert cli <= set(OPTIONS), cli - set(OPTIONS)
    assert set(OPTIONS) - cli == {"initial_state", "faults", "commands"}      # scenario-file only


def test_bad_values_name_the_option_or_the_file(tmp_path):
    with pytest.raises(ConfigError, match=r"^--tmax: duration_s: .*got -1"):
        make_run(tmax=-1.0)
    with pytest.raises(ConfigError, match=r"^--yaw-error: wind.yaw_error_deg: .*got 400"):
        make_run(yaw_error=400.0)
    with pytest.raises(ConfigError, match=r"^--controller-dt: controller_dt_s: "):
        make_run(controller_dt=float("nan"))
    p = _file(tmp_path, BASE + "ambient_temperature_c: .inf\n")
    with pytest.raises(ConfigError, match=rf"^{p}: ambient_temperature_c: "):
        load_run(p)
    with pytest.raises(ConfigError, match=r"--turbulence: needs a steady mean wind"):
        make_run(wind="step:8,14@60", turbulence="B")
    r = CliRunner().invoke(app, ["run", "--tmax", "nan", "--out", str(tmp_path / "x")])
    assert r.exit_code == 2 and r.output.startswith("error: --tmax: duration_s:")
    assert len(r.output.strip().splitlines()) == 1


def test_relative_paths_are_those_of_the_file_or_the_working_directory(tmp_path, monkeypatch):
    (tmp_path / "winds").mkdir()
    p = _file(tmp_path, BASE.replace("'12'", "winds/w.wnd"))
    assert load_run(p).wind.spec == str(tmp_path / "winds" / "w.wnd")
    monkeypatch.chdir(tmp_path / "winds")
    assert make_run(wind="x.bts").wind.spec == str(tmp_path / "winds" / "x.bts")
    assert make_run().turbine == "nrel5mw"          # a shipped turbine stays a name


@pytest.mark.slow
def test_from_summary_or_run_yaml_repeats_make_run_bit_for_bit(tmp_path):
    """`make run`, then `wtsim run --from runs/default/summary.json --out runs/again`: the same
    wtsim.out, byte for byte; so from its run.yaml; an option given on top still applies."""
    make = ["run", "--controller", "rosco", "--wind", "step:8,14@60", "--tmax", "120", "--no-plot"]
    mk = (REPO / "Makefile").read_text()
    assert "wtsim run --controller rosco --wind step:8,14@60 --tmax 120 --out runs/default" in mk
    first = tmp_path / "default"
    r = CliRunner().invoke(app, [*make, "--out", str(first)])
    assert r.exit_code == 0, r.output
    for src, again in ((first / "summary.json", "again"), (first / "run.yaml", "again_yaml")):
        r = CliRunner().invoke(app, ["run", "--from", str(src), "--out", str(tmp_path / again)])
        assert r.exit_code == 0, r.output
        assert (tmp_path / again / "wtsim.out").read_bytes() == (first / "wtsim.out").read_bytes()
    s = json.loads((first / "summary.json").read_text())
    assert Run.model_validate(s["run"]) == load_run(first / "run.yaml")
    assert s["run"]["controller"] == "rosco" and s["run"]["duration_s"] == 120.0
    r = CliRunner().invoke(app, ["run", "--from", str(first / "summary.json"), "--tmax", "3",
                                 "--out", str(tmp_path / "short")])
    assert r.exit_code == 0, r.output
    short = json.loads((tmp_path / "short" / "summary.json").read_text())
    assert short["sim_time_s"] == pytest.approx(3.0) and short["run"]["wind"] == s["run"]["wind"]
    assert short["run_digest"] != s["run_digest"]

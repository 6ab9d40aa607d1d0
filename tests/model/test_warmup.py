"""wtsim warmup (wtsim/model/warmup.py): compiles and derives ahead of the first run, in
worker processes; a configuration that fails is reported, the command exits 1; bad options
are one line, exit 2."""
from __future__ import annotations

from typer.testing import CliRunner

from wtsim.cli import app
from wtsim.model.warmup import CONFIGURATIONS, warm, warm_one


def test_a_configuration_warms_in_its_own_process_and_reports_its_time():
    (r,) = warm("nrel5mw", ["default_builtin"], workers=1)
    assert r.name == "default_builtin" and r.error is None and r.wall_s > 0


def test_a_failing_configuration_is_reported_with_its_error_not_raised():
    r = warm_one("nrel5mw", "bad", {"controller": "builtin", "generator": "no_such_machine"})
    assert r.error is not None and "generator" in r.error


def test_the_cli_lists_the_configurations_and_refuses_unknown_ones():
    runner = CliRunner()
    res = runner.invoke(app, ["warmup", "--list"])
    assert res.exit_code == 0 and all(n in res.output for n in CONFIGURATIONS)
    res = runner.invoke(app, ["warmup", "--only", "nope"])
    assert res.exit_code == 2
    assert res.output.strip().splitlines() == [
        f"error: --only: expected configurations among {', '.join(CONFIGURATIONS)}; got nope"]
    res = runner.invoke(app, ["warmup", "--workers", "0"])
    assert res.exit_code == 2 and res.output.startswith("error: --workers:")

"""The ``wtsim run`` commands of the README's CLI tour, through the command line (tour.py)."""
from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from conftest import REPO
from tour import IN_PROCESS, _adapt
from wtsim.cli import app

COMMANDS = [c for c in IN_PROCESS if c[1] == "run"]


@pytest.mark.slow
@pytest.mark.parametrize("argv", COMMANDS, ids=[" ".join(c[1:]) for c in COMMANDS])
def test_tour_command_runs(argv, tmp_path, monkeypatch):
    monkeypatch.chdir(REPO)             # the README's relative paths (../shared/..., scenarios/)
    args = _adapt(argv, tmp_path)
    r = CliRunner().invoke(app, args)
    assert r.exit_code == 0, f"wtsim {' '.join(args)}\n{r.output}"
    if args[0] == "run":
        s = json.loads((tmp_path / "run" / "summary.json").read_text())
        assert s["status"] == "completed" and s["sim_time_s"] > 0
        assert s["run"]["duration_s"] == pytest.approx(s["tmax_s"])

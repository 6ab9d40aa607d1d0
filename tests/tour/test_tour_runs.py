"""The ``wtsim run`` commands of the README's CLI tour, through the command line (tour.py)."""
from __future__ import annotations

import pytest

from tour import IN_PROCESS, run_tour_command

COMMANDS = [c for c in IN_PROCESS if c[1] == "run"]


@pytest.mark.slow
@pytest.mark.parametrize("argv", COMMANDS, ids=[" ".join(c[1:]) for c in COMMANDS])
def test_tour_command_runs(argv, tmp_path, monkeypatch):
    run_tour_command(argv, tmp_path, monkeypatch)

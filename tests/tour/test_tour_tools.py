"""The README's CLI tour beyond ``wtsim run``: cp-table, modes, linearize, wind, dlc,
campaign, bench, through the command line (tour.py); and that the tour files cover it."""
from __future__ import annotations

import pytest

from tour import IN_PROCESS, SERVED, TOUR, run_tour_command

COMMANDS = [c for c in IN_PROCESS if c[1] != "run"]


@pytest.mark.slow
@pytest.mark.parametrize("argv", COMMANDS, ids=[" ".join(c[1:]) for c in COMMANDS])
def test_tour_command_runs(argv, tmp_path, monkeypatch):
    run_tour_command(argv, tmp_path, monkeypatch)


def test_tour_is_covered():
    """Each tour line is one of the tests here: the in-process ones and ``serve`` with its clients."""
    assert len(IN_PROCESS) + len(SERVED) == len(TOUR) and len(IN_PROCESS) >= 27
    assert [c[1] for c in SERVED] == ["serve", "examples/udp_rosco_client.py", "examples/modbus_client.py"]

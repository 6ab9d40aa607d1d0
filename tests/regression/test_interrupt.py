"""Nothing lost: an interrupted run leaves a readable output of what it simulated."""
from __future__ import annotations

import json

import pytest

from conftest import make_run
from wtsim.io.outfile import read_out
from wtsim.session import simulate


@pytest.mark.parametrize("controller", ["builtin", "rosco"])
def test_ctrl_c_mid_run_keeps_outputs(controller, nrel5mw, tmp_path):
    def progress(t, wall):
        if t >= 5.0:
            raise KeyboardInterrupt

    res = simulate(make_run(controller=controller, wind="12", tmax=60.0), tmp_path, progress=progress, turbine=nrel5mw)
    assert res.status == "interrupted"
    names, units, data = read_out(tmp_path / "wtsim.out")
    assert data.shape[0] == 500 and data[-1, 0] == pytest.approx(4.99)
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["status"] == "interrupted" and s["sim_time_s"] == pytest.approx(5.0)
    # statistics fall back to what exists when the run stopped before --stats-from
    assert s["channels"]["RotSpeed"]["mean"] == pytest.approx(12.1, rel=0.03)

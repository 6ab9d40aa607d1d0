"""The DFIG in the closed loop with ROSCO: same operating point and power as the
first-order torque model (its rated losses are sized from the same deck efficiency),
and a grid dip ridden through."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import make_run
from wtsim.session import simulate


@pytest.mark.slow
@pytest.mark.parametrize("wind", [8.0, 16.0])
def test_dfig_matches_torque_lag_in_closed_loop(wind, nrel5mw, tmp_path):
    a = simulate(make_run(controller="rosco", wind=str(wind), tmax=150.0, stats_from=100.0, generator="torque_lag"), tmp_path / "lag", turbine=nrel5mw)
    b = simulate(make_run(controller="rosco", wind=str(wind), tmax=150.0, stats_from=100.0, generator="dfig"), tmp_path / "dfig", turbine=nrel5mw)
    ca, cb = a.summary["channels"], b.summary["channels"]
    assert cb["GenPwr"]["mean"] == pytest.approx(ca["GenPwr"]["mean"], rel=0.02)
    assert cb["RotSpeed"]["mean"] == pytest.approx(ca["RotSpeed"]["mean"], rel=0.005)
    assert cb["Udc"]["mean"] == pytest.approx(1150.0, rel=0.01)
    assert cb["ConvLim"]["max"] == 0.0
    print(f"{wind} m/s: GenPwr torque lag {ca['GenPwr']['mean']:.1f} kW, DFIG {cb['GenPwr']['mean']:.1f} kW; "
          f"real-time factor {b.summary['real_time_factor']:.0f}")


@pytest.mark.slow
def test_grid_dip_in_closed_loop(nrel5mw, tmp_path):
    r = simulate(make_run(controller="rosco", wind="16", tmax=40.0, generator="dfig", grid="dip:0.33,0.2@20"), tmp_path, turbine=nrel5mw)
    assert r.status == "completed"
    t, p = r.channel("Time"), r.channel("GenPwr")
    assert np.isfinite(r.data).all()
    assert r.channel("GridV")[(t > 20.05) & (t < 20.15)].max() == pytest.approx(0.67, abs=1e-6)
    assert np.ptp(p[(t > 20.0) & (t < 20.3)]) > 100.0            # power disturbed by the dip
    assert p[t > 30].mean() == pytest.approx(5000, rel=0.01)      # and recovered


def test_dfig_copper_losses_heat_the_winding_model(nrel5mw):
    """With --devices and the DFIG, the generator thermal network takes the DFIG's own
    per-phase copper losses (not the power-based estimate of the loss model)."""
    from wtsim.model.plant import build_plant
    from wtsim.sim.scheduler import Diagram
    pl = build_plant(nrel5mw, make_run(wind="11.4", controller="builtin", devices=True, generator="dfig"))
    d = Diagram(pl.blocks, pl.dt)
    src = d.sources[("gen_thermal", "gen_stator_cu_loss_w")]
    assert (src.block, src.port) == ("generator", "stator_copper_loss_w")
    assert d.sources[("gen_thermal", "gen_rotor_cu_loss_w")].port == "rotor_copper_loss_w"

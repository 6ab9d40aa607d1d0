"""Peripheral devices and thermal networks in the closed-loop plant (--devices)."""
from __future__ import annotations

import pytest

from conftest import make_run
from wtsim.model.scenario import Fault
from wtsim.session import simulate


@pytest.mark.slow
def test_two_hour_run_temperatures_and_filter_pollution(nrel5mw, tmp_path):
    """2 h at 11.4 m/s from a 10 degC cold start: gearbox oil, generator winding and
    bearing temperatures rise to plausible steady values; a blocked oil filter
    (pollution 1.0) raises the oil pressure and the mesh temperature; all these
    channels are in the .out file."""
    kw = dict(stats_from=6600.0, dt_out=1.0, devices=True, ambient=10.0)
    a = simulate(make_run(controller="builtin", wind="11.4", tmax=7200.0, **kw), tmp_path / "clean", turbine=nrel5mw)
    b = simulate(make_run(controller="builtin", wind="11.4", tmax=7200.0, faults=(Fault(kind="filter_pollution", at_s=0.0, value=1.0),), **kw), tmp_path / "blocked", turbine=nrel5mw)
    ca, cb = a.summary["channels"], b.summary["channels"]
    for ch in ("GbxMeshT", "GbxOilT", "GenStatT1", "GenBrgFT", "GbxOilP", "NacT"):
        assert ch in a.names
    # rising from ambient to a settled, plausible level (std over the last 10 min small)
    assert a.channel("GbxOilT")[0] == pytest.approx(10.0, abs=1e-6)
    for ch, lo, hi in (("GbxMeshT", 45, 90), ("GbxOilT", 35, 75), ("GenStatT1", 60, 120), ("GenBrgFT", 30, 80)):
        assert lo < ca[ch]["mean"] < hi, (ch, ca[ch]["mean"])
        assert ca[ch]["std"] < 0.5
    assert cb["GbxOilP"]["mean"] > ca["GbxOilP"]["mean"] + 0.3          # bar
    assert cb["GbxMeshT"]["mean"] > ca["GbxMeshT"]["mean"] + 0.3         # degC
    assert ca["GenPwr"]["mean"] == pytest.approx(cb["GenPwr"]["mean"], rel=1e-6)
    # the auxiliaries cycle: brake hydraulics between the pressure-switch limits
    assert 135 < ca["HSSBrP"]["min"] < ca["HSSBrP"]["max"] < 170

"""The closed loop offshore: NREL 5-MW on the OC3 monopile, BEM + linear structure + waves +
Morison loads + controller (the plant of ``wtsim run --turbine nrel5mw_monopile --sea 6,10``)."""
from __future__ import annotations

import time

import numpy as np
import pytest

from conftest import make_run
from wtsim.errors import ConfigError
from wtsim.io.channels import Channel
from wtsim.model.plant import build_plant
from wtsim.model.turbine import load_turbine


F_TOWER = 0.2726        # first fore-aft tower mode of the parked model [Hz] (test_offshore_structure)


@pytest.fixture(scope="module")
def monopile():
    return load_turbine("nrel5mw_monopile")


def test_offshore_sea_needs_the_flexible_offshore_turbine(monopile, nrel5mw):
    with pytest.raises(ConfigError, match="--sea"):
        build_plant(monopile, make_run(wind="11.4", controller="builtin", structure="rigid", sea="6,10"))
    with pytest.raises(ConfigError, match="--sea"):
        build_plant(nrel5mw, make_run(wind="11.4", controller="builtin", sea="6,10"))


@pytest.mark.slow
def test_offshore_closed_loop_tower_base_spectrum(monopile, tmp_path):
    """11.4 m/s steady wind, built-in controller, JONSWAP Hs 6 m / Tp 10 s: the tower-base
    fore-aft moment spectrum peaks at the wave peak (~0.1 Hz) and shows the first tower mode
    (~0.27 Hz, aerodynamically damped); the response per unit hydrodynamic force peaks at the
    tower mode; the plant runs far faster than real time."""
    from scipy.signal import csd, welch

    from wtsim.sim.runner import Recorder, Simulation, run_batch
    from wtsim.sim.scheduler import Diagram

    tmax = 1800.0
    plant = build_plant(monopile, make_run(wind="11.4", controller="builtin", tmax=tmax, sea="6,10"), run_dir=tmp_path)
    assert {b.name for b in plant.blocks} >= {"structure", "waves", "hydro"}
    d = Diagram(plant.blocks, plant.dt)
    chans = [Channel("M", "N-m", "tower_base_my_n_m"), Channel("F", "N", "hydro_shear_fa_n"),
             Channel("eta", "m", "wave_elevation_m"), Channel("w", "rad/s", "rotor_speed_rad_s")]
    rec = Recorder(d, chans, capacity=4096)
    sim = Simulation(d, rec)
    sim.advance(10)
    t0 = time.perf_counter()
    run_batch(sim, tmax)
    wall = time.perf_counter() - t0
    d.close()
    data = rec.data()
    sel = data[:, 0] >= 100.0
    m, f_h = data[sel, 1] - data[sel, 1].mean(), data[sel, 2] - data[sel, 2].mean()
    # at 11.4 m/s the rotor runs just below its rated speed (the BEM with unsteady airfoils
    # reaches rated power a little above 11.4 m/s: measured -1.0 %)
    assert np.all(np.isfinite(data)) and -0.02 < data[sel, 4].mean() / 1.2671 - 1 < 0.0
    f, p = welch(m, fs=100.0, nperseg=2 ** 14)
    band = (f > 0.03) & (f < 1.0)
    assert f[band][np.argmax(p[band])] == pytest.approx(0.1, abs=0.015)          # measured: 0.098 Hz
    # the first tower mode: a local maximum of the spectrum near 0.27 Hz on the wave spectrum's
    # flank (aerodynamically damped: broad), and the peak of the response per unit wave force
    i = np.flatnonzero((f > 0.22) & (f < 0.32))
    loc = [k for k in i if p[k] >= p[k - 1] and p[k] >= p[k + 1]]
    _, pff = welch(f_h, fs=100.0, nperseg=2 ** 14)
    _, pmf = csd(m, f_h, fs=100.0, nperseg=2 ** 14)
    h = np.abs(pmf) / np.maximum(pff, 1e-30)
    tb = (f > 0.06) & (f < 0.45)
    print("tower-mode local maxima [Hz]:", f[loc], "transfer peak [Hz]:", f[tb][np.argmax(h[tb])],
          "real-time factor:", tmax / wall)
    assert loc and any(abs(f[k] - F_TOWER) < 0.03 for k in loc)                 # measured: 0.244, 0.281 Hz
    assert f[tb][np.argmax(h[tb])] == pytest.approx(F_TOWER, abs=0.03)           # measured: 0.281 Hz
    assert tmax / wall > 10.0                                                    # measured: ~240x (builtin)

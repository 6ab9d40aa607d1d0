"""Step response against OpenFAST + ROSCO: hub wind 10 -> 12 -> 14 -> 16 m/s every
50 s (reference ../shared/reference/openfast_nrel5mw_rosco_step_10-16.csv, wind
file step_10-12-14-16_50s.wnd).  Tolerances are scaled to each channel and set for
the rigid plant of the foundation issue (OpenFAST's turbine is flexible):
the means over the settled last 20 s of each level, and the RMS difference over
the whole run relative to the channel's own variation."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import make_run, reference_file
from wtsim.session import simulate

# channel: (wtsim name, reference column, tolerance on window means, RMS / ref std)
CHANNELS = {
    "RotSpeed": ("RotSpeed_rpm", 0.025 * 12.1, 0.5),
    "GenPwr": ("GenPwr_kW", 0.06 * 5000.0, 0.4),
    "BldPitch1": ("BldPitch1_deg", 1.0, 0.3),
    "RotThrust": ("RotThrust_kN", 0.06 * 700.0, 0.8),
}


@pytest.mark.slow
def test_rosco_step_response_matches_openfast(nrel5mw, tmp_path):
    ref = np.genfromtxt(reference_file("openfast_nrel5mw_rosco_step_10-16.csv"), delimiter=",", names=True)
    res = simulate(make_run(controller="rosco", wind=str(reference_file("step_10-12-14-16_50s.wnd")), tmax=200.0), tmp_path, turbine=nrel5mw)
    assert res.status == "completed"
    t_ref = ref["Time_s"]
    for name, (col, tol, rms_ratio) in CHANNELS.items():
        y = np.interp(t_ref, res.channel("Time"), res.channel(name))
        yr = ref[col]
        for a in (30, 80, 130, 180):
            m = (t_ref >= a) & (t_ref < a + 20)
            assert y[m].mean() == pytest.approx(yr[m].mean(), abs=tol), (name, a)
        m = t_ref > 5
        rms = np.sqrt(np.mean((y[m] - yr[m]) ** 2))
        assert rms < rms_ratio * yr[m].std(), (name, rms, yr[m].std())

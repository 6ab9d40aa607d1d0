"""plot_main_channels writes a PNG without touching pyplot state."""
from __future__ import annotations

import sys

import numpy as np
import pytest

from wtsim.io.plots import plot_main_channels


def test_plot_writes_png(tmp_path):
    t = np.linspace(0.0, 10.0, 201)
    names = ["Time", "Wind1VelX", "RotSpeed", "GenPwr", "Azimuth"]
    units = ["s", "m/s", "rpm", "kW", "deg"]
    data = np.column_stack([t, 10 + np.sin(t), 12 + 0 * t, 5e3 * np.ones_like(t), 36 * t])
    png = tmp_path / "main.png"
    plotted = plot_main_channels(names, units, data, png, title="test")
    assert plotted == ["Wind1VelX", "RotSpeed", "GenPwr"]
    assert png.stat().st_size > 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    if "matplotlib.pyplot" in sys.modules:  # another test may have imported it
        import matplotlib.pyplot as plt
        assert plt.get_fignums() == []


def test_plot_errors(tmp_path):
    t = np.arange(3.0)
    with pytest.raises(ValueError, match="Time"):
        plot_main_channels(["GenPwr"], ["kW"], t[:, None], tmp_path / "a.png")
    with pytest.raises(ValueError, match="none of the main channels"):
        plot_main_channels(["Time", "X"], ["s", "-"], np.column_stack([t, t]), tmp_path / "b.png")
    with pytest.raises(ValueError, match="shape"):
        plot_main_channels(["Time", "GenPwr"], ["s", "kW"], t[:, None], tmp_path / "c.png")


def test_envelope_keeps_the_extremes_of_a_long_series():
    from wtsim.io.plots import MAX_POINTS, envelope
    t = np.arange(100_003) * 0.01
    y = np.sin(t)
    y[54_321] = 7.0                                # one spike, one dip, one gap
    y[77_777] = -3.0
    y[12_345] = np.nan
    te, ye = envelope(t, y)
    assert te.size <= MAX_POINTS and np.all(np.diff(te) >= 0.0)
    assert np.nanmax(ye) == 7.0 and np.nanmin(ye) == -3.0 and np.isnan(ye).any()
    assert te[0] == t[0] and te[-1] <= t[-1]
    short = np.arange(10.0)
    assert envelope(short, short)[1] is short      # a short series is drawn as it is

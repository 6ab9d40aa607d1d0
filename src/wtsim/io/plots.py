"""Quick-look PNG plot of the main turbine channels of a run.

Draws, on a shared time axis, whichever of :data:`MAIN_CHANNELS` (OpenFAST
channel names: hub-height wind, rotor speed, generator power and torque, blade 1
pitch, rotor thrust) are present.  Uses matplotlib's object API with the Agg
canvas only (no pyplot, no display, no global figure state), so it is safe in
headless runs and in threads other than the main one.

Cheap to draw: a long run is drawn from at most :data:`MAX_POINTS` points per
channel, the minimum and the maximum of each of ``MAX_POINTS / 2`` equal stretches
of rows (so that no peak is lost; a PNG 1000 pixels wide shows no more), and the
margins are fixed rather than found by a layout engine (matplotlib's constrained
layout measured every label and took half of the drawing time).
"""
from __future__ import annotations

import os
from typing import Sequence

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

__all__ = ["MAIN_CHANNELS", "MAX_POINTS", "plot_main_channels", "envelope"]

#: Channels plotted, top to bottom, when present.
MAIN_CHANNELS: tuple[str, ...] = ("Wind1VelX", "RotSpeed", "GenPwr", "GenTq",
                                  "BldPitch1", "RotThrust")

#: Points drawn per channel at most (:func:`envelope`).
MAX_POINTS = 2000


def envelope(t: np.ndarray, y: np.ndarray, max_points: int = MAX_POINTS) -> tuple[np.ndarray, np.ndarray]:
    """``(t, y)`` reduced to at most ``max_points`` points that keep each stretch's extremes:
    the rows are cut into ``max_points // 2`` stretches of equal length and each gives its
    minimum and its maximum, in time order.  Shorter series are returned as they are.  A
    NaN is the extreme of its stretch (it stays a gap in the line)."""
    n = y.size
    m = max(1, max_points // 2)
    if n <= max_points:
        return t, y
    k = -(-n // m)                                     # rows per stretch (the last may be short)
    pad = np.pad(y, (0, m * k - n), mode="edge").reshape(m, k)
    lo = np.argmin(pad, axis=1) + k * np.arange(m)
    hi = np.argmax(pad, axis=1) + k * np.arange(m)
    i = np.minimum(np.sort(np.column_stack([lo, hi]), axis=1).ravel(), n - 1)
    return t[i], y[i]


def plot_main_channels(names: Sequence[str], units: Sequence[str], data: np.ndarray,
                       png_path: str | os.PathLike[str], title: str = "") -> list[str]:
    """Save a stacked plot of the main channels found in ``names`` to ``png_path``.

    ``data`` has shape ``(n_rows, len(names))`` and must contain a ``Time``
    column.  Returns the names of the channels plotted.  Raises ValueError if
    the shapes disagree, there is no ``Time`` column or none of
    :data:`MAIN_CHANNELS` is present.
    """
    names = list(names)
    units = list(units)
    d = np.asarray(data, dtype=float)
    if d.ndim != 2 or d.shape[1] != len(names):
        raise ValueError(f"data shape {d.shape} does not match {len(names)} channel names")
    if len(units) != len(names):
        raise ValueError(f"{len(names)} channel names but {len(units)} units")
    index = {n: i for i, n in enumerate(names)}
    if "Time" not in index:
        raise ValueError("no 'Time' channel to plot against")
    present = [c for c in MAIN_CHANNELS if c in index]
    if not present:
        raise ValueError("none of the main channels present: " + ", ".join(MAIN_CHANNELS))

    t = d[:, index["Time"]]
    n = len(present)
    height = 1.7 * n + 0.9                             # [in]
    fig = Figure(figsize=(10.0, height), dpi=100)
    FigureCanvasAgg(fig)
    # fixed margins [in]: left for the tick labels and the two-line channel label,
    # bottom for the time axis, top for the title
    fig.subplots_adjust(left=0.9 / 10.0, right=1.0 - 0.1 / 10.0, bottom=0.5 / height,
                        top=1.0 - (0.35 if title else 0.1) / height, hspace=0.1)
    axes = fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
    for ax, name in zip(axes, present):
        j = index[name]
        ax.plot(*envelope(t, d[:, j]), linewidth=0.9)
        unit = units[j]
        ax.set_ylabel(f"{name}\n({unit})" if unit else name)
        ax.grid(True, alpha=0.3)
        # a settled channel varies by round-off only: show it flat at its value,
        # not magnified around an offset
        y = d[:, j][np.isfinite(d[:, j])]
        if y.size:
            lo, hi = float(y.min()), float(y.max())
            floor = 0.01 * max(abs(lo), abs(hi), 1e-6)
            if hi - lo < floor:
                mid = 0.5 * (lo + hi)
                ax.set_ylim(mid - floor, mid + floor)
        ax.ticklabel_format(axis="y", useOffset=False, style="plain")
    time_unit = units[index["Time"]] or "s"
    axes[-1].set_xlabel(f"Time ({time_unit})")
    if t.size and np.all(np.isfinite(t[[0, -1]])) and t[-1] > t[0]:
        axes[-1].set_xlim(t[0], t[-1])
    if title:
        fig.suptitle(title, y=1.0 - 0.08 / height, va="top")
    # zlib's fastest level: a quarter of the time of the default for a file 10 % larger
    fig.savefig(os.fspath(png_path), format="png", pil_kwargs={"compress_level": 1})
    return present

"""``wtsim wind``: realise blade-effective wind signals and compare their spectra
with the design (report section 5.1, Figs. 5.4-5.5).

:func:`write_wind_report` synthesises the three blade-effective wind speeds of a
turbine at a constant rotor speed and aligned flow (the design conditions of the
spectra), writes them as CSV (first column time [s], then blades 1-3 [m/s]) and a
PNG with

1. the auto spectrum of blade 1: realised (Welch, Hann) against the design
   (eq. 5.36) and the fixed-point spectrum (dashed, eq. 5.35);
2. the same for the rotor average of the three blades (only the 3P modes remain);
3. magnitude and 4. phase of the cross spectrum between blades 1 and 2 (D and E),
   whose phase reaches +120 deg at 1P.

The figure uses matplotlib's object API (``Figure`` + ``FigureCanvasAgg``), no
pyplot.  Optionally (``include_periodic``) the CSV signals include shear and
tower shadow from the block's on-line evaluation; the spectra are always of the
turbulence.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
from scipy import signal as sps

from wtsim.external.turbulence.periodic import rotor_geometry
from wtsim.external.turbulence.spectra import BladeEffectiveSpectra, iec_sigma1, turbulence_scales
from wtsim.external.turbulence.synthesis import design_variance, synthesise_helices

__all__ = ["write_wind_report", "realised_spectra"]


def realised_spectra(u: np.ndarray, dt_s: float, nperseg: int) -> dict:
    """Welch estimates (one-sided, density) of a (3, N) turbulence record:
    blade-1 auto, rotor-average auto, and the blade 1-2 cross spectrum S_21
    (scipy ``csd(u1, u2)``, this package's convention)."""
    fs = 1.0 / dt_s
    kw = dict(fs=fs, nperseg=nperseg, window="hann", detrend="constant")
    f, s1 = sps.welch(u[0], **kw)
    _, sa = sps.welch(u.mean(axis=0), **kw)
    _, c12 = sps.csd(u[0], u[1], **kw)
    return {"f_hz": f, "blade": s1, "rotor": sa, "cross": c12}


def write_wind_report(turbine, mean: float = 16.0, turb_class="B", rpm: float | None = None,
                      tmax: float = 600.0, seed: int | None = 1, out_dir: str | Path = ".", *,
                      dt: float = 0.02, scales: str = "iec_ed3", radial_exponent: float = 1.0,
                      n_elements: int = 10, n_modes: int = 30, nperseg: int | None = None,
                      include_periodic: bool = False, shear_exp: float = 0.2,
                      basename: str = "wind", f_plot_max_hz: float | None = None,
                      rotor_speed=None) -> dict:
    """Write ``<basename>.csv`` and ``<basename>_spectra.png`` into ``out_dir``;
    return their paths and the realised/design statistics.

    The constant rotor speed: ``rpm``, else ``rotor_speed(mean)`` [rad/s] (``rotor_speed`` a
    callable mean wind [m/s] -> rotor speed, the caller's steady operating schedule)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    g = rotor_geometry(turbine)
    if rpm is None:
        if rotor_speed is None:
            raise ValueError("give the rotor speed: rpm, or rotor_speed (mean wind -> rad/s)")
        om = rotor_speed(mean)
    else:
        om = float(rpm) * math.pi / 30.0
    if not om > 0:
        raise ValueError("the rotor speed must be > 0")
    sig = iec_sigma1(mean, turb_class)
    sc = turbulence_scales(scales, g.hub_height_m)
    model = BladeEffectiveSpectra(sig, mean, om, g.hub_radius_m, g.rotor_radius_m, sc,
                                  g.n_blades, n_elements, radial_exponent, n_modes)
    hs = synthesise_helices(model, tmax, dt, seed, 1)
    turb = hs.blade_series
    t = hs.time_s
    if include_periodic:
        from wtsim.external.blade_wind import BladeEffectiveWind
        blk = BladeEffectiveWind.from_spec(turbine, mean, turb_class, seed, tmax, dt, shear_exp,
                                           rpm=om * 30 / math.pi, scales=scales,
                                           radial_exponent=radial_exponent,
                                           n_elements=n_elements, n_modes=n_modes, m=1)
        sig_out = blk.evaluate(t, np.mod(om * t, 2 * np.pi))["blade_wind_speed_m_s"].T
    else:
        sig_out = mean + turb

    csv_path = out / f"{basename}.csv"
    with open(csv_path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["time_s"] + [f"blade{k + 1}_wind_m_s" for k in range(turb.shape[0])])
        for k in range(t.size):
            w.writerow([f"{t[k]:.4f}"] + [f"{v:.5f}" for v in sig_out[:, k]])

    nps = int(nperseg) if nperseg else int(min(hs.n_samples, 2 ** 13))
    est = realised_spectra(turb, dt, nps)
    f = est["f_hz"][1:]
    design = {"blade": model.auto_spectrum(f), "rotor": model.rotor_average_spectrum(f),
              "cross": model.cross_spectrum(f, 2 * np.pi / g.n_blades),
              "point": model.point_spectrum(f)}
    f0 = model.f0_hz
    fmax = f_plot_max_hz or min(4.5 * f0, 0.5 / dt)

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(9.0, 11.0))
    FigureCanvasAgg(fig)
    axs = fig.subplots(4, 1)
    sel = f <= fmax
    for ax, key, title in ((axs[0], "blade", "blade 1 (D)"), (axs[1], "rotor", "rotor average")):
        ax.loglog(f[sel], est[key][1:][sel], "o", ms=3, mfc="none", label="realised (Welch)")
        ax.loglog(f[sel], design[key][sel], "-", lw=1.5, label="design (eq. 5.36)")
        ax.loglog(f[sel], design["point"][sel], "--", lw=1.0, color="0.4", label="fixed point (eq. 5.35)")
        ax.set_ylabel("S [m^2/s^2/Hz]")
        ax.set_title(f"Auto spectrum, {title}")
    axs[2].loglog(f[sel], np.abs(est["cross"][1:][sel]), "o", ms=3, mfc="none", label="realised")
    axs[2].loglog(f[sel], np.abs(design["cross"][sel]), "-", lw=1.5, label="design")
    axs[2].set_ylabel("|S_ED| [m^2/s^2/Hz]")
    axs[2].set_title("Cross spectrum blades D-E, magnitude")
    axs[3].semilogx(f[sel], np.degrees(np.angle(est["cross"][1:][sel])), "o", ms=3, mfc="none",
                    label="realised")
    axs[3].semilogx(f[sel], np.degrees(np.angle(design["cross"][sel])), "-", lw=1.5, label="design")
    axs[3].set_ylim(-190, 190)
    axs[3].set_yticks([-180, -120, -60, 0, 60, 120, 180])
    axs[3].set_ylabel("phase [deg]")
    axs[3].set_xlabel("frequency [Hz]")
    axs[3].set_title("Cross spectrum blades D-E, phase")
    for ax in axs:
        for n in range(1, int(fmax / f0) + 1):
            ax.axvline(n * f0, color="0.8", lw=0.8, zorder=0)
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize=8, loc="lower left")
    fig.suptitle(f"{mean:g} m/s, class {turb_class}, {om * 30 / math.pi:.2f} rpm, "
                 f"scales {sc.name}, p = {radial_exponent:g}, seed {seed}", fontsize=10)
    fig.tight_layout()
    png_path = out / f"{basename}_spectra.png"
    fig.savefig(png_path, dpi=110)

    dvar = design_variance(model, tmax, dt)
    return {"csv": csv_path, "png": png_path, "sigma_point_m_s": sig,
            "design_std_m_s": math.sqrt(dvar),
            "realised_std_m_s": [float(v) for v in turb.std(axis=1)],
            "mean_m_s": [float(v) for v in sig_out.mean(axis=1)],
            "rotor_speed_rpm": om * 30 / math.pi, "f0_hz": f0, "scales": sc.name}

"""Time-domain realisation of blade-effective turbulence on m B helices (report
section 5.1.1, "Realisation algorithm", eqs. 5.47-5.51; variable speed eqs.
5.52-5.62; number of helices eq. 5.72).

Shinozuka's spectral representation by FFT: for the M_f - 1 positive frequencies
f_k = k / (N dt) (N = 2 M_f samples, eq. 5.47) the one-sided cross-spectral matrix
S(f_k) of the n = m B equally spaced helices (B real blades and (m - 1) B virtual
ones in between, :meth:`BladeEffectiveSpectra.matrix`) is factorised by Cholesky,
S = H H^* (eq. 5.47); each helix gets independent random phases phi_c,k uniform
in [0, 2 pi) (eq. 5.48, numpy ``Generator`` from the seed, drawn as one
(n, M_f - 1) array so the same seed gives bit-identical series); the harmonic
vector ::

    X_n(f_k) = sqrt(2 df) sum_c H_nc(f_k) exp(j phi_c,k),   X(0) = X(f_Nyquist) = 0

(eq. 5.49, rearranged two-sided) is inverse transformed (eqs. 5.50-5.51, a real
inverse FFT), so that u_n(t) = sum_k Re(X_n(f_k) exp(j 2 pi f_k t)).  The
realisation is periodic with period N dt, has zero mean over a period, and its
cross-covariances follow S: E[u_n(t + tau) u_l(t)] = sum_k df Re(S_nl e^{j w tau}).

Helix n (0-based) is the trajectory of azimuth Omega t + n 2 pi / (m B) at the
nominal speed Omega (eq. 5.77); the true blades are helices 0, m, 2m, ...

Variable rotor speed by time shift (eqs. 5.53-5.55, 5.62): with the azimuth
deviation dpsi(t) = integral of (omega - Omega) the blade value at t is the
realisation at t + dpsi/Omega (:func:`time_shifted_series`; band-limited
evaluation by FFT upsampling and linear interpolation).  The on-line scheme of
:mod:`.sampler` (eqs. 5.86-5.94) generalises it with interpolation between
helices.

m from eq. 5.72: m B >= 12 pi f_max / Omega = 360 f_max / N_rpm.

Long runs (a soak, a day of operation) are re-seeded every 10 minutes as IEC
practice treats wind in 10-minute series: :func:`synthesise_reseeded` joins
independent segment realisations with a variance-preserving cross-fade (not in
the report, which realises one record per run).

References: Shinozuka & Deodatis (1991), "Simulation of stochastic processes by
spectral representation", Appl. Mech. Rev. 44(4); Shinozuka & Jan (1972); Veers
(1988) SAND88-0152; report section 5.1.1.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wtsim.external.turbulence.spectra import BladeEffectiveSpectra

__all__ = ["HelixSet", "helix_multiple", "cholesky_factors", "synthesise_helices",
           "realisation_frequencies", "design_variance", "synthesise_reseeded",
           "time_shifted_series", "azimuth_time_shift"]


@dataclass(frozen=True)
class HelixSet:
    """Realised helix series.

    ``series``: (m B, N) turbulence [m/s] (helix n at azimuth offset n 2pi/(m B));
    ``dt_s`` sample step; ``omega_rad_s`` nominal rotor speed of the helices;
    ``n_blades`` B; ``m`` helix multiple; ``periodic``: the series repeat with
    period N dt (true for a Shinozuka realisation and TurbSim periodic files)."""

    series: np.ndarray
    dt_s: float
    omega_rad_s: float
    n_blades: int
    m: int
    periodic: bool = True
    seed: int | None = None

    @property
    def n_helix(self) -> int:
        return int(self.series.shape[0])

    @property
    def n_samples(self) -> int:
        return int(self.series.shape[1])

    @property
    def period_s(self) -> float:
        return self.n_samples * self.dt_s

    @property
    def time_s(self) -> np.ndarray:
        return np.arange(self.n_samples) * self.dt_s

    @property
    def blade_series(self) -> np.ndarray:
        """The true-blade helices 0, m, 2m, ...: shape (B, N)."""
        return self.series[:: self.m]


def helix_multiple(rotor_speed_rpm: float, f_max_hz: float = 0.2, n_blades: int = 3) -> int:
    """Smallest m with m B >= 360 f_max / N_rpm (eq. 5.72: sampling a fixed
    location every 2 pi / (m B Omega) s with a sixfold oversampling of f_max)."""
    if rotor_speed_rpm <= 0:
        raise ValueError("the helix scheme needs a positive nominal rotor speed")
    need = 360.0 * f_max_hz / rotor_speed_rpm
    return max(1, int(math.ceil(need / n_blades - 1e-9)))


def cholesky_factors(s: np.ndarray, rel_jitter: float = 1e-12) -> np.ndarray:
    """Lower Cholesky factors H of Hermitian positive (semi-)definite matrices
    S = H H^* (eq. 5.47), shape (nf, n, n).  A relative diagonal jitter
    rel_jitter * trace/n keeps numerically semi-definite matrices factorisable."""
    n = s.shape[-1]
    tr = np.real(np.trace(s, axis1=-2, axis2=-1)) / n
    eye = np.eye(n)[None, :, :]
    return np.linalg.cholesky(s + (rel_jitter * np.maximum(tr, 1e-300))[:, None, None] * eye)


def realisation_frequencies(duration_s: float, dt_s: float):
    """(N, f_k, df) of a realisation: N = ceil(duration/dt) samples (at least 4),
    the positive frequencies f_k = k df below Nyquist, df = 1/(N dt)."""
    if dt_s <= 0 or duration_s <= 0:
        raise ValueError("duration and time step must be > 0")
    N = max(int(math.ceil(duration_s / dt_s - 1e-9)), 4)
    df = 1.0 / (N * dt_s)
    return N, np.arange(1, (N - 1) // 2 + 1) * df, df


def design_variance(model: BladeEffectiveSpectra, duration_s: float, dt_s: float,
                    which: str = "blade") -> float:
    """Variance the realisation carries by design: sum_k S(f_k) df over its
    frequencies (a record of length T holds no energy below 1/T, as the 10-min
    mean removes it).  ``which``: "blade" (one blade-effective signal),
    "rotor" (the average of the B blades) or "point"."""
    _, f, df = realisation_frequencies(duration_s, dt_s)
    s = {"blade": model.auto_spectrum, "rotor": model.rotor_average_spectrum,
         "point": model.point_spectrum}[which](f)
    return float(np.sum(s) * df)


def _phase_realisation(h: np.ndarray, rng, N: int, df: float) -> np.ndarray:
    """One realisation (n, N) from the Cholesky factors ``h`` (nf, n, n) and random
    phases drawn from ``rng`` (eqs. 5.48-5.51)."""
    nf, n_h = h.shape[0], h.shape[1]
    phases = rng.uniform(0.0, 2.0 * np.pi, size=(n_h, nf))    # eq. 5.48
    e = np.exp(1j * phases).T                     # (nf, n)
    amp = np.einsum("kij,kj->ik", h, e) * math.sqrt(2.0 * df)    # (n, nf)
    X = np.zeros((n_h, N // 2 + 1), dtype=complex)
    X[:, 1: nf + 1] = amp * (N / 2.0)
    return np.fft.irfft(X, n=N, axis=1)


def synthesise_helices(model: BladeEffectiveSpectra, duration_s: float, dt_s: float,
                       seed: int | None, m: int = 1) -> HelixSet:
    """Realise m B helix series covering ``duration_s`` at step ``dt_s`` (eqs.
    5.47-5.51).  N = ceil(duration/dt) samples: with duration/dt integral the
    period equals the duration, so the mean over the run is exactly zero."""
    n_h = int(m) * model.n_blades
    N, f, df = realisation_frequencies(duration_s, dt_s)
    h = cholesky_factors(model.matrix(f, n_h))   # (nf, n, n) one-sided
    series = _phase_realisation(h, np.random.default_rng(seed), N, df)
    return HelixSet(np.ascontiguousarray(series), float(dt_s), model.rotor_speed_rad_s,
                    model.n_blades, int(m), True, seed)


def synthesise_reseeded(model: BladeEffectiveSpectra, duration_s: float, dt_s: float,
                        seed: int | None, m: int = 1, segment_s: float = 600.0,
                        fade_s: float = 10.0) -> HelixSet:
    """Helix series re-seeded every ``segment_s``: K = ceil(duration / segment)
    independent realisations of one segment each (segment 0 with ``seed``, segment
    k with the seed sequence (seed, k)), joined end to end, as a long run of
    IEC 10-minute series is.

    Each realisation is periodic with the segment length, so at a join both are
    defined across it; over ``fade_s`` centred on the join the series is
    cos(theta) u_k + sin(theta) u_k+1 with theta from 0 to pi/2.  The two are
    independent with the same cross-spectra, so the blend keeps every variance and
    cross-covariance of the helices (cos^2 + sin^2 = 1); the join from the last
    segment back to the first is blended the same way, so the whole record is
    periodic with period K x segment.  One Cholesky factorisation serves all
    segments (they share the spectra)."""
    if not segment_s > 0 or not fade_s >= 0:
        raise ValueError("the re-seeding segment must be > 0 s and its fade >= 0 s")
    n_h = int(m) * model.n_blades
    N, f, df = realisation_frequencies(segment_s, dt_s)
    k_seg = max(1, int(math.ceil(duration_s / (N * dt_s) - 1e-9)))
    if k_seg == 1:
        return synthesise_helices(model, segment_s, dt_s, seed, m)
    h = cholesky_factors(model.matrix(f, n_h))
    segs = [_phase_realisation(h, np.random.default_rng(seed if k == 0 else [seed or 0, k]), N, df)
            for k in range(k_seg)]
    series = np.concatenate(segs, axis=1)
    nb = min(int(round(0.5 * fade_s / dt_s)), N // 2)     # samples each side of a join
    if nb > 0:
        j = np.arange(-nb, nb)
        theta = 0.5 * np.pi * (j + nb + 0.5) / (2 * nb)        # 0 -> pi/2 across the fade
        c, s = np.cos(theta), np.sin(theta)
        for k in range(k_seg):
            a, b = segs[k], segs[(k + 1) % k_seg]
            idx = (j % N)                     # positions in either (periodic) segment
            blend = c * a[:, idx] + s * b[:, idx]
            cols = ((k + 1) * N + j) % (k_seg * N)
            series[:, cols] = blend
    return HelixSet(np.ascontiguousarray(series), float(dt_s), model.rotor_speed_rad_s,
                    model.n_blades, int(m), True, seed)


def azimuth_time_shift(azimuth_rad, time_s, omega_rad_s: float) -> np.ndarray:
    """Time shift (1/Omega) integral(delta omega) = (Psi(t) - Omega t)/Omega of
    eq. 5.55 from an unwrapped azimuth history."""
    return (np.asarray(azimuth_rad, float) - omega_rad_s * np.asarray(time_s, float)) / omega_rad_s


def time_shifted_series(series: np.ndarray, dt_s: float, shift_s, upsample: int = 8) -> np.ndarray:
    """Evaluate periodic realisations at p dt + shift_p (eqs. 5.55, 5.62).

    The realisation is a trigonometric polynomial; it is evaluated exactly on an
    ``upsample``-times finer grid (zero-padded FFT) and linearly interpolated
    (periodic) at the shifted instants.  ``series`` (n, N) or (N,); ``shift_s``
    broadcastable to the time axis."""
    x = np.atleast_2d(np.asarray(series, float))
    n, N = x.shape
    X = np.fft.rfft(x, axis=1)
    M = N * int(upsample)
    Xu = np.zeros((n, M // 2 + 1), dtype=complex)
    kk = N // 2
    Xu[:, : kk + 1] = X[:, : kk + 1]
    if N % 2 == 0:
        Xu[:, N // 2] *= 0.5          # split the Nyquist bin of the short series
    fine = np.fft.irfft(Xu, n=M, axis=1) * upsample
    t = (np.arange(N) * dt_s + np.broadcast_to(np.asarray(shift_s, float), (N,))) / (dt_s / upsample)
    i0 = np.floor(t).astype(np.int64)
    w = t - i0
    i0 %= M
    i1 = (i0 + 1) % M
    out = fine[:, i0] * (1.0 - w) + fine[:, i1] * w
    return out[0] if np.ndim(series) == 1 else out

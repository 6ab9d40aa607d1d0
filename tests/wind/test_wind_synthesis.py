"""Shinozuka realisation (eqs. 5.47-5.51), determinism, time shift (eq. 5.55),
helix multiple (eq. 5.72) and the on-line helix scheme (eqs. 5.86-5.94)."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal as sps

from wtsim.external.turbulence.sampler import (HelixSampler, helix_lookup, helix_modulo,
                                               helix_sample)
from wtsim.external.turbulence.spectra import BladeEffectiveSpectra, iec_sigma1, turbulence_scales
from wtsim.external.turbulence.synthesis import (HelixSet, cholesky_factors, design_variance,
                                                 helix_multiple, realisation_frequencies,
                                                 synthesise_helices, time_shifted_series)

OMEGA = 12.1 * math.pi / 30.0
F0 = OMEGA / (2 * math.pi)


@pytest.fixture(scope="module")
def model():
    return BladeEffectiveSpectra(iec_sigma1(16.0, "B"), 16.0, OMEGA, 1.5, 63.0,
                                 turbulence_scales("iec_ed3"))


def test_same_seed_identical_different_seed_different(model):
    a = synthesise_helices(model, 120.0, 0.02, 42, m=2).series
    b = synthesise_helices(model, 120.0, 0.02, 42, m=2).series
    c = synthesise_helices(model, 120.0, 0.02, 43, m=2).series
    assert a.shape == (6, 6000)
    assert np.array_equal(a, b)
    assert not np.allclose(a, c)
    assert np.corrcoef(a[0], c[0])[0, 1] < 0.5


def test_parseval_and_zero_mean(model):
    """First helix (first Cholesky row) carries exactly the design variance on the
    realisation's frequencies; every helix has zero mean over the period."""
    hs = synthesise_helices(model, 600.0, 0.02, 1, m=2)
    assert hs.period_s == pytest.approx(600.0)
    assert np.all(np.abs(hs.series.mean(axis=1)) < 1e-12)
    dv = design_variance(model, 600.0, 0.02)
    assert np.mean(hs.series[0] ** 2) == pytest.approx(dv, rel=1e-10)
    # the realisation covers frequencies 1/600 .. 25 Hz: less than the full integral
    assert dv < model.variance()
    N, f, df = realisation_frequencies(600.0, 0.02)
    assert (N, f.size, df) == (30000, 14999, pytest.approx(1 / 600))


def test_cholesky_reproduces_the_matrix(model):
    f = np.array([0.003, 0.05, F0, 1.0])
    s = model.matrix(f, 6)
    h = cholesky_factors(s)
    assert np.allclose(h @ np.conj(np.transpose(h, (0, 2, 1))), s, rtol=1e-9, atol=1e-9 * np.abs(s).max())
    assert np.allclose(np.triu(h[0], 1), 0)


def test_helix_multiple_eq_5_72():
    assert helix_multiple(12.0, 0.2, 3) == 2          # mB >= 6
    assert helix_multiple(12.1, 0.2, 3) == 2
    assert helix_multiple(6.0, 0.2, 3) == 4           # mB >= 12
    assert helix_multiple(30.0, 0.2, 3) == 1
    with pytest.raises(ValueError):
        helix_multiple(0.0)


def test_time_shifted_series_is_the_band_limited_shift():
    """Eq. 5.55: the realisation evaluated at p dt + shift (a trigonometric
    polynomial): exact for a sinusoid on the realisation grid."""
    N, dt = 1000, 0.02
    t = np.arange(N) * dt
    f1 = 7 / (N * dt)
    x = np.cos(2 * np.pi * f1 * t + 0.3)
    shift = 0.37 * np.sin(2 * np.pi * t / 5.0)
    y = time_shifted_series(x, dt, shift, upsample=16)
    assert np.max(np.abs(y - np.cos(2 * np.pi * f1 * (t + shift) + 0.3))) < 2e-5


def test_helix_modulo_table_eq_5_86():
    mb = 6
    for n in range(-2 * mb + 1, 3 * mb + 1):
        nm, k = helix_modulo(n, mb)
        expect = {-2: n + 2 * mb, -1: n + mb, 0: n, 1: n - mb, 2: n - 2 * mb}
        kk = -2 if n <= -mb else -1 if n <= 0 else 0 if n <= mb else 1 if n <= 2 * mb else 2
        assert (nm, k) == (expect[kk], kk), n
        assert 1 <= nm <= mb


def test_helix_lookup_encloses_the_target_and_maps_to_the_same_location():
    rng = np.random.default_rng(0)
    nb, m = 3, 2
    nh = nb * m
    spacing = 2 * math.pi / (nh * OMEGA)
    for _ in range(2000):
        tq = rng.uniform(0, 3000)
        psi_rot = rng.uniform(0, 2 * math.pi)          # wrapped, any speed history
        ix = int(rng.integers(0, 3))
        dt = rng.uniform(-1.5, 1.5)
        psi_x = psi_rot + ix * 2 * math.pi / nb
        n0, n1, t0, t1, w0, w1 = helix_lookup(tq, psi_x, ix, nb, m, OMEGA, dt)
        assert t1 <= tq - dt + 1e-9 <= t0 + 2e-9
        assert t0 - t1 == pytest.approx(spacing)
        assert -1e-9 <= w0 <= 1 + 1e-9 and w0 + w1 == pytest.approx(1.0)
        assert t0 - (tq - dt) < spacing + 1e-9             # always the nearest pair
        for n, tt in ((n0, t0), (n1, t1)):
            # helix n passes blade X's azimuth (mod 2 pi) at instant tt (eq. 5.77)
            d = (OMEGA * tt + (n - 1) * 2 * math.pi / nh - psi_x) / (2 * math.pi)
            assert abs(d - round(d)) < 1e-9


def test_helix_sample_interpolates_and_flags_outside_a_finite_record():
    h = np.arange(10.0)                                     # one helix, samples 0..9
    v, bad = helix_sample(h, 0, 1, 0.25, 0.1, 10, False)
    assert (v, bad) == (pytest.approx(2.5), False)
    assert helix_sample(h, 0, 1, -0.01, 0.1, 10, False)[1]
    assert helix_sample(h, 0, 1, 0.95, 0.1, 10, False)[1]
    assert helix_sample(h, 0, 1, 0.9, 0.1, 10, False) == (pytest.approx(9.0), False)
    v, bad = helix_sample(h, 0, 1, 0.95, 0.1, 10, True)     # periodic: 9 -> 0
    assert (v, bad) == (pytest.approx(4.5), False)


def test_constant_speed_aligned_flow_returns_the_blade_helices(model):
    hs = synthesise_helices(model, 60.0, 0.02, 5, m=2)
    t = hs.time_s
    u, nbad, _, _ = HelixSampler(hs).sample(t, np.mod(OMEGA * t, 2 * math.pi))
    assert nbad == 0
    assert np.max(np.abs(u - hs.blade_series)) < 1e-9


def test_oblique_ramp_is_delayed_exactly():
    """A linear ramp on all helices is reproduced exactly as s (t - dt_X)."""
    s, dt_h = 0.05, 0.02
    th = np.arange(20000) * dt_h
    hs = HelixSet(np.tile(s * th, (6, 1)), dt_h, OMEGA, 3, 2, periodic=False)
    dt_max, psi_obl = 0.9, 1.2
    t = 10.0 + np.arange(30000) * 0.01
    psi = np.mod(OMEGA * t * 1.07, 2 * math.pi)             # 7 % overspeed
    u, nbad, _, _ = HelixSampler(hs, dt_max, psi_obl).sample(t, psi)
    assert nbad == 0
    for ix in range(3):
        dtx = dt_max * np.cos(psi + ix * 2 * math.pi / 3 - psi_obl)
        assert np.max(np.abs(u[ix] - s * (t - dtx))) < 1e-9


def test_variable_speed_moves_the_1p_peak(model):
    """At a constant 10 % overspeed the helix scheme samples the field at the
    actual rotation: the single-blade spectrum peaks at 1.1 f0, not f0."""
    hs = synthesise_helices(model, 600.0, 0.02, 11, m=2)
    t = hs.time_s
    u, nbad, _, _ = HelixSampler(hs).sample(t, np.mod(1.1 * OMEGA * t, 2 * math.pi))
    assert nbad == 0
    f, s = sps.welch(u, fs=50.0, nperseg=8192, axis=1)
    band = (f > 0.12) & (f < 0.32)
    fpk = f[band][np.argmax(s.mean(axis=0)[band])]
    assert fpk == pytest.approx(1.1 * F0, abs=0.01)
    assert abs(fpk - F0) > 0.012


def test_reseeded_segments_are_independent_series_joined_without_loss_of_variance(model):
    """``reseed=``: segment 0 is the plain realisation of its seed away from the joins,
    later segments are new realisations, and the cross-fade keeps the variance at a join
    (ensemble over seeds at the join instant against the design variance)."""
    from wtsim.external.turbulence.synthesis import synthesise_reseeded
    seg, dt, n = 120.0, 0.02, 6000
    hs = synthesise_reseeded(model, 3 * seg, dt, 5, m=2, segment_s=seg, fade_s=10.0)
    assert hs.series.shape == (6, 3 * n) and hs.periodic and hs.period_s == pytest.approx(3 * seg)
    plain = synthesise_helices(model, seg, dt, 5, m=2).series
    inner = slice(260, n - 260)                        # outside the 10 s fades
    assert np.array_equal(hs.series[:, inner], plain[:, inner])
    assert not np.allclose(hs.series[:, n:2 * n][:, inner], plain[:, inner])
    assert abs(np.corrcoef(hs.series[0, inner], hs.series[0, n + 260: 2 * n - 260])[0, 1]) < 0.5
    # no jump at a join: the largest step there is of the size of the steps elsewhere
    d = np.abs(np.diff(hs.series, axis=1))
    assert d[:, n - 5: n + 5].max() < 3.0 * d[:, inner].max()
    # ensemble variance at the join (mid-fade) equals the design variance of one segment
    at_join = np.array([synthesise_reseeded(model, 2 * seg, dt, s, m=2, segment_s=seg).series[0, n]
                        for s in range(60)])
    dv = design_variance(model, seg, dt)
    assert np.mean(at_join ** 2) == pytest.approx(dv, rel=0.4)
    away = np.array([synthesise_helices(model, seg, dt, s, m=2).series[0, n // 2] for s in range(60)])
    assert np.mean(at_join ** 2) / np.mean(away ** 2) == pytest.approx(1.0, rel=0.5)


def test_reseed_option_in_the_wind_grammar():
    from wtsim.errors import ConfigError
    from wtsim.external.wind_spec import parse_turbulent
    assert parse_turbulent("turbulent:12,B,reseed=600")["reseed"] == 600.0
    assert parse_turbulent("turbulent:12,B")["reseed"] is None
    for bad in ("turbulent:12,B,reseed=5", "turbulent:12,B,reseed=nan", "turbulent:12,B,reseed=1e9"):
        with pytest.raises(ConfigError, match="reseed"):
            parse_turbulent(bad)

"""Blade-effective wind (external block WIN, report section 5.1): rotationally
sampled turbulence per blade with shear, tower shadow and yaw/tilt components.

Per blade X (azimuth Psi_X = Psi + (X - 1) 2 pi/3) at time t, with the mean wind
U(t), direction phi_yw(t), shear exponent alpha(t) and linear shears from a
breakpoint table (steady, or an IEC event of :mod:`.turbulence.iec_events`)::

    dt_X   = dt_max cos(Psi_X - Psi_obl)                         oblique delay (eq. 5.71)
    u~_X   = helix interpolation of the turbulence at t - dt_X   (eqs. 5.86-5.94)
    U_X    = U(t - dt_X)                                         (Taylor, the mean too)
    axial  = cos phi_yw cos phi_tl (U_X + u~_X) + du_shr,X + du_tow,X   (eqs. 5.64-5.66)
    tang.  = U (sin phi_yw cos Psi_X - cos phi_yw sin phi_tl sin Psi_X) (eq. 5.75)

``blade_wind_speed_m_s`` is the blade-effective wind along the shaft axis
(turbulence weighted over the span with r^p, eq. 5.36; shear and tower shadow at
2/3 R); ``blade_tangential_wind_m_s`` the in-plane component along the blade
motion; ``hub_wind_speed_m_s`` the rotor-effective horizontal speed
U(t) + mean_X u~_X (for the sensors and the rotor-effective aerodynamics);
``wind_direction_rad`` the mean wind direction (InflowWind sign; the nacelle is
assumed at yaw 0, so it is the yaw error).  ``wind_extrapolation_flag`` is 1 when
the helix interpolation would have extrapolated (never for a periodic
realisation; see :mod:`.turbulence.sampler`).  Beyond the realisation period
(tmax) the turbulence repeats periodically.

Frames and signs: :mod:`.turbulence.periodic`.  Inputs: the rotor azimuth of blade
1 (0 = up, any wrapping); the on-line scheme derives the speed deviation from the
azimuth (dpsi = Psi - Omega t, eq. 5.88), so ``rotor_speed_rad_s`` is accepted for
the wiring but enters no equation.

Factories: :meth:`BladeEffectiveWind.from_spec` (synthetic turbulence, IEC class,
seed) and :meth:`BladeEffectiveWind.from_bts` (TurbSim full field).  The helix
series are packed into the parameter vector.

References: report section 5.1; see the modules of :mod:`wtsim.external.turbulence`.
"""
from __future__ import annotations

import math
import time as _time

import numpy as np
from numba import njit
from pydantic import Field, model_validator

from wtsim.errors import ConfigError
from wtsim.external.turbulence.periodic import (oblique_delay_parameters, rotor_geometry,
                                                rotor_point_position, shear_variation,
                                                tangential_component, tower_shadow_variation)
from wtsim.external.turbulence.sampler import blade_turbulence
from wtsim.external.turbulence.spectra import (BladeEffectiveSpectra, iec_sigma1,
                                               turbulence_scales)
from wtsim.external.turbulence.synthesis import (helix_multiple, synthesise_helices,
                                                 synthesise_reseeded)
from wtsim.sim.block import Block, Params, Signal

__all__ = ["BladeWindParams", "BladeEffectiveWind", "blade_wind_output", "bench_synthesis",
           "bench_sampling"]

_HDR = 20
_TWO_PI = 2.0 * math.pi


class BladeWindParams(Params):
    rotor_radius_m: float = Field(gt=0, le=300)
    hub_height_m: float = Field(gt=0, le=500)
    hub_x_m: float = Field(ge=-50, le=50, description="rotor apex along the nacelle x from the tower axis [m]")
    hub_dz_m: float = Field(ge=-20, le=50, description="rotor apex above the tower top [m]")
    precone_rad: float = Field(ge=-0.5, le=0.5)
    tilt_up_rad: float = Field(ge=-0.5, le=0.5, description="hub-up shaft tilt [rad]")
    tower_diameter_m: float = Field(ge=0, le=30, description="0 disables the tower shadow")
    induction_factor: float = Field(default=0.0, ge=0, lt=0.6,
                                    description="axial induction at 2/3 R for U_turb (eq. 5.69)")
    time_s: tuple[float, ...]
    speed_m_s: tuple[float, ...]
    direction_rad: tuple[float, ...]
    shear_exp: tuple[float, ...]
    vertical_linear_shear: tuple[float, ...]
    horizontal_linear_shear: tuple[float, ...]
    helices: np.ndarray | None = None
    helix_dt_s: float = Field(default=0.02, gt=0)
    helix_omega_rad_s: float = Field(default=1.0, gt=0)
    helix_m: int = Field(default=1, ge=1, le=20)
    helix_periodic: bool = True
    info: dict = Field(default_factory=dict)

    @model_validator(mode="after")
    def _check(self):
        n = len(self.time_s)
        cols = (self.speed_m_s, self.direction_rad, self.shear_exp, self.vertical_linear_shear,
                self.horizontal_linear_shear)
        if n < 1 or any(len(c) != n for c in cols):
            raise ValueError("the mean-wind table columns must have equal, non-zero length")
        if any(b <= a for a, b in zip(self.time_s, self.time_s[1:])):
            raise ValueError("table times must increase")
        if any(v < 0 or v > 100 for v in self.speed_m_s):
            raise ValueError("wind speeds must lie in 0..100 m/s")
        if self.helices is not None:
            h = self.helices
            if h.ndim != 2 or h.shape[0] != 3 * self.helix_m or h.shape[1] < 2:
                raise ValueError(f"helices must have shape (3 m, N) = ({3 * self.helix_m}, N), "
                                 f"got {h.shape}")
            if not np.all(np.isfinite(h)):
                raise ValueError("helix series must be finite")
        return self


@njit(cache=True)
def blade_wind_output(t, x, u, y, p):
    psi = u[0]
    m = int(p[1])
    om = p[3]
    dth = p[4]
    ns = int(p[5])
    per = p[6] > 0.5
    turb = p[7] > 0.5
    rs, zhub, beta, tilt = p[8], p[9], p[10], p[11]
    hubx, hubdz, dtow, ind, diam = p[12], p[13], p[14], p[15], p[16]
    n = int(p[17])
    tb = _HDR
    ts = p[tb:tb + n]
    sp = p[tb + n:tb + 2 * n]
    U = np.interp(t, ts, sp)
    yaw = np.interp(t, ts, p[tb + 2 * n:tb + 3 * n])
    alpha = np.interp(t, ts, p[tb + 3 * n:tb + 4 * n])
    lv = np.interp(t, ts, p[tb + 4 * n:tb + 5 * n])
    lh = np.interp(t, ts, p[tb + 5 * n:tb + 6 * n])
    hoff = tb + 6 * n
    cax = math.cos(yaw) * math.cos(tilt)
    dtmax, psiobl = oblique_delay_parameters(U, yaw, tilt, rs, ind)
    flag = 0.0
    tsum = 0.0
    for ix in range(3):
        psx = psi + ix * _TWO_PI / 3.0
        dt = dtmax * math.cos(psx - psiobl)
        ut = 0.0
        if turb:
            ut, bad = blade_turbulence(t, psx, ix, 3, m, om, dt, p, hoff, dth, ns, per)
            if bad:
                flag = 1.0
        ux = np.interp(t - dt, ts, sp) if n > 1 else U
        X, Y, Z = rotor_point_position(rs, psx, beta, tilt, hubx, hubdz, yaw)
        ushr = shear_variation(cax * ux, zhub + Z - hubdz, zhub, alpha, lv, lh, Y, diam)
        utow = tower_shadow_variation(cax * ux + ushr, X, Y, -Z, dtow)
        y[ix] = cax * (ux + ut) + ushr + utow
        y[3 + ix] = tangential_component(psx, U, yaw, tilt)
        tsum += ut
    y[6] = U + tsum / 3.0
    y[7] = yaw
    y[8] = flag


def _table_from(mean_m_s, yaw_error_rad, shear_exp, event):
    if event is None:
        return dict(time_s=(0.0,), speed_m_s=(float(mean_m_s),), direction_rad=(float(yaw_error_rad),),
                    shear_exp=(float(shear_exp),), vertical_linear_shear=(0.0,),
                    horizontal_linear_shear=(0.0,))
    f = lambda a: tuple(float(v) for v in np.asarray(a, float))  # noqa: E731
    return dict(time_s=f(event.time_s), speed_m_s=f(event.speed_m_s),
                direction_rad=f(np.asarray(event.direction_rad) + yaw_error_rad),
                shear_exp=f(event.shear_exp), vertical_linear_shear=f(event.vertical_linear_shear),
                horizontal_linear_shear=f(event.horizontal_linear_shear))


def _geometry_fields(turbine):
    g = rotor_geometry(turbine)
    if g.n_blades != 3:
        raise ConfigError(None, "n_blades", f"the blade-effective wind block needs 3 blades, "
                          f"got {g.n_blades}")
    return g, dict(rotor_radius_m=g.rotor_radius_m, hub_height_m=g.hub_height_m, hub_x_m=g.hub_x_m,
                   hub_dz_m=g.hub_dz_m, precone_rad=g.precone_rad, tilt_up_rad=g.tilt_up_rad)


def _nominal_speed(mean_m_s, rpm, rotor_speed):
    """The helices' nominal rotor speed [rad/s]: ``rpm``, else ``rotor_speed(mean_m_s)``."""
    if rpm is None:
        if rotor_speed is None:
            raise ConfigError(None, "rpm", "rotational sampling needs a nominal rotor speed: give rpm, or "
                              "rotor_speed (the steady operating schedule, mean wind -> rad/s)")
        om = rotor_speed(mean_m_s)
    else:
        om = float(rpm) * math.pi / 30.0
    if not om > 0.05:
        raise ConfigError(None, "rpm", f"rotational sampling needs a nominal rotor speed above "
                          f"0.5 rpm, got {om * 30 / math.pi:.3g} rpm")
    return om


class BladeEffectiveWind(Block):
    """Blade-effective wind speeds of the three blades (report section 5.1)."""

    inputs = (
        Signal("rotor_azimuth_rad", "rad", 1, "azimuth of blade 1 (0 = up)"),
        Signal("rotor_speed_rad_s", "rad/s", 1, "rotor speed (wiring only; see docstring)"),
    )
    outputs = (
        Signal("blade_wind_speed_m_s", "m/s", 3, "blade-effective axial wind per blade"),
        Signal("blade_tangential_wind_m_s", "m/s", 3, "tangential mean-wind component per blade"),
        Signal("hub_wind_speed_m_s", "m/s", 1, "rotor-effective horizontal wind speed"),
        Signal("wind_direction_rad", "rad", 1, "wind direction (yaw error, nacelle at 0)"),
        Signal("wind_extrapolation_flag", "-", 1, "1 when the helix interpolation extrapolated"),
    )
    feedthrough = frozenset({"rotor_azimuth_rad"})
    Params = BladeWindParams
    output_kernel = blade_wind_output

    def pack_params(self) -> np.ndarray:
        p = self.params
        hdr = np.zeros(_HDR)
        h = p.helices
        hdr[0] = 3
        hdr[1] = p.helix_m
        hdr[2] = 3 * p.helix_m
        hdr[3] = p.helix_omega_rad_s
        hdr[4] = p.helix_dt_s
        hdr[5] = 0 if h is None else h.shape[1]
        hdr[6] = 1.0 if p.helix_periodic else 0.0
        hdr[7] = 0.0 if h is None else 1.0
        hdr[8] = 2.0 / 3.0 * p.rotor_radius_m
        hdr[9] = p.hub_height_m
        hdr[10] = p.precone_rad
        hdr[11] = p.tilt_up_rad
        hdr[12] = p.hub_x_m
        hdr[13] = p.hub_dz_m
        hdr[14] = p.tower_diameter_m
        hdr[15] = p.induction_factor
        hdr[16] = 2.0 * p.rotor_radius_m
        hdr[17] = len(p.time_s)
        tab = np.concatenate([p.time_s, p.speed_m_s, p.direction_rad, p.shear_exp,
                              p.vertical_linear_shear, p.horizontal_linear_shear])
        parts = [hdr, tab]
        if h is not None:
            parts.append(np.ascontiguousarray(h, dtype=np.float64).ravel())
        return np.concatenate(parts).astype(np.float64)

    # ------------------------------------------------------------ factories
    @classmethod
    def from_spec(cls, turbine, mean_m_s: float, turb_class="B", seed: int | None = 1,
                  tmax: float = 600.0, dt: float = 0.02, shear_exp: float = 0.2,
                  yaw_error_rad: float = 0.0, *, rpm: float | None = None, rotor_speed=None,
                  scales: str = "iec_ed3", turbulence_model: str = "NTM", edition: int = 3,
                  turbine_class: str = "I", sigma_m_s: float | None = None,
                  radial_exponent: float = 1.0, n_elements: int = 10, n_modes: int = 30,
                  m: int | None = None, f_max_hz: float = 0.2, tower_shadow: bool = True,
                  induction_factor: float = 0.0, event=None, name: str = "wind",
                  rate: int = 1, reseed_s: float | None = None) -> "BladeEffectiveWind":
        """Synthetic blade-effective turbulence (Shinozuka, seeded) on m B helices.

        ``turb_class``: IEC category (A+/A/B/C), a turbulence intensity, or None /
        "none" for no turbulence; sigma by ``turbulence_model`` (NTM/ETM/EWM) and
        ``edition`` unless ``sigma_m_s`` is given.  ``scales``: "report",
        "iec_ed2" or "iec_ed3".  ``rpm``: nominal rotor speed of the helices; without it
        ``rotor_speed(mean_m_s)`` [rad/s], ``rotor_speed`` a callable mean wind [m/s] -> rotor
        speed (the caller's steady operating schedule; one of the two is needed for
        turbulence).  ``m``: helix
        multiple (default eq. 5.72 with ``f_max_hz``).  ``tmax``/``dt``: length and
        step of the realisation (its period).  ``event``: a
        :class:`~wtsim.external.turbulence.iec_events.WindEvent` replacing the
        steady mean-wind table (``yaw_error_rad`` is added to its direction).
        ``reseed_s``: a new seed every ``reseed_s`` seconds (independent segments
        cross-faded, :func:`~wtsim.external.turbulence.synthesis.synthesise_reseeded`)."""
        g, geo = _geometry_fields(turbine)
        info = {"source": "synthetic", "seed": seed, "mean_m_s": float(mean_m_s)}
        helices = None
        kw = {}
        no_turb = turb_class is None or str(turb_class).lower() in ("none", "off", "0")
        if not no_turb:
            om = _nominal_speed(mean_m_s, rpm, rotor_speed)
            sig = float(sigma_m_s) if sigma_m_s is not None else iec_sigma1(
                mean_m_s, turb_class, turbulence_model, edition, turbine_class)
            sc = turbulence_scales(scales, g.hub_height_m)
            model = BladeEffectiveSpectra(sig, mean_m_s, om, g.hub_radius_m, g.rotor_radius_m, sc,
                                          3, n_elements, radial_exponent, n_modes)
            mm = int(m) if m is not None else helix_multiple(om * 30 / math.pi, f_max_hz, 3)
            hs = (synthesise_helices(model, tmax, dt, seed, mm) if reseed_s is None else
                  synthesise_reseeded(model, tmax, dt, seed, mm, segment_s=reseed_s))
            helices = hs.series
            kw = dict(helix_dt_s=hs.dt_s, helix_omega_rad_s=om, helix_m=mm, helix_periodic=True)
            info.update(sigma_m_s=sig, scales=sc.name, radial_exponent=float(radial_exponent),
                        rpm=om * 30 / math.pi, m=mm, turb_class=str(turb_class))
        params = BladeWindParams(
            **geo, tower_diameter_m=g.tower_diameter_m if tower_shadow else 0.0,
            induction_factor=induction_factor, **_table_from(mean_m_s, yaw_error_rad, shear_exp, event),
            helices=helices, info=info, **kw)
        blk = cls(name, params, rate)
        if helices is not None:
            object.__setattr__(blk, "design", model)
            object.__setattr__(blk, "helix_set", hs)
        return blk

    @classmethod
    def from_bts(cls, turbine, path, *, rpm: float | None = None, rotor_speed=None, m: int | None = None,
                 radial_exponent: float = 1.0, n_elements: int = 10, yaw_error_rad: float = 0.0,
                 shear_exp: float = 0.0, tower_shadow: bool = True, f_max_hz: float = 0.2,
                 induction_factor: float = 0.0, name: str = "wind",
                 rate: int = 1) -> "BladeEffectiveWind":
        """Blade-effective wind from a TurbSim ``.bts`` full field: m B helices
        sampled at the nominal rotor speed (the field's shear is in them, so
        ``shear_exp`` defaults to 0), mean = the file's hub speed; ``rpm`` / ``rotor_speed``: as
        :meth:`from_spec`."""
        from wtsim.external.turbulence.bts import bts_helices, read_bts
        g, geo = _geometry_fields(turbine)
        field = read_bts(path)
        u0 = field.hub_speed_m_s if field.hub_speed_m_s > 0 else field.mean_hub_speed()
        om = _nominal_speed(u0, rpm, rotor_speed)
        mm = int(m) if m is not None else helix_multiple(om * 30 / math.pi, f_max_hz, 3)
        hs, u0, nout = bts_helices(field, om, g.hub_radius_m, g.rotor_radius_m, 3, mm, n_elements,
                                   radial_exponent, g.hub_height_m, u0)
        if nout:
            raise ConfigError(path, None, f"the rotor (radius {g.rotor_radius_m} m at hub height "
                              f"{g.hub_height_m:.1f} m) extends beyond the .bts grid "
                              f"(y {field.y_m[0]:.1f}..{field.y_m[-1]:.1f} m, "
                              f"z {field.z_m[0]:.1f}..{field.z_m[-1]:.1f} m)")
        params = BladeWindParams(
            **geo, tower_diameter_m=g.tower_diameter_m if tower_shadow else 0.0,
            induction_factor=induction_factor, **_table_from(u0, yaw_error_rad, shear_exp, None),
            helices=hs.series, helix_dt_s=hs.dt_s, helix_omega_rad_s=om, helix_m=mm,
            helix_periodic=hs.periodic,
            info={"source": str(path), "mean_m_s": u0, "rpm": om * 30 / math.pi, "m": mm,
                  "radial_exponent": float(radial_exponent)})
        blk = cls(name, params, rate)
        object.__setattr__(blk, "helix_set", hs)
        return blk

    # -------------------------------------------------------------- helpers
    def evaluate(self, time_s, azimuth_rad) -> dict:
        """Off-line evaluation of the outputs for time and azimuth histories
        (Python loop over the compiled kernel): dict of arrays."""
        p = self.pack_params()
        t = np.asarray(time_s, float)
        psi = np.broadcast_to(np.asarray(azimuth_rad, float), t.shape)
        y = _evaluate(t, np.ascontiguousarray(psi), p)
        return {"blade_wind_speed_m_s": y[:, 0:3], "blade_tangential_wind_m_s": y[:, 3:6],
                "hub_wind_speed_m_s": y[:, 6], "wind_direction_rad": y[:, 7],
                "wind_extrapolation_flag": y[:, 8]}


@njit(cache=True)
def _evaluate(t, psi, p):
    out = np.zeros((t.shape[0], 9))
    x = np.zeros(1)
    u = np.zeros(2)
    y = np.zeros(9)
    for k in range(t.shape[0]):
        u[0] = psi[k]
        blade_wind_output(t[k], x, u, y, p)
        out[k, :] = y
    return out


@njit(cache=True)
def _bench_loop(n, dt, omega, p):
    x = np.zeros(1)
    u = np.zeros(2)
    y = np.zeros(9)
    acc = 0.0
    for k in range(n):
        t = k * dt
        u[0] = (omega * t) % (2.0 * math.pi)
        u[1] = omega
        blade_wind_output(t, x, u, y, p)
        acc += y[0]
    return acc


def bench_synthesis(turbine, tmax: float = 600.0, dt: float = 0.02, mean_m_s: float = 16.0,
                    rpm: float = 12.1, m: int = 2) -> dict:
    """Time the design spectra and the Shinozuka synthesis of m B helices for ``turbine``'s
    rotor (10 min at 50 Hz for 6 helices by default; target < 2 s)."""
    g = rotor_geometry(turbine)
    t0 = _time.perf_counter()
    model = BladeEffectiveSpectra(iec_sigma1(mean_m_s, "B"), mean_m_s, rpm * math.pi / 30,
                                  g.hub_radius_m, g.rotor_radius_m,
                                  turbulence_scales("iec_ed3", g.hub_height_m))
    t1 = _time.perf_counter()
    hs = synthesise_helices(model, tmax, dt, 1, m)
    t2 = _time.perf_counter()
    return {"helices": hs.n_helix, "samples": hs.n_samples, "design_s": round(t1 - t0, 4),
            "synthesis_s": round(t2 - t1, 4), "total_s": round(t2 - t0, 4), "target_s": 2.0}


def bench_sampling(turbine, n_steps: int = 200_000) -> dict:
    """Time the block's on-line output for ``turbine`` (turbulence by helix interpolation for 3
    blades at 20 deg yaw, shear, tower shadow, tangential) per step (target <= 5 us)."""
    blk = BladeEffectiveWind.from_spec(turbine, 16.0, "B", 1, 120.0, 0.02, 0.2, math.radians(20.0),
                                       rpm=12.1)
    p = blk.pack_params()
    om = 12.1 * math.pi / 30 * 1.03       # off-nominal speed: the helix scheme interpolates
    _bench_loop(10, 0.01, om, p)          # compile / load
    t0 = _time.perf_counter()
    _bench_loop(int(n_steps), 0.01, om, p)
    wall = _time.perf_counter() - t0
    return {"steps": int(n_steps), "us_per_step": round(1e6 * wall / n_steps, 3), "target_us": 5.0}

"""TurbSim full-field (``.bts``) input reduced to blade-effective wind speeds
(beyond the report: lets users reuse their wind files; report section 5.1 for the
reduction).

Reading: ``openfast_io.turbsim_file.TurbSimFile`` (the weio reader) decodes the
documented layout (little-endian: int16 ID (7 normal, 8 periodic); int32 nz, ny,
nTwr, nt; float32 dz, dy, dt, uHub, zHub, zBottom; float32 3 x (scale, offset);
int32 nChar; ASCII info; then per time step int16 3 x ny x nz, component fastest,
followed by the tower points; decoded as (int - offset)/scale; y centred on 0,
z = zBottom + k dz).  Only the longitudinal component is kept.

Reduction: a blade element at radius r_j of a blade at azimuth Psi is at
y = -r_j sin Psi (InflowWind y, to the left looking downwind), z = z_hub + r_j cos Psi
in the plane perpendicular to the mean wind (the helix picture of section 5.1:
tilt, cone and yaw enter through the on-line oblique-inflow delay of
:mod:`.sampler`, not through the sampling positions).  The field is bilinearly
interpolated in (y, z) at the file's time samples (Taylor's frozen turbulence
with the rotor plane at the grid plane: rotor time t = field time t), and the
element values are averaged with the same radial weights r^p / sum r^p as the
spectral design (eq. 5.36) -- whose spectrum is then exactly eq. 5.36 of the
field's element spectra.

:func:`bts_helices` samples m B helices at the nominal rotor speed, so that the
block can use the same on-line helix scheme (variable speed, oblique inflow) as
for synthetic turbulence; :func:`sample_rotor` samples an arbitrary azimuth
history directly (off-line analysis and tests).  Points outside the grid are
clamped to its edge and counted.

References: TurbSim user's guide (Jonkman 2009, NREL/TP-500-46198) appendix on
the binary format; openfast_toolbox / openfast_io ``turbsim_file.py``; OpenFAST
InflowWind ``InflowWind_IO.f90`` (full-field reading).
"""
from __future__ import annotations

import math
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numba import njit

from wtsim.errors import ConfigError
from wtsim.external.turbulence.spectra import element_radii
from wtsim.external.turbulence.synthesis import HelixSet

__all__ = ["FullField", "read_bts", "field_value", "sample_rotor", "bts_helices"]


@dataclass(frozen=True)
class FullField:
    """Longitudinal full field ``u`` (nt, ny, nz) [m/s] on y (ny,), z (nz,) [m]
    and time step ``dt_s``; header hub height and speed; ``periodic`` (ID 8)."""

    u: np.ndarray
    y_m: np.ndarray
    z_m: np.ndarray
    dt_s: float
    hub_height_m: float
    hub_speed_m_s: float
    periodic: bool
    info: str = ""

    @property
    def n_times(self) -> int:
        return int(self.u.shape[0])

    @property
    def time_s(self) -> np.ndarray:
        return np.arange(self.n_times) * self.dt_s

    def mean_hub_speed(self) -> float:
        """Mean of u at the grid point nearest the hub."""
        iy = int(np.argmin(np.abs(self.y_m)))
        iz = int(np.argmin(np.abs(self.z_m - self.hub_height_m)))
        return float(np.mean(self.u[:, iy, iz]))


def read_bts(path: str | Path) -> FullField:
    """Read a TurbSim ``.bts`` file (openfast_io's reader)."""
    p = Path(path)
    if not p.is_file():
        raise ConfigError(p, None, "TurbSim full-field file not found")
    _check_bts_header(p)
    from openfast_io.turbsim_file import TurbSimFile
    try:
        ts = TurbSimFile(str(p))
    except Exception as e:  # the reader raises bare exceptions on bad files
        raise ConfigError(p, None, f"cannot read the .bts file: {type(e).__name__}: {e}") from None
    u = np.ascontiguousarray(np.asarray(ts["u"][0], dtype=np.float64))   # (nt, ny, nz)
    if u.ndim != 3 or min(u.shape) < 2:
        raise ConfigError(p, None, f"full field must have >= 2 points per axis, got {u.shape}")
    if not np.all(np.isfinite(u)):
        raise ConfigError(p, "u", f"expected finite wind speeds; got {np.count_nonzero(~np.isfinite(u))} NaN/inf")
    dt = float(ts["dt"])
    if not dt > 0:
        raise ConfigError(p, "dt", f"time step must be > 0, got {dt}")
    return FullField(u, np.asarray(ts["y"], float), np.asarray(ts["z"], float), dt,
                     float(ts["zRef"]), float(ts["uRef"]), int(ts["ID"]) == 8,
                     str(ts.get("info", "")))


_BTS_HEAD = struct.Struct("<h4l6f6fl")


def _check_bts_header(p: Path) -> None:
    """The header of a ``.bts`` file read before the field: identifier, counts, steps and
    scales finite and sensible, and the file as long as the counts say (a broken header
    would otherwise ask for terabytes)."""
    size = p.stat().st_size
    if size < _BTS_HEAD.size:
        raise ConfigError(p, None, f"cannot read the .bts file: expected at least its {_BTS_HEAD.size}-byte header; "
                          f"got {size} bytes")
    with open(p, "rb") as f:
        h = _BTS_HEAD.unpack(f.read(_BTS_HEAD.size))
    ident, nz, ny, ntwr, nt = h[:5]
    dz, dy, dt, uhub, zhub, zbot = h[5:11]
    scales, nchar = h[11:17], h[17]
    if ident not in (7, 8):
        raise ConfigError(p, "ID", f"expected 7 or 8 (a TurbSim full field); got {ident}")
    for key, v, lo in (("NumGrid_Z", nz, 2), ("NumGrid_Y", ny, 2), ("NumTwr", ntwr, 0), ("NumSteps", nt, 2),
                       ("nChar", nchar, 0)):
        if v < lo:
            raise ConfigError(p, key, f"expected a count >= {lo}; got {v}")
    for key, v in (("dz", dz), ("dy", dy), ("dt", dt)):
        if not (math.isfinite(v) and v > 0):
            raise ConfigError(p, key, f"expected a finite step > 0; got {v!r}")
    for key, v in (("HubSpeed", uhub), ("HubHeight", zhub), ("Zbottom", zbot)):
        if not math.isfinite(v):
            raise ConfigError(p, key, f"expected a finite number; got {v!r}")
    if not all(math.isfinite(v) for v in scales) or 0.0 in scales[0::2]:
        raise ConfigError(p, "scale", f"expected finite scales (non-zero) and offsets; got {scales}")
    need = _BTS_HEAD.size + nchar + nt * (3 * ny * nz + 3 * ntwr) * 2
    if size < need:
        raise ConfigError(p, None, f"expected {need} bytes for {nt} steps of {ny} x {nz} points; got {size} "
                          "(truncated?)")


@njit(cache=True)
def field_value(u, it, y0, dy, ny, z0, dz, nz, y, z):
    """Bilinear value of u[it] at (y, z); returns (value, outside)."""
    fy = (y - y0) / dy
    fz = (z - z0) / dz
    out = False
    if fy < 0.0:
        fy, out = 0.0, True
    elif fy > ny - 1:
        fy, out = float(ny - 1), True
    if fz < 0.0:
        fz, out = 0.0, True
    elif fz > nz - 1:
        fz, out = float(nz - 1), True
    iy = min(int(fy), ny - 2)
    iz = min(int(fz), nz - 2)
    wy = fy - iy
    wz = fz - iz
    v = ((1 - wy) * (1 - wz) * u[it, iy, iz] + wy * (1 - wz) * u[it, iy + 1, iz]
         + (1 - wy) * wz * u[it, iy, iz + 1] + wy * wz * u[it, iy + 1, iz + 1])
    return v, out


@njit(cache=True)
def _rotor_samples(u, y0, dy, z0, dz, z_hub, psi, radii, weights):
    """psi (nb, nt): blade azimuths at the field samples -> weighted element
    averages (nb, nt) and the number of clamped element samples."""
    nb, nt = psi.shape
    ny, nz = u.shape[1], u.shape[2]
    out = np.zeros((nb, nt))
    nout = 0
    for b in range(nb):
        for k in range(nt):
            s, c = math.sin(psi[b, k]), math.cos(psi[b, k])
            acc = 0.0
            for j in range(radii.shape[0]):
                v, o = field_value(u, k, y0, dy, ny, z0, dz, nz, -radii[j] * s,
                                   z_hub + radii[j] * c)
                if o:
                    nout += 1
                acc += weights[j] * v
            out[b, k] = acc
    return out, nout


def _weights(radii: np.ndarray, radial_exponent: float) -> np.ndarray:
    w = radii ** float(radial_exponent)
    return w / w.sum()


def sample_rotor(field: FullField, azimuth_rad, hub_radius_m: float, tip_radius_m: float,
                 n_blades: int = 3, n_elements: int = 10, radial_exponent: float = 1.0,
                 hub_height_m: float | None = None):
    """Blade-effective signals (B, nt) for the rotor-azimuth history at the field's
    time samples (array of length nt, blade 1 azimuth), and the count of clamped
    element samples."""
    psi = np.asarray(azimuth_rad, float)
    if psi.shape != (field.n_times,):
        raise ValueError("azimuth history must have one value per field time step")
    r = element_radii(hub_radius_m, tip_radius_m, n_elements)
    off = 2 * np.pi * np.arange(n_blades)[:, None] / n_blades
    zh = field.hub_height_m if hub_height_m is None else float(hub_height_m)
    return _rotor_samples(field.u, float(field.y_m[0]), float(field.y_m[1] - field.y_m[0]),
                          float(field.z_m[0]), float(field.z_m[1] - field.z_m[0]), zh,
                          np.ascontiguousarray(psi[None, :] + off), r, _weights(r, radial_exponent))


def bts_helices(field: FullField, rotor_speed_rad_s: float, hub_radius_m: float,
                tip_radius_m: float, n_blades: int = 3, m: int = 1, n_elements: int = 10,
                radial_exponent: float = 1.0, hub_height_m: float | None = None,
                mean_m_s: float | None = None):
    """m B helices sampled from the field at the nominal rotor speed (helix n at
    azimuth Omega t + n 2 pi/(m B)), minus the mean wind speed (header hub speed
    unless given): returns (HelixSet, mean_m_s, clamped_count)."""
    if rotor_speed_rad_s <= 0:
        raise ValueError("the helix scheme needs a positive nominal rotor speed")
    nh = int(m) * int(n_blades)
    t = field.time_s
    r = element_radii(hub_radius_m, tip_radius_m, n_elements)
    psi = rotor_speed_rad_s * t[None, :] + 2 * np.pi * np.arange(nh)[:, None] / nh
    zh = field.hub_height_m if hub_height_m is None else float(hub_height_m)
    vals, nout = _rotor_samples(field.u, float(field.y_m[0]), float(field.y_m[1] - field.y_m[0]),
                                float(field.z_m[0]), float(field.z_m[1] - field.z_m[0]), zh,
                                np.ascontiguousarray(psi), r, _weights(r, radial_exponent))
    u0 = field.hub_speed_m_s if mean_m_s is None else float(mean_m_s)
    if not u0 > 0:
        u0 = field.mean_hub_speed()
    hs = HelixSet(np.ascontiguousarray(vals - u0), field.dt_s, float(rotor_speed_rad_s),
                  int(n_blades), int(m), bool(field.periodic), None)
    return hs, u0, int(nout)

"""Hub-height uniform wind (external block WIN, reduced): steady, steps, ramps and
InflowWind uniform wind files (``.wnd``).

This is the rotor-effective wind input of the rigid-rotor plant of the foundation
issue: one horizontal speed and direction, piecewise linear in time (InflowWind's
uniform-wind interpolation, ``modules/inflowwind/src/IfW_FlowField.f90``).  The
blade-effective rotationally sampled turbulence of report section 5.1 replaces it
in the wind issue; the spec strings parsed here stay as the deterministic inputs.

Spec strings (``--wind``):

* ``11.4``: steady 11.4 m/s;
* ``step:8,14@60``: 8 m/s, then 14 m/s from t = 60 s; more levels as
  ``step:10,12,14,16@50,100,150``; each change is a linear ramp of
  ``ramp_s`` (default 0.1 s, as the OpenFAST reference runs use);
* a path to a ``.wnd`` file.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from numba import njit
from pydantic import Field, field_validator

from wtsim.errors import ConfigError, problem_text
from wtsim.sim.block import Block, Params, Signal


class UniformWindParams(Params):
    time_s: tuple[float, ...] = Field(description="breakpoint times [s], increasing")
    speed_m_s: tuple[float, ...] = Field(description="horizontal hub wind speed [m/s]")
    direction_rad: tuple[float, ...] = Field(description="wind direction [rad]")

    @field_validator("speed_m_s")
    @classmethod
    def _nonneg(cls, v):
        if not all(0 <= s <= 100 for s in v):
            raise ValueError("wind speeds must lie in 0..100 m/s")
        return v


@njit(cache=True)
def uniform_wind_output(t, x, u, y, p):
    n = int(p[0])
    ts = p[1:1 + n]
    y[0] = np.interp(t, ts, p[1 + n:1 + 2 * n])
    y[1] = np.interp(t, ts, p[1 + 2 * n:1 + 3 * n])


class UniformWind(Block):
    """Hub-height horizontal wind speed and direction, piecewise linear in time."""

    outputs = (
        Signal("hub_wind_speed_m_s", "m/s", 1, "horizontal wind speed at hub height"),
        Signal("wind_direction_rad", "rad", 1, "wind direction (0 = along the nacelle at yaw 0)"),
    )
    Params = UniformWindParams
    output_kernel = uniform_wind_output

    def pack_params(self) -> np.ndarray:
        p = self.params
        n = len(p.time_s)
        return np.concatenate([[n], p.time_s, p.speed_m_s, p.direction_rad]).astype(np.float64)

    def speed_at(self, t: float) -> float:
        return float(np.interp(t, self.params.time_s, self.params.speed_m_s))


def wind_params_from_spec(spec: str, ramp_s: float = 0.1) -> UniformWindParams:
    """Parse a ``--wind`` value (see module docstring) into wind parameters."""
    s = str(spec).strip()
    try:
        if s.startswith("step:"):
            body = s[5:]
            if "@" not in body:
                raise ValueError("expected step:U0,U1,...@T1,...")
            lv, tv = body.split("@", 1)
            levels = [float(v) for v in lv.split(",")]
            times = [float(v) for v in tv.split(",")]
            if len(levels) != len(times) + 1:
                raise ValueError(f"{len(levels)} levels need {len(levels) - 1} step times, "
                                 f"got {len(times)}")
            if any(b <= a for a, b in zip(times, times[1:])) or times[0] <= 0:
                raise ValueError("step times must be positive and increasing")
            ts, us = [0.0], [levels[0]]
            for tk, u0, u1 in zip(times, levels, levels[1:]):
                ts += [tk, tk + ramp_s]
                us += [u0, u1]
            return UniformWindParams(time_s=tuple(ts), speed_m_s=tuple(us),
                                     direction_rad=tuple(0.0 for _ in ts))
        if s.endswith(".wnd") or Path(s).is_file():
            from wtsim.io.wnd import read_uniform_wind
            w = read_uniform_wind(s)
            return UniformWindParams(time_s=tuple(map(float, w.time_s)),
                                     speed_m_s=tuple(map(float, w.speed_m_s)),
                                     direction_rad=tuple(map(float, w.direction_rad)))
        u = float(s)
        return UniformWindParams(time_s=(0.0,), speed_m_s=(u,), direction_rad=(0.0,))
    except ConfigError:
        raise
    except ValueError as e:         # pydantic's ValidationError too: one line, in wtsim's words
        why = problem_text(e.errors()[0]) if hasattr(e, "errors") else str(e)
        raise ConfigError(None, "--wind", f"cannot use {spec!r}: {why}. Expected a speed in "
                          "m/s (11.4), step:8,14@60, or a .wnd file") from None

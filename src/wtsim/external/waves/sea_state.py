"""The sea state and the ``--sea`` grammar.

==================================================  =============================================
spec                                                sea state
==================================================  =============================================
``HS,TP[,DIR]``                                     irregular waves: significant wave height [m],
                                                    peak period [s], direction [deg]; JONSWAP
                                                    with the DNV / IEC 61400-3 peak shape
``HS,TP,DIR,spectrum=pm``                           the report's Pierson-Moskowitz spectrum
                                                    (eqs. 5.101-5.102: its peak follows from Hs)
``...,gamma=G``                                     JONSWAP peak-shape parameter (1 = PM in Hs, Tp)
``...,seed=N``                                      random phases (default 1)
``...,current=V[@DIR]``                             sub-surface current [m/s], direction [deg]
``...,profile=uniform|power``                       current profile (power: 1/7 law)
``regular:H,T[,DIR]``                               regular Airy wave of height H, period T
``calm``                                            no waves (current options still apply)
==================================================  =============================================

Directions [deg] are the directions the waves and the current travel to, measured from
the tower-base fore-aft axis x (downwind at zero nacelle yaw), positive towards +y
(counter-clockwise seen from above; OpenFAST HydroDyn's WaveDir / CurrDir sense).  The
report measures gamma_w, gamma_c clockwise (eq. 4.36): gamma = -direction.  They are
independent of the wind direction.
"""
from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from wtsim.errors import ConfigError, problem_text

__all__ = ["SeaState", "parse_sea"]


class SeaState(BaseModel):
    """Waves and current at the site (validated; see the module docstring)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    kind: Literal["irregular", "regular", "calm"] = "irregular"
    hs_m: float = Field(0.0, ge=0, le=30, description="significant wave height (regular: wave height) [m]")
    tp_s: float | None = Field(None, gt=0.5, le=40, description="peak period (regular: wave period) [s]")
    direction_deg: float = Field(0.0, ge=-360, le=360, description="wave direction from x, towards +y [deg]")
    spectrum: Literal["jonswap", "pm"] = Field("jonswap", description="jonswap (Hs, Tp, gamma) or pm (eq. 5.101)")
    gamma: float | None = Field(None, ge=1, le=10, description="JONSWAP peak shape; default DNV/IEC from Tp/sqrt(Hs)")
    seed: int = Field(1, ge=0, description="seed of the random phases")
    current_speed_m_s: float = Field(0.0, ge=0, le=5, description="sub-surface current at the surface [m/s]")
    current_direction_deg: float = Field(0.0, ge=-360, le=360, description="current direction from x, towards +y [deg]")
    current_profile: Literal["uniform", "power"] = Field("uniform", description="uniform or 1/7 power law over depth")
    cutoff_hz: float | None = Field(None, gt=0, le=10, description="highest wave frequency; default 5 / Tp")

    @model_validator(mode="after")
    def _check(self):
        if self.kind == "regular" and (self.hs_m <= 0 or self.tp_s is None):
            raise ValueError("a regular wave needs a height > 0 and a period")
        if self.kind == "irregular":
            if self.hs_m <= 0:
                raise ValueError("irregular waves need Hs > 0 (use 'calm' for none)")
            if self.spectrum == "jonswap" and self.tp_s is None:
                raise ValueError("the JONSWAP spectrum needs a peak period Tp")
        return self

    @property
    def direction_rad(self) -> float:
        return math.radians(self.direction_deg)

    @property
    def current_direction_rad(self) -> float:
        return math.radians(self.current_direction_deg)

    def peak_period_s(self) -> float:
        """The spectral peak period (for ``pm`` the one that follows from Hs, eq. 5.102)."""
        if self.kind == "irregular" and self.spectrum == "pm":
            from wtsim.external.waves.spectra import pm_report_peak_frequency
            return 2.0 * math.pi / pm_report_peak_frequency(self.hs_m)
        return float(self.tp_s) if self.tp_s is not None else 0.0

    def describe(self) -> str:
        if self.kind == "calm":
            s = "calm sea"
        elif self.kind == "regular":
            s = f"regular wave H {self.hs_m:g} m, T {self.tp_s:g} s, dir {self.direction_deg:g} deg"
        else:
            s = (f"{self.spectrum} Hs {self.hs_m:g} m, Tp {self.peak_period_s():.3g} s, "
                 f"dir {self.direction_deg:g} deg, seed {self.seed}")
        if self.current_speed_m_s > 0:
            s += f", current {self.current_speed_m_s:g} m/s @ {self.current_direction_deg:g} deg"
        return s


def _bad(spec: str, why: str) -> ConfigError:
    return ConfigError(None, "--sea", f"cannot use {spec!r}: {why}. Expected HS,TP[,DIR][,KEY=VALUE...], "
                       f"regular:H,T[,DIR] or calm; see `wtsim run --help` for the grammar")


def _num(spec: str, text: str, what: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise _bad(spec, f"{what} {text!r} is not a number") from None
    if not math.isfinite(v):
        raise _bad(spec, f"{what} must be finite")
    return v


_OPTIONS = ("spectrum", "gamma", "seed", "current", "profile", "cutoff")


def parse_sea(spec: str | SeaState | None) -> SeaState:
    """A :class:`SeaState` from a ``--sea`` string (see the module docstring); errors are
    :class:`~wtsim.errors.ConfigError` naming ``--sea`` and what was expected."""
    if isinstance(spec, SeaState):
        return spec
    if spec is None:
        return SeaState(kind="calm")
    text = str(spec).strip()
    if not text:
        raise _bad(text, "empty")
    kind = "irregular"
    body = text
    low = text.lower()
    if low.startswith("regular:"):
        kind, body = "regular", text.split(":", 1)[1]
    elif low.startswith("calm"):
        kind, body = "calm", text[4:].lstrip(",:")
    elif ":" in text:
        raise _bad(text, f"unknown sea kind {text.split(':', 1)[0]!r}")
    parts = [p.strip() for p in body.split(",") if p.strip()]
    pos = [p for p in parts if "=" not in p]
    opts = [p for p in parts if "=" in p]
    if any(parts.index(o) < len(pos) for o in opts):
        raise _bad(text, "KEY=VALUE options must follow the numbers")
    kw: dict = {"kind": kind}
    if kind == "calm":
        if pos:
            raise _bad(text, "calm takes no numbers")
    else:
        if len(pos) < 2 or len(pos) > 3:
            raise _bad(text, "expected two or three numbers: height, period[, direction]")
        kw["hs_m"] = _num(text, pos[0], "wave height")
        kw["tp_s"] = _num(text, pos[1], "period")
        if len(pos) == 3:
            kw["direction_deg"] = _num(text, pos[2], "direction")
    for o in opts:
        k, v = (x.strip() for x in o.split("=", 1))
        k = k.lower()
        if k not in _OPTIONS:
            raise _bad(text, f"unknown option {k!r} ({', '.join(_OPTIONS)})")
        if k == "spectrum":
            if v.lower() not in ("jonswap", "pm"):
                raise _bad(text, f"spectrum must be jonswap or pm, got {v!r}")
            kw["spectrum"] = v.lower()
        elif k == "gamma":
            kw["gamma"] = _num(text, v, "gamma")
        elif k == "seed":
            try:
                kw["seed"] = int(v)
            except ValueError:
                raise _bad(text, f"seed {v!r} is not an integer") from None
        elif k == "current":
            sp, _, dr = v.partition("@")
            kw["current_speed_m_s"] = _num(text, sp, "current speed")
            if dr:
                kw["current_direction_deg"] = _num(text, dr, "current direction")
        elif k == "profile":
            if v.lower() not in ("uniform", "power"):
                raise _bad(text, f"profile must be uniform or power, got {v!r}")
            kw["current_profile"] = v.lower()
        elif k == "cutoff":
            kw["cutoff_hz"] = _num(text, v, "cut-off frequency")
    if kind == "regular" and ("spectrum" in kw or "gamma" in kw):
        raise _bad(text, "a regular wave takes no spectrum or gamma")
    try:
        return SeaState(**kw)
    except ValidationError as e:
        err = e.errors()[0]
        loc = ".".join(str(x) for x in err["loc"])
        raise _bad(text, f"{loc}: {problem_text(err, SeaState.model_fields.get(loc))}") from None

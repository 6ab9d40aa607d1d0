"""The ``--wind`` grammar: one string selects the wind model and builds its block.

==============================================  ===========================================
spec                                            wind
==============================================  ===========================================
``11.4``                                        steady hub-height wind [m/s]
``step:8,14@60`` / ``step:10,12,14@50,100``     steps (0.1 s ramps)
``FILE.wnd``                                    InflowWind uniform wind file
``turbulent:MEAN,CLASS[,seed=N][,model=M]``     blade-effective rotationally sampled
  ``[,scales=S][,reseed=T]``                    turbulence (report 5.1); CLASS A+/A/B/C or
                                                an intensity; M ntm (default) / etm / ewm;
                                                S iec_ed3 (default) / iec_ed2 / report;
                                                T: a new seed every T s (e.g. 600)
``FILE.bts``                                    TurbSim full field, sampled on the rotor
``eog:V[,CLASS][@T0]``                          IEC extreme operating gust
``edc+:V[,CLASS][@T0]`` (``edc-``)              IEC extreme direction change
``ecd+:V[,CLASS][@T0]`` (``ecd-``)              IEC extreme coherent gust + direction change
``ews-v+:V[,CLASS][@T0]`` (``-v-``, ``-h+``...) IEC extreme wind shear, vertical/horizontal
``ramp:U0,U1@T0,T1``                            linear ramp
==============================================  ===========================================

``--shear ALPHA`` (power law, reference height = hub height) and ``--yaw-error DEG``
(steady wind direction relative to the rotor axis, InflowWind's PropagationDir
sense) apply to every model; with either set, a steady/step/.wnd wind is also
built as blade-effective wind so that the per-blade effects reach the rotor.
IEC classes for events are written as turbine class + category (``IB``).
"""
from __future__ import annotations

import math
import re
from pathlib import Path

from wtsim.errors import ConfigError
from wtsim.external.wind import UniformWind, UniformWindParams, wind_params_from_spec

EVENTS = ("eog", "edc", "ecd", "ews", "ramp")


def _bad(spec: str, why: str) -> ConfigError:
    return ConfigError(None, "--wind", f"cannot use {spec!r}: {why}. See `wtsim run --help` for the grammar")


def parse_turbulent(spec: str) -> dict:
    body = spec.split(":", 1)[1]
    parts = [p.strip() for p in body.split(",") if p.strip()]
    if len(parts) < 2:
        raise _bad(spec, "expected turbulent:MEAN,CLASS[,seed=N][,model=ntm|etm|ewm][,scales=...]"
                   "[,reseed=SECONDS]")
    out = {"mean": float(parts[0]), "class": parts[1], "seed": 1, "model": "ntm", "scales": "iec_ed3",
           "reseed": None}
    for p in parts[2:]:
        if "=" not in p:
            raise _bad(spec, f"option {p!r} is not KEY=VALUE")
        k, v = p.split("=", 1)
        if k not in ("seed", "model", "scales", "reseed"):
            raise _bad(spec, f"unknown option {k!r} (seed, model, scales, reseed)")
        out[k] = int(v) if k == "seed" else float(v) if k == "reseed" else v.lower()
    if out["model"] not in ("ntm", "etm", "ewm"):
        raise _bad(spec, f"model must be ntm, etm or ewm, got {out['model']!r}")
    if out["scales"] not in ("iec_ed3", "iec_ed2", "report"):
        raise _bad(spec, f"scales must be iec_ed3, iec_ed2 or report, got {out['scales']!r}")
    if not 0 < out["mean"] <= 70:
        raise _bad(spec, "mean wind must lie in 0..70 m/s")
    if out["reseed"] is not None and not 60.0 <= out["reseed"] <= 86400.0:
        raise _bad(spec, "reseed (seconds between new seeds) must lie in 60..86400")
    return out


def check_wind_spec(spec: str) -> None:
    """The syntax and the numbers of a ``--wind`` spec, checked without a turbine (a run
    description is validated before its turbine is loaded): a :class:`ConfigError` for a
    malformed spec, a number that is not finite, or a hub wind outside 0..70 m/s.  Wind
    files are read when the run starts."""
    s = str(spec).strip()
    low = s.lower()
    if not s:
        raise _bad(s, "empty")
    if low.endswith((".wnd", ".bts")):
        return
    head = low.split(":", 1)[0]
    if low.startswith("turbulent:"):
        try:
            parse_turbulent(s)
        except ValueError as e:
            raise _bad(s, str(e)) from None
        return
    if ":" in low and head.rstrip("+-").split("-")[0] in EVENTS:
        numbers = []
        for tok in re.split(r"[,@]", s.split(":", 1)[1]):
            try:
                numbers.append(float(tok))
            except ValueError:
                continue              # a class (IB) or an option
        if not numbers:
            raise _bad(s, "the hub wind speed is missing")
        if not all(math.isfinite(v) for v in numbers):
            raise _bad(s, "every number must be finite")
        speeds = numbers[:2] if head == "ramp" else numbers[:1]
        if not all(0.0 <= v <= 70.0 for v in speeds):
            raise _bad(s, "hub wind speeds must lie in 0..70 m/s")
        return
    up = wind_params_from_spec(s)
    if not all(math.isfinite(v) for v in (*up.time_s, *up.speed_m_s)):
        raise _bad(s, "every number must be finite")
    if any(b < a for a, b in zip(up.time_s, up.time_s[1:])):
        raise _bad(s, "step times must increase")


def make_wind_block(turbine, spec: str, tmax: float, seed: int = 0, shear_exp: float | None = None,
                    yaw_error_deg: float = 0.0, *, rotor_speed=None):
    """(block, initial hub wind speed [m/s]) for a ``--wind`` spec.

    ``rotor_speed``: mean wind [m/s] -> nominal rotor speed [rad/s] of the rotationally
    sampled turbulence (``turbulent:``, ``.bts``; the model's steady operating schedule,
    :func:`wtsim.model.operating_point.nominal_rotor_speed`)."""
    s = str(spec).strip()
    low = s.lower()
    yaw = math.radians(yaw_error_deg)
    dt = 0.02
    horizon = max(float(tmax), 60.0) + 1.0
    try:
        if low.startswith("turbulent:"):
            from wtsim.external.blade_wind import BladeEffectiveWind
            o = parse_turbulent(s)
            blk = BladeEffectiveWind.from_spec(
                turbine, o["mean"], o["class"], seed=o["seed"] + 1000 * seed, tmax=horizon, dt=dt,
                shear_exp=0.2 if shear_exp is None else shear_exp, yaw_error_rad=yaw,
                scales=o["scales"], turbulence_model=o["model"].upper(), rotor_speed=rotor_speed,
                reseed_s=o["reseed"])
            return blk, o["mean"]
        if low.endswith(".bts"):
            if not Path(s).is_file():
                raise ConfigError(s, "--wind", "TurbSim file not found")
            from wtsim.external.blade_wind import BladeEffectiveWind
            blk = BladeEffectiveWind.from_bts(turbine, s, yaw_error_rad=yaw,
                                              shear_exp=0.0 if shear_exp is None else shear_exp,
                                              rotor_speed=rotor_speed)
            return blk, float(blk.params.info.get("mean_m_s", 0.0)) or _hub0(blk)
        if low.split(":", 1)[0].rstrip("+-").split("-")[0] in EVENTS and ":" in low:
            from wtsim.external.blade_wind import BladeEffectiveWind
            from wtsim.external.turbulence.iec_events import event_from_spec
            d = 2.0 * turbine.deck.tip_radius_m
            ev = event_from_spec(s, d, turbine.deck.hub_height_m)
            v0 = float(ev.speed_m_s[0])
            blk = BladeEffectiveWind.from_spec(turbine, v0, None, seed=None, tmax=horizon, dt=dt,
                                               shear_exp=0.2 if shear_exp is None else shear_exp,
                                               yaw_error_rad=yaw, event=ev)
            return blk, v0
    except ConfigError:
        raise
    except (ValueError, KeyError) as e:
        raise _bad(s, str(e)) from None
    up = wind_params_from_spec(s)
    if shear_exp is None and yaw_error_deg == 0.0:
        return UniformWind("wind", up), up.speed_m_s[0]
    from wtsim.external.blade_wind import BladeEffectiveWind
    from wtsim.external.turbulence.iec_events import WindEvent
    import numpy as np
    n = len(up.time_s)
    ev = WindEvent("uniform", np.asarray(up.time_s), np.asarray(up.speed_m_s), np.asarray(up.direction_rad),
                   np.full(n, 0.0 if shear_exp is None else shear_exp), np.zeros(n), np.zeros(n))
    blk = BladeEffectiveWind.from_spec(turbine, up.speed_m_s[0], None, seed=None, tmax=horizon, dt=dt,
                                       shear_exp=0.0 if shear_exp is None else shear_exp,
                                       yaw_error_rad=yaw, event=ev)
    return blk, up.speed_m_s[0]


def _hub0(blk) -> float:
    import numpy as np
    y = np.zeros(blk.n_outputs())
    type(blk).output_kernel(0.0, blk.initial_state(), np.zeros(blk.n_inputs()), y, blk.pack_params())
    return float(y[6])


def initial_wind(params: UniformWindParams) -> float:
    return float(params.speed_m_s[0])

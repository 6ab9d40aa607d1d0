"""Grid (external block GRD, report section 5.3) with scripted events.

The report assumes a rigid grid: constant voltage and frequency.  That is the
default here (no events).  Beyond the report, balanced events can be scripted:

* voltage dip: the magnitude drops at t0 to (1 - depth) of the pre-event level,
  stays for ``duration_s`` and recovers linearly over ``recovery_s`` (0: a step);
  overlapping dips take the deepest;
* frequency event: from t0 the frequency moves to ``target_hz``, linearly over
  ``ramp_s`` (0: a step), and stays there until the next frequency event;
* phase jump: the voltage phase jumps by ``jump_rad`` at t0;
* grid loss (scenario fault ``grid_loss``, ``loss_at_s``): from that time on the
  voltage is 0 (the grid side of the point of connection is gone).

Outputs (functions of time only, no state)::

    grid_voltage_pu    V(t) / V_nominal
    grid_frequency_hz  f(t)
    grid_phase_rad     phi(t) = 2 pi int_0^t (f - f_nominal) dt + sum of jumps, wrapped
                       to (-pi, pi]: the phase of the voltage vector against a
                       reference rotating at the nominal frequency

The DFIG block integrates its network in a frame rotating at ``grid_frequency_hz``
and places the grid voltage at ``grid_phase_rad`` relative to its own frame angle,
so its nominal frequency must be this block's.  Outputs are sampled at the base
step and held by the electrical block over a step (dip edges fall on base steps).

Event grammar of :func:`grid_params_from_spec` (``--grid``), events separated by
``;`` (or white space), times in s::

    ""  or  "rigid"                      no events
    dip:DEPTH,DURATION[,RECOVERY]@T0     DEPTH as a fraction (0.33) or percent (33%)
    freq:TARGET_HZ[,RAMP_S]@T0           e.g. freq:49.5@10, freq:49,2@10
    phase:JUMP_DEG@T0                    e.g. phase:10@3 (degrees)

e.g. ``dip:0.33,0.2@5`` is a 33 % dip of 0.2 s at t = 5 s, recovering at once.
"""
from __future__ import annotations

import re
from typing import Annotated, Literal, Union

import numpy as np
from numba import njit
from pydantic import BaseModel, ConfigDict, Field, model_validator

from wtsim.errors import ConfigError, problem_text
from wtsim.sim.block import Block, Params, Signal

KIND_DIP, KIND_FREQ, KIND_PHASE = 1.0, 2.0, 3.0
EV_LEN = 5
T_EPS = 1e-9        # event times are resolved to 1 ns (t = k dt is inexact in floating point)


class _Event(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")
    start_s: float = Field(ge=0.0, description="event time [s]")


class VoltageDip(_Event):
    kind: Literal["dip"] = "dip"
    depth: float = Field(gt=0.0, le=1.0, description="fraction of the voltage lost [-]")
    duration_s: float = Field(ge=0.0, le=1e4, description="time at the reduced voltage [s]")
    recovery_s: float = Field(0.0, ge=0.0, le=1e4, description="linear recovery time [s]")


class FrequencyEvent(_Event):
    kind: Literal["freq"] = "freq"
    target_hz: float = Field(gt=20.0, le=100.0, description="frequency after the event [Hz]")
    ramp_s: float = Field(0.0, ge=0.0, le=1e4, description="ramp time, 0 = step [s]")


class PhaseJump(_Event):
    kind: Literal["phase"] = "phase"
    jump_rad: float = Field(ge=-np.pi, le=np.pi, description="phase jump [rad]")


GridEvent = Annotated[Union[VoltageDip, FrequencyEvent, PhaseJump], Field(discriminator="kind")]


class GridParams(Params):
    nominal_frequency_hz: float = Field(50.0, ge=40.0, le=70.0, description="nominal frequency [Hz]")
    voltage_pu: float = Field(1.0, gt=0.5, le=1.5, description="steady voltage level [pu]")
    events: tuple[GridEvent, ...] = ()
    loss_at_s: float = Field(float("inf"), ge=0.0, description="fault: grid lost (voltage 0) from [s]")

    @model_validator(mode="after")
    def _no_overlap(self):
        fr = sorted((e for e in self.events if e.kind == "freq"), key=lambda e: e.start_s)
        for a, b in zip(fr, fr[1:]):
            if b.start_s < a.start_s + a.ramp_s:
                raise ValueError(f"frequency event at {b.start_s} s starts during the ramp of the "
                                 f"one at {a.start_s} s")
        return self


@njit(cache=True)
def grid_output(t, x, u, y, p):
    fn = p[0]
    n = int(p[2])
    v = p[1]
    jump = 0.0
    for k in range(n):
        e = 3 + EV_LEN * k
        kind, t0 = p[e], p[e + 1]
        if kind == KIND_DIP:
            depth, dur, rec = p[e + 2], p[e + 3], p[e + 4]
            level = 1.0
            if t0 - T_EPS <= t < t0 + dur - T_EPS:
                level = 1.0 - depth
            elif rec > 0.0 and t0 + dur - T_EPS <= t < t0 + dur + rec - T_EPS:
                level = 1.0 - depth * (1.0 - (t - t0 - dur) / rec)
            if p[1] * level < v:
                v = p[1] * level
        elif kind == KIND_PHASE:
            if t >= t0 - T_EPS:
                jump += p[e + 2]
    # frequency: piecewise linear, events sorted by start (pack_params)
    f = fn
    tc = 0.0
    ph = 0.0
    done = False
    for k in range(n):
        e = 3 + EV_LEN * k
        if p[e] != KIND_FREQ:
            continue
        t0, ft, r = p[e + 1], p[e + 2], p[e + 3]
        if t < t0 - T_EPS:
            break
        ph += (f - fn) * (t0 - tc)
        if r > 0.0 and t < t0 + r - T_EPS:
            fr = f + (ft - f) * (t - t0) / r
            ph += (0.5 * (f + fr) - fn) * (t - t0)
            f = fr
            done = True
            break
        if r > 0.0:
            ph += (0.5 * (f + ft) - fn) * r
        tc = t0 + r
        f = ft
    if not done:
        ph += (f - fn) * (t - tc)
    phase = 2.0 * np.pi * ph + jump
    if t >= p[3 + EV_LEN * n] - T_EPS:     # fault: grid lost
        v = 0.0
    y[0] = v
    y[1] = f
    y[2] = np.pi - (np.pi - phase) % (2.0 * np.pi)


class Grid(Block):
    """Rigid grid by default; scripted voltage dips, frequency steps/ramps, phase jumps."""

    outputs = (
        Signal("grid_voltage_pu", "-", 1, "grid voltage magnitude, per unit of nominal"),
        Signal("grid_frequency_hz", "Hz", 1, "grid frequency"),
        Signal("grid_phase_rad", "rad", 1, "voltage phase against the nominal-frequency reference"),
    )
    Params = GridParams
    output_kernel = grid_output

    def pack_params(self) -> np.ndarray:
        pr = self.params
        evs = sorted(pr.events, key=lambda e: e.start_s)
        p = np.zeros(4 + EV_LEN * len(evs))
        p[0], p[1], p[2] = pr.nominal_frequency_hz, pr.voltage_pu, len(evs)
        for k, e in enumerate(evs):
            row = p[3 + EV_LEN * k: 3 + EV_LEN * (k + 1)]
            if e.kind == "dip":
                row[:] = (KIND_DIP, e.start_s, e.depth, e.duration_s, e.recovery_s)
            elif e.kind == "freq":
                row[:] = (KIND_FREQ, e.start_s, e.target_hz, e.ramp_s, 0.0)
            else:
                row[:] = (KIND_PHASE, e.start_s, e.jump_rad, 0.0, 0.0)
        p[3 + EV_LEN * len(evs)] = pr.loss_at_s
        return p


_EVENT = re.compile(r"^(dip|freq|phase):([^@]+)@(.+)$")


def parse_grid_events(spec: str) -> tuple:
    """Events of a ``--grid`` string (grammar in the module docstring)."""
    s = str(spec).strip()
    if s in ("", "rigid"):
        return ()
    events = []
    for item in re.split(r"[;\s]+", s):
        if not item:
            continue
        m = _EVENT.match(item)
        if not m:
            raise ValueError(f"cannot read event {item!r}")
        kind, args, t0s = m.group(1), m.group(2).split(","), m.group(3)
        t0 = float(t0s)
        if kind == "dip":
            if len(args) not in (2, 3):
                raise ValueError(f"{item!r}: expected dip:DEPTH,DURATION[,RECOVERY]@T0")
            d = args[0].strip()
            depth = float(d[:-1]) / 100.0 if d.endswith("%") else float(d)
            events.append(VoltageDip(start_s=t0, depth=depth, duration_s=float(args[1]),
                                     recovery_s=float(args[2]) if len(args) == 3 else 0.0))
        elif kind == "freq":
            if len(args) not in (1, 2):
                raise ValueError(f"{item!r}: expected freq:TARGET_HZ[,RAMP_S]@T0")
            events.append(FrequencyEvent(start_s=t0, target_hz=float(args[0]),
                                         ramp_s=float(args[1]) if len(args) == 2 else 0.0))
        else:
            if len(args) != 1:
                raise ValueError(f"{item!r}: expected phase:JUMP_DEG@T0")
            events.append(PhaseJump(start_s=t0, jump_rad=float(np.radians(float(args[0])))))
    return tuple(events)


def grid_params_from_spec(spec: str, nominal_frequency_hz: float = 50.0,
                          voltage_pu: float = 1.0) -> GridParams:
    """Grid parameters from a ``--grid`` string; errors as :class:`ConfigError`."""
    try:
        return GridParams(nominal_frequency_hz=nominal_frequency_hz, voltage_pu=voltage_pu,
                          events=parse_grid_events(spec))
    except ValueError as e:   # pydantic's ValidationError is a ValueError: one line, in wtsim's words
        if hasattr(e, "errors"):
            err = e.errors()[0]
            why = f"{e.title} {'.'.join(map(str, err['loc']))}: {problem_text(err)}"
        else:
            why = str(e)
        raise ConfigError(None, "--grid", f"cannot use {spec!r}: {why}. Expected e.g. "
                          "dip:0.33,0.2@5;freq:49.5,1@10;phase:10@3 (or rigid)") from None

"""What the live operator reads from and writes into a built plant between two steps.

* the page's signals: the output channels of ``wtsim.out`` (same names, units and
  scaling, :mod:`wtsim.io.channels`), plus the wind direction and the controller's
  I/O (the ``meas_*`` and ``fb_*`` signals of :mod:`wtsim.control.interface`);
* the blocks' packed parameters in the diagram's one parameter vector: a fault
  injected now is the scenario fault with ``at_s`` = the next step's time, packed by
  the block exactly as a scenario file's fault would be
  (:func:`wtsim.model.plant.fault_parameters`), so the session replays from its run
  description;
* the wind's breakpoint table (a uniform wind, or the blade-effective wind's mean
  table), padded at build time with points past the end of the run (which leave its
  values unchanged) so that a change of the mean or a gust fits in the same slice;
  the blade-effective wind's turbulence switch (header element 7).

No compiled code here: everything is array writes between steps.
"""
from __future__ import annotations

import copy
import math

import numpy as np

from wtsim.control.interface import FEEDBACK, MEASUREMENTS
from wtsim.io.channels import CHANNELS, RAD_TO_DEG

#: breakpoints the live wind table can hold (the original ones, changes and gusts)
WIND_CAPACITY = 400
#: a wind change now: linear ramp to the new mean over this time [s] (as a step: spec)
WIND_RAMP_S = 0.1
#: gust: IEC 61400-1 extreme operating gust shape over this duration [s], sampled every GUST_DT_S
GUST_T_S = 10.5
GUST_DT_S = 0.25
#: the blade-effective wind's header length and its turbulence switch (external/blade_wind.py)
_BW_HDR = 20
_BW_TURB = 7


def page_signals(diagram) -> list[tuple[str, str, int, float, float, str, str]]:
    """(key, signal, element, scale, offset, unit, group) of every value the page shows:
    the output channels (group ``out``, the ``wtsim.out`` names), the wind direction
    (``extra``) and the controller's measurements and feedback demands (``io``)."""
    have = diagram.signals
    rows = [(c.name, c.signal, c.element, c.scale, c.offset, c.unit, "out") for c in CHANNELS if c.signal in have]
    if "wind_direction_rad" in have:
        rows.append(("WindDir", "wind_direction_rad", 0, RAD_TO_DEG, 0.0, "deg", "extra"))
    for s in MEASUREMENTS + FEEDBACK:
        if s.name not in have:
            continue
        for e in range(s.size):
            key = s.name + (f"[{e + 1}]" if s.size > 1 else "")
            rows.append((key, s.name, e, 1.0, 0.0, s.unit, "io"))
    return rows


def signal_index(diagram, rows) -> np.ndarray:
    return np.array([diagram.signal_slice(sig).start + el for _, sig, el, *_ in rows], dtype=np.int64)


def param_offsets(diagram) -> dict[str, tuple[int, int]]:
    """Each block's slice of ``diagram.params`` (as :class:`~wtsim.sim.scheduler.Diagram`
    packs them: in block order, an empty vector taking one element)."""
    off, pos = {}, 0
    for b in diagram.blocks:
        n = max(1, np.asarray(b.pack_params()).size)
        off[b.name] = (pos, pos + n)
        pos += n
    if pos != diagram.params.size:
        raise RuntimeError(f"parameter layout mismatch: {pos} != {diagram.params.size}")
    return off


def with_params(block, **update):
    """A copy of ``block`` whose parameters have ``update`` (fields it does not have dropped)."""
    fields = type(block.params).model_fields
    upd = {k: v for k, v in update.items() if k in fields}
    new = copy.copy(block)
    object.__setattr__(new, "params", block.params.model_copy(update=upd))
    return new


def fault_updates(fx: dict, blocks: dict) -> dict[str, dict]:
    """Block name -> parameter update for the fault parameters ``fx`` of
    :func:`wtsim.model.plant.fault_parameters` (as build_plant hands them out)."""
    upd: dict[str, dict] = {"pitch": dict(fx["pitch"]), "sensors": dict(fx["sensors"]),
                            "converter": {"trip_at_s": fx["converter_trip_at_s"]}}
    gen = blocks.get("generator")
    torque_lag = gen is not None and type(gen).__name__ == "GeneratorTorqueLag"
    if torque_lag:
        upd["generator"] = {"trip_at_s": fx["trip_at_s"]}
    upd["grid"] = {"loss_at_s": fx["grid_loss_at_s"] if torque_lag else fx["trip_at_s"]}
    for name, d in fx["devices"].items():
        if name == "pitch":
            upd["pitch"].update(d)
        elif name in blocks:
            upd[name] = dict(d)
    return {k: v for k, v in upd.items() if k in blocks}


# ------------------------------------------------------------------ wind tables
def wind_kind(block) -> str | None:
    """``uniform`` (UniformWind), ``blade`` (BladeEffectiveWind) or None."""
    n = type(block).__name__
    return "uniform" if n == "UniformWind" else "blade" if n == "BladeEffectiveWind" else None


_COLS = {"uniform": ("time_s", "speed_m_s", "direction_rad"),
         "blade": ("time_s", "speed_m_s", "direction_rad", "shear_exp", "vertical_linear_shear",
                   "horizontal_linear_shear")}


def wind_table(block) -> list[tuple[float, ...]]:
    """The wind block's breakpoints as rows (time, speed, direction[, shears])."""
    p = block.params
    return [tuple(float(v) for v in r) for r in zip(*(getattr(p, c) for c in _COLS[wind_kind(block)]))]


def padded_wind(block, rows, horizon_s: float):
    """The wind block with breakpoint ``rows`` padded to :data:`WIND_CAPACITY` by copies of
    the last row at times past ``horizon_s`` (the values up to then are those of ``rows``)."""
    if len(rows) > WIND_CAPACITY:
        raise ValueError(f"the wind table holds {WIND_CAPACITY} breakpoints")
    t_end = max(float(horizon_s), rows[-1][0]) + 1000.0
    pad = [(t_end + i,) + tuple(rows[-1][1:]) for i in range(WIND_CAPACITY - len(rows))]
    cols = list(zip(*(list(rows) + pad)))
    return with_params(block, **{c: tuple(cols[i]) for i, c in enumerate(_COLS[wind_kind(block)])})


def table_value(rows, t: float) -> tuple[float, ...]:
    """The table's columns (but time) at ``t``, linear between breakpoints."""
    ts = np.array([r[0] for r in rows])
    return tuple(float(np.interp(t, ts, [r[i] for r in rows])) for i in range(1, len(rows[0])))


def mean_change(rows, t: float, speed: float) -> list[tuple[float, ...]]:
    """The breakpoints after a change of the mean wind to ``speed`` at ``t`` (a ramp of
    :data:`WIND_RAMP_S`; the scheduled rest of the old table is dropped)."""
    now = table_value(rows, t)
    kept = [r for r in rows if r[0] < t]
    return kept + [(t,) + now, (t + WIND_RAMP_S, float(speed)) + now[1:]]


def gust(rows, t: float, rise: float) -> list[tuple[float, ...]]:
    """The breakpoints with a gust from ``t``: the IEC 61400-1 EOG shape
    V0 - 0.37 Vg sin(3 pi tau/T)(1 - cos(2 pi tau/T)) over T = :data:`GUST_T_S`, whose
    peak rise over V0 is 0.74 Vg = ``rise``; the table's later points are kept after it."""
    now = table_value(rows, t)
    v0, vg = now[0], float(rise) / 0.74
    kept = [r for r in rows if r[0] < t]
    n = int(round(GUST_T_S / GUST_DT_S))
    pts = []
    for i in range(n + 1):
        tau = i * GUST_DT_S
        v = v0 - 0.37 * vg * math.sin(3 * math.pi * tau / GUST_T_S) * (1 - math.cos(2 * math.pi * tau / GUST_T_S))
        pts.append((t + tau, max(0.0, v)) + now[1:])
    later = [r for r in rows if r[0] > t + GUST_T_S]
    return kept + pts + later

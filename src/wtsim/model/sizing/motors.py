"""Induction motors of the auxiliaries: rating choice and catalogue data by power.

The report's motor model (3.1.1, eqs 3.1-3.9) takes nameplate and catalogue data
only: rated power, voltage, frequency, speed, current, cos phi, breakdown, starting
torque and current ratios, rotor inertia (:class:`wtsim.devices.params.MotorSpec`).
For a motor that drives a pump or a gear the sizing chooses the rating and then
reads these data off one catalogue class, written here once:

* **Rating**: the smallest IEC 60072-1 standard rating at or above the required
  shaft power times a service factor (1.2 for the pumps: anchor, the NREL 5-MW
  hand-chosen 5.5, 3, 1.1 and 0.75 kW pump motors are all the first standard size
  above 1.2 x their pump's shaft power).
* **Efficiency**: IE3 (premium), 4-pole, 50 Hz, IEC 60034-30-1:2014 table,
  interpolated in log P.
* **Slip, cos phi, torque and current ratios, inertia**: power laws / log-linear
  laws in P fitted to the general-purpose IE3 4-pole 400 V catalogue values of the
  NREL 5-MW process file (0.75 ... 5.5 kW), stated with each value:
  s = 0.0595 (P/kW)^-0.40, cos phi = 0.762 + 0.0925 log10(P/kW) (<= 0.87),
  T_max/T_N = 2.70 + 0.45 log10(P/kW), T_start/T_N = 2.40 - 0.15 log10(P/kW),
  I_start/I_N = 5.7 + 2.0 log10(P/kW), J = 2.7e-3 kg m^2 (P/kW)^1.2.
  The rated current closes the nameplate: I = P / (sqrt(3) U eta cos phi).
* **Two-speed (Dahlander 4/8-pole) motor** of the gearbox oil pump: the low-speed
  winding has the largest standard rating at or below 0.55 of the high-speed one
  (constant-torque 4/8-pole windings: ~1/2), the 8-pole IE3 efficiency, and cos phi,
  ratios derated from the 4-pole law (x 0.77, -0.4, x 0.86, x 0.68; anchor: the
  NREL 5-MW 3 kW 8-pole winding) on the same rotor.

References: report 3.1.1; IEC 60072-1 (standard ratings); IEC 60034-30-1:2014
(efficiency classes); IEC 60034-12 (starting performance, design N).
"""
from __future__ import annotations

import bisect
import math

import numpy as np

from wtsim.model.sizing.base import Group, Sized

SUPPLY_V = 400.0
SUPPLY_HZ = 50.0

#: IEC 60072-1 standard rated outputs [kW]
STANDARD_KW = (0.06, 0.09, 0.12, 0.18, 0.25, 0.37, 0.55, 0.75, 1.1, 1.5, 2.2, 3.0, 4.0, 5.5, 7.5, 11.0,
               15.0, 18.5, 22.0, 30.0, 37.0, 45.0, 55.0, 75.0, 90.0, 110.0, 132.0, 160.0, 200.0, 250.0,
               315.0, 355.0, 400.0, 450.0, 500.0)

#: IEC 60034-30-1:2014, IE3 at 50 Hz: rated output [kW] -> efficiency [%], 4 and 8 poles
_IE3_KW = (0.12, 0.18, 0.2, 0.25, 0.37, 0.4, 0.55, 0.75, 1.1, 1.5, 2.2, 3.0, 4.0, 5.5, 7.5, 11.0, 15.0,
           18.5, 22.0, 30.0, 37.0, 45.0, 55.0, 75.0, 90.0, 110.0, 132.0, 160.0, 200.0)
_IE3_4P = (64.8, 69.9, 71.1, 73.5, 77.3, 78.0, 80.8, 82.5, 84.1, 85.3, 86.7, 87.7, 88.6, 89.6, 90.4, 91.4,
           92.1, 92.6, 93.0, 93.6, 93.9, 94.2, 94.6, 95.0, 95.2, 95.4, 95.6, 95.8, 96.0)
_IE3_8P = (50.7, 58.7, 60.6, 64.1, 69.3, 70.1, 73.0, 75.0, 77.7, 79.7, 81.9, 83.5, 84.8, 86.2, 87.3, 88.6,
           89.6, 90.1, 90.6, 91.3, 91.8, 92.2, 92.5, 93.1, 93.4, 93.7, 94.0, 94.3, 94.6)

PUMP_SERVICE_FACTOR = 1.2
DAHLANDER_LOW_RATIO = 0.55


def standard_rating_kw(required_kw: float) -> float:
    """Smallest IEC 60072-1 standard rating >= ``required_kw``."""
    i = bisect.bisect_left(STANDARD_KW, required_kw * (1.0 - 1e-9))
    if i >= len(STANDARD_KW):
        raise ValueError(f"a motor of {required_kw:.0f} kW is beyond the IEC 60072-1 series of this catalogue")
    return STANDARD_KW[i]


def standard_rating_at_most_kw(limit_kw: float) -> float:
    """Largest IEC 60072-1 standard rating <= ``limit_kw``."""
    i = bisect.bisect_right(STANDARD_KW, limit_kw * (1.0 + 1e-9)) - 1
    if i < 0:
        raise ValueError(f"no standard motor rating at or below {limit_kw} kW")
    return STANDARD_KW[i]


def ie3_efficiency(p_kw: float, poles: int = 4) -> float:
    """IE3 efficiency [-] at ``p_kw``, log-interpolated in the IEC 60034-30-1 table."""
    tab = {4: _IE3_4P, 8: _IE3_8P}[poles]
    x = np.log(np.clip(p_kw, _IE3_KW[0], _IE3_KW[-1]))
    return float(np.interp(x, np.log(_IE3_KW), tab)) / 100.0


# --------------------------------------------------------------------------- catalogue laws (4-pole)


def slip(p_kw: float) -> float:
    return 0.0595 * p_kw ** -0.40


def cos_phi(p_kw: float) -> float:
    return min(0.87, 0.762 + 0.0925 * math.log10(p_kw))


def breakdown_ratio(p_kw: float) -> float:
    return min(3.2, max(2.3, 2.70 + 0.45 * math.log10(p_kw)))


def starting_torque_ratio(p_kw: float) -> float:
    return min(2.6, max(1.8, 2.40 - 0.15 * math.log10(p_kw)))


def starting_current_ratio(p_kw: float) -> float:
    return min(7.5, max(4.5, 5.7 + 2.0 * math.log10(p_kw)))


def rotor_inertia(p_kw: float) -> float:
    return 2.7e-3 * p_kw ** 1.2


_CAT = "IE3 4-pole catalogue law"


def motor_section(p_kw: float, why: str, poles: int = 4, rotor_inertia_kg_m2: float | None = None) -> Group:
    """MotorSpec data of a 400 V / 50 Hz induction motor of rated output ``p_kw``
    (4-pole catalogue class, or the 8-pole low-speed winding of a 4/8-pole Dahlander
    motor with ``poles=8`` on the rotor of ``rotor_inertia_kg_m2``)."""
    pp = poles // 2
    s = slip(p_kw)
    n_syn = 60.0 * SUPPLY_HZ / pp
    if poles == 4:
        cphi, mu = cos_phi(p_kw), breakdown_ratio(p_kw)
        ts, ist = starting_torque_ratio(p_kw), starting_current_ratio(p_kw)
        j = rotor_inertia(p_kw)
        n = dict(cphi=f"{_CAT}: 0.762 + 0.0925 log10(P/kW), <= 0.87",
                 mu=f"{_CAT}: 2.70 + 0.45 log10(P/kW)", ts=f"{_CAT}: 2.40 - 0.15 log10(P/kW)",
                 ist=f"{_CAT}: 5.7 + 2.0 log10(P/kW)", j=f"{_CAT}: 2.7e-3 kg m^2 (P/kW)^1.2")
    elif poles == 8:
        cphi, mu = 0.77 * cos_phi(p_kw), breakdown_ratio(p_kw) - 0.4
        ts, ist = 0.86 * starting_torque_ratio(p_kw), 0.68 * starting_current_ratio(p_kw)
        j = rotor_inertia_kg_m2
        low = "Dahlander 8-pole winding (anchor: NREL 5-MW 3 kW winding)"
        n = dict(cphi=f"{low}: 0.77 x the 4-pole law", mu=f"{low}: 4-pole law - 0.4",
                 ts=f"{low}: 0.86 x the 4-pole law", ist=f"{low}: 0.68 x the 4-pole law",
                 j="the same rotor as the high-speed winding")
    else:
        raise ValueError(f"poles must be 4 or 8, got {poles}")
    eta = ie3_efficiency(p_kw, poles)
    cur = p_kw * 1e3 / (math.sqrt(3.0) * SUPPLY_V * eta * cphi)
    n_rat = n_syn * (1.0 - s)
    return Group(
        f"{p_kw:g} kW {poles}-pole, 400 V",
        rated_power_w=Sized(p_kw * 1e3, why),
        rated_voltage_v=Sized(SUPPLY_V, "auxiliary supply 400 V"),
        rated_frequency_hz=Sized(SUPPLY_HZ, "auxiliary supply 50 Hz"),
        rated_speed_rad_s=Sized(n_rat * math.pi / 30.0,
                                f"{n_rat:.0f} rpm: slip 0.0595 (P/kW)^-0.40 ({_CAT})"),
        rated_current_a=Sized(cur, f"P / (sqrt 3 U eta cos phi), IE3 {poles}-pole eta = {eta:.3f} "
                                   "(IEC 60034-30-1)"),
        rated_cos_phi=Sized(cphi, n["cphi"]),
        pole_pairs=Sized(pp, f"{poles}-pole winding"),
        breakdown_torque_ratio=Sized(mu, n["mu"]),
        starting_torque_ratio=Sized(ts, n["ts"]),
        starting_current_ratio=Sized(ist, n["ist"]),
        rotor_inertia_kg_m2=Sized(j, n["j"]),
    )


def pump_motor_kw(shaft_power_w: float) -> float:
    """Pump motor rating: first standard size >= service factor x shaft power."""
    return standard_rating_kw(PUMP_SERVICE_FACTOR * shaft_power_w / 1e3)


def motor_loss_w(shaft_power_w: float, p_kw: float, poles: int = 4) -> float:
    """Motor loss delivering ``shaft_power_w`` (rated-point efficiency, an estimate)."""
    return shaft_power_w * (1.0 / ie3_efficiency(p_kw, poles) - 1.0)

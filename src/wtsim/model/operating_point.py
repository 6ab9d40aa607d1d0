"""Steady operating point of the rigid rotor at a given wind speed.

Used to start every run at equilibrium, so that a run is settled long before its
end.  Follows the standard variable-speed, pitch-to-feather schedule:

* region 2: rotor speed at the optimal tip-speed ratio (argmax Cp over the table
  at fine pitch, or ``operation.optimal_tsr``), clipped to the minimum and rated
  generator speed; pitch at fine pitch (the actuator's lower end, 0 deg at most);
* region 3: when the electrical power at rated speed and fine pitch would exceed
  rated, rated speed and the pitch solving eta P_aero(theta) = P_rated.

Equilibrium: generator torque = aerodynamic torque / N (the shaft carries the
aerodynamic torque, the generator accelerates neither).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from wtsim.dynamics.aero.rotor_table import rotor_coefficients


@dataclass(frozen=True)
class OperatingPoint:
    wind_m_s: float
    rotor_speed_rad_s: float
    pitch_rad: float
    aero_torque_n_m: float
    gen_torque_n_m: float
    region: str


def steady_operating_point(turbine, wind_m_s: float) -> OperatingPoint:
    d, op, perf = turbine.deck, turbine.process.operation, turbine.performance
    R, rho, N = d.tip_radius_m, d.air_density_kg_m3, d.gearbox_ratio
    eta = d.gen_efficiency * d.gearbox_efficiency
    U = max(float(wind_m_s), 0.1)
    fine = max(min(0.0, np.radians(turbine.process.pitch_actuator.max_angle_deg)),
               np.radians(turbine.process.pitch_actuator.min_angle_deg))
    j = int(np.argmin(np.abs(perf.pitch_rad - fine)))
    lam_opt = op.optimal_tsr or float(perf.tsr[int(np.argmax(perf.cp[:, j]))])

    def cq(lam, th):
        return rotor_coefficients(lam, th, perf.tsr, perf.pitch_rad, perf.cp, perf.ct, perf.cq)[2]

    def torque(om, th):
        return 0.5 * rho * np.pi * R ** 3 * U * U * cq(om * R / U, th)

    w_min = op.min_gen_speed_rad_s / N
    w_rat = op.rated_gen_speed_rad_s / N
    om = float(np.clip(lam_opt * U / R, w_min, w_rat))
    q = torque(om, fine)
    region = "2"
    if U < op.cut_in_wind_m_s:
        region = "1"
    if eta * q * om > op.rated_power_w:
        om = w_rat
        target = op.rated_power_w / eta / om
        th_hi = float(perf.pitch_rad.max())
        f = lambda th: torque(om, th) - target  # noqa: E731
        if f(th_hi) >= 0:
            th = th_hi
        elif f(fine) <= 0:      # at rated speed the rotor just reaches the rated torque at fine pitch
            th = fine
        else:
            from scipy.optimize import brentq    # here only: scipy.optimize takes 0.3 s to import
            th = brentq(f, fine, th_hi, xtol=1e-8)
        return OperatingPoint(U, om, float(th), target, target * d.gearbox_efficiency / N, "3")
    return OperatingPoint(U, om, float(fine), float(q), float(q) * d.gearbox_efficiency / N, region)


def nominal_rotor_speed(turbine) -> Callable[[float], float]:
    """Mean wind [m/s] -> rotor speed [rad/s] of ``turbine``'s steady operating point: the
    nominal speed of the rotationally sampled turbulence, which the blocks take as a callable
    (:meth:`wtsim.external.blade_wind.BladeEffectiveWind.from_spec`, ``rotor_speed``)."""
    def speed(wind_m_s: float) -> float:
        return steady_operating_point(turbine, wind_m_s).rotor_speed_rad_s
    return speed

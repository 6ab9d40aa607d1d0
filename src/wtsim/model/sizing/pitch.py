"""Electric pitch servo (full speed servo with pitch-bearing friction), per blade.

Report 3.6, eqs 3.72-3.76 (:class:`wtsim.devices.params.PitchServoFullSpec`):

* Gear ratio: the servo motor's top speed, 2000 rpm (PM servo class), over the
  controller's pitch rate limit (DISCON ``PC_MaxRat``): 1500 for 8 deg/s.
* Rated blade root bending moment: rated thrust per blade acting at 0.6 R (tip
  losses move the resultant inboard of the 2R/3 of uniform induction; anchor: NREL
  5-MW RootMyc ~10 MN m near rated).  The bearing Coulomb friction is 1.5 % of it
  (report: 1-2 %).
* Drive peak torque at the blade 6 % of the bending moment (four times the bearing
  friction: anchor NREL 5-MW 600 kN m); at the motor, / i.  Torque constant 2 N m/A
  (a 2000 rpm motor on a fixed DC bus has a fixed back-EMF constant), so the current
  limit is the peak motor torque / K_t.  Motor inertia 0.05 kg m^2 x (T_peak /
  400 N m)^(5/3) (geometric similarity: T ~ D^3, J ~ D^5; anchor NREL 5-MW).
* Blade pitch inertia 7.1e-5 x blade mass x R^2 (chord ~ R: anchor NREL 5-MW
  5000 kg m^2 for 17.7 t and 63 m).
* Speed loop: the report's example omega_pt0 = 300 rad/s, beta = 0.5 (Fig. 3.44);
  outer angle loop 20 1/s; minimum speed set-point 0.1 deg/s (report).
* End stops: the controller's minimum pitch - 5 deg (reverse-travel margin) and
  its maximum (feather stop), from DISCON ``PC_MinPit`` / ``PC_MaxPit``.

References: report 3.6; Leonhard, "Control of Electrical Drives", 3rd ed., 2001.
"""
from __future__ import annotations

import math

from wtsim.model.sizing.base import Group, Sized, given
from wtsim.model.sizing.rated import RatedData

MOTOR_TOP_SPEED = 2000.0 * math.pi / 30.0
THRUST_LEVER = 0.6
PEAK_TORQUE_SHARE = 0.06
TORQUE_CONSTANT = 2.0
PITCH_INERTIA_K = 7.10126e-5     # 5000 kg m^2 for 17.7 t at 63 m (NREL 5-MW file)


def rated_bending_moment_n_m(r: RatedData) -> float:
    return r.rated_thrust_n / r.n_blades * THRUST_LEVER * r.rotor_radius_m


def size_pitch_servo(r: RatedData) -> Group:
    """``devices.pitch_servo`` (eqs 3.72-3.76)."""
    i = MOTOR_TOP_SPEED / r.max_pitch_rate_rad_s
    m_bend = rated_bending_moment_n_m(r)
    t_motor = PEAK_TORQUE_SHARE * m_bend / i
    return Group(
        "eqs 3.72-3.76",
        mode=Sized("full", "full PI speed servo with bearing friction"),
        gear_ratio=Sized(i, f"2000 rpm motor top speed / pitch rate {math.degrees(r.max_pitch_rate_rad_s):.3g} deg/s"),
        motor_inertia_kg_m2=Sized(0.05 * (t_motor / 400.0) ** (5.0 / 3.0),
                                  "0.05 kg m^2 x (T_peak / 400 N m)^(5/3) (similarity; anchor NREL 5-MW)"),
        blade_pitch_inertia_kg_m2=Sized(PITCH_INERTIA_K * r.blade_mass_kg * r.rotor_radius_m ** 2,
                                        "7.1e-5 x blade mass x R^2 (anchor: NREL 5-MW 5000 kg m^2)"),
        torque_constant_n_m_a=Sized(TORQUE_CONSTANT, "PM servo on a fixed DC bus (class value, NREL 5-MW)"),
        max_current_a=Sized(t_motor / TORQUE_CONSTANT,
                            f"peak motor torque {t_motor:.4g} N m / K_t; peak = 6 % of M_bend at the blade"),
        natural_frequency_rad_s=Sized(300.0, "report example (Fig. 3.44)"),
        damping_ratio=Sized(0.5, "report example (Fig. 3.44)"),
        position_gain_1_s=Sized(20.0, "outer angle loop (assumption)"),
        max_rate_rad_s=given(r.max_pitch_rate_rad_s, "DISCON PC_MaxRat"),
        bearing_friction_coefficient=Sized(0.015, "report: 1-2 % of the bending moment"),
        friction=Group("report 3.1.3", stick_factor=Sized(1.2, "stick / Coulomb (assumption)"),
                       speed_quantum_rad_s=Sized(0.05, "motor speed quantum (numerics)")),
        min_angle_rad=Sized(r.min_pitch_rad - math.radians(5.0), "PC_MinPit - 5 deg (end stop margin)"),
        max_angle_rad=given(r.max_pitch_rad, "PC_MaxPit (feather stop)"),
        delay_s=Sized(0.0, "no servo delay (report: 0.005 ms effective)"),
        min_speed_setpoint_rad_s=Sized(math.radians(0.1), "0.1 deg/s (report)"),
        rated_bending_moment_n_m=Sized(m_bend, f"T_rat / B x 0.6 R ({r.rated_thrust_n / 1e3:.4g} kN thrust)"),
        substeps=Sized(30, "speed-loop substeps (numerics)"),
    )

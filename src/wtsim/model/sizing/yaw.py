"""Yaw system: brake hydraulics, active yaw brakes, yaw drives, nacelle yaw DOF.

Loads (report 3.4; Burton et al., Wind Energy Handbook, 7.6): the extreme yaw
moment is taken as the rated thrust acting 0.2 R off the rotor axis (rotor
imbalance, shear and yaw misalignment; M_ext = 0.2 T_rat R, anchor: NREL 5-MW
~10 MN m); the yaw brakes hold 1.5 M_ext (the NREL 5-MW file's 15 MN m); the yaw
drives deliver 1/16 of M_ext at their rated torque (the operating yaw moment while
yawing with the bearing friction; anchor: NREL 5-MW 3 x 2.2 kW, 0.64 MN m).

* Yaw rate: the blade tips yaw at 0.55 m/s, within 0.3 ... 0.5 deg/s (a constant
  tip yaw speed keeps the gyroscopic moments in proportion; the NREL 5-MW's
  0.5 deg/s at R = 63 m, ROSCO's ``Y_Rate`` 0.0087 rad/s).  Gear ratio: rated motor speed / yaw
  rate.  Three drives (the block's fault inputs), 85 % yaw gear efficiency, 2 %
  viscous loss.
* Brake ring radius 0.44 x the tower-top diameter (inside the tower flange; anchor
  1.7 m at 3.87 m).  Linings f = 0.4, on at 20 bar, design torque at the rated
  system pressure 150 bar (pump 160 bar minus the check-valve drop).  Release
  time 2 s.
* Brake pump flow in proportion to the lining force T_brk / (f R) (cylinder volume
  to fill: anchor 2.5 l/min for 22 MN), at 160 bar, phi_max = 1.3 phi, eta 0.75;
  data-sheet leakages and valve flows in proportion to the pump flow; the control
  valve passes the release flow (eq 3.56 with the release time) + 5 %.
* Yaw bearing Coulomb friction 0.034 x tower-top weight x ring radius (slewing
  ring with the tilting moment folded in; anchor: NREL 5-MW 0.2 MN m).
* Nacelle inertia: ElastoDyn NacYIner.

References: report 3.4, eqs 3.51-3.61; Burton, Jenkins, Sharpe, Bossanyi, "Wind
Energy Handbook", 2nd ed., 2011, 7.6.
"""
from __future__ import annotations

import math

from wtsim.model.sizing.base import Group, Sized, given
from wtsim.model.sizing.motors import motor_section, standard_rating_kw
from wtsim.model.sizing.pumps import TwoStorageLaw, pump_motor, pump_section, two_storage_section
from wtsim.model.sizing.rated import G, RatedData

PUMP_PRESSURE_PA = 1.6e7
BRAKE_ON_PA = 2.0e6
FRICTION = 0.4
RELEASE_S = 2.0
N_DRIVES = 3
GEAR_EFFICIENCY = 0.85
ECCENTRICITY = 0.2
FLOW_PER_NEWTON = 1.88889e-12    # 2.5 l/min for 22 MN (NREL 5-MW file)
TIP_YAW_SPEED = 0.55             # m/s: 0.5 deg/s at R = 63 m (NREL 5-MW file)
BEARING_MU = 0.034
LAW = TwoStorageLaw(anchor="anchor: NREL 5-MW yaw hydraulics", pump_leak_ratio=0.02, system_leak_ratio=0.008,
                    relief_rated_ratio=1.2, relief_max_ratio=2.0, check_max_ratio=2.0, valve_switch_s=0.2)


def extreme_yaw_moment_n_m(r: RatedData) -> float:
    return ECCENTRICITY * r.rated_thrust_n * r.rotor_radius_m


def yaw_rate_rad_s(r: RatedData) -> float:
    return min(math.radians(0.5), max(math.radians(0.3), TIP_YAW_SPEED / r.rotor_radius_m))


def size_yaw(r: RatedData) -> Group:
    """``devices.yaw`` (eqs 3.51-3.61)."""
    m_ext = extreme_yaw_moment_n_m(r)
    t_brake = 1.5 * m_ext
    ring = 0.44 * r.tower_top_diameter_m
    p_design = PUMP_PRESSURE_PA - LAW.check_drop_pa
    force = t_brake / (FRICTION * ring)
    flow = FLOW_PER_NEWTON * force
    pump = pump_section(flow, f"{FLOW_PER_NEWTON:.3g} m^3/s per N x lining force {force / 1e6:.3g} MN (cylinder volume; "
                        "anchor: NREL 5-MW 2.5 l/min for 22 MN)",
                        PUMP_PRESSURE_PA, "160 bar brake hydraulics (class value)", 1.296, 0.75,
                        "class value, NREL 5-MW")
    pump_mot, _ = pump_motor(pump)
    q = pump["rated_flow_m3_s"].v
    c_s, g_sl = LAW.system_capacity(q, PUMP_PRESSURE_PA)
    p_max = LAW.highest_pressure_pa()
    g_sv = c_s * math.log(p_max / BRAKE_ON_PA) / (RELEASE_S - LAW.valve_switch_s) - g_sl
    # drives
    rate = yaw_rate_rad_s(r)
    t_drive = m_ext / 16.0
    p_motor = t_drive * rate / (N_DRIVES * GEAR_EFFICIENCY)
    kw = standard_rating_kw(p_motor / 1e3)
    drive_motor = motor_section(kw, f"first IEC 60072-1 rating >= M_ext/16 x yaw rate / (3 x 0.85) = "
                                    f"{p_motor / 1e3:.3g} kW")
    w_motor = drive_motor["rated_speed_rad_s"].v
    return Group(
        "eqs 3.51-3.61",
        pump_motor=pump_mot,
        pump=pump,
        hydraulics=two_storage_section(LAW, q, 1.05 * g_sv * p_max,
                                       f"1.05 x the flow of a {RELEASE_S:g} s release from {p_max / 1e5:g} bar "
                                       "(eq 3.56)"),
        brake=Group(
            "eqs 3.60-3.61",
            design_torque_n_m=Sized(t_brake, f"1.5 x M_ext = 1.5 x 0.2 x T_rat x R ({r.rated_thrust_n / 1e3:.4g} kN "
                                             "thrust; anchor: NREL 5-MW 15 MN m)"),
            design_pressure_pa=Sized(p_design, "rated system pressure: pump 160 bar - check valve 10 bar"),
            brake_on_pressure_pa=Sized(BRAKE_ON_PA, "linings touch at 20 bar (assumption)"),
            friction_coefficient=Sized(FRICTION, "organic linings (class value)"),
            ring_radius_m=Sized(ring, f"0.44 x tower-top diameter {r.tower_top_diameter_m:.4g} m (AeroDyn TwrDiam)"),
            release_time_s=Sized(RELEASE_S, "assumption"),
        ),
        drives=Group(
            "eq 3.59",
            motor=drive_motor,
            n_motors=Sized(N_DRIVES, "three drives (the yaw block's three motor-fault inputs)"),
            gear_ratio=Sized(w_motor / rate, f"rated motor speed / yaw rate {math.degrees(rate):.3g} deg/s "
                                             "(blade tips at 0.55 m/s, within 0.3 .. 0.5 deg/s)"),
            gear_efficiency=Sized(GEAR_EFFICIENCY, "planetary yaw gear + pinion (class value)"),
            viscous_loss_fraction=Sized(0.02, "assumption"),
        ),
        nacelle_inertia_kg_m2=given(r.nacelle_yaw_inertia_kg_m2, "ElastoDyn NacYIner"),
        bearing_friction_n_m=Sized(BEARING_MU * r.tower_top_mass_kg * G * ring,
                                   f"{BEARING_MU} x tower-top weight ({r.tower_top_mass_kg / 1e3:.4g} t) x ring radius "
                                   "(anchor: NREL 5-MW 0.2 MN m)"),
        friction=Group("report 3.1.3", stick_factor=Sized(1.2, "stick / Coulomb (assumption)"),
                       speed_quantum_rad_s=Sized(0.0115 * rate, "1.15 % of the yaw rate (numerics)")),
        vane_time_constant_s=Sized(10.0, "wind-vane low pass (assumption)"),
        initial_yaw_rad=Sized(0.0, "aligned"),
        substeps=Sized(4, "hydraulics and mechanics substeps (numerics)"),
    )

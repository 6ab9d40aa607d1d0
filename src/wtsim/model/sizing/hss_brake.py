"""Fail-safe hydraulic HSS brake and its disc's thermal network.

**Brake** (report 3.5, eqs 3.62-3.71).  Design torque: the deck's ``HSSBrTqF`` when
it gives one, else 0.652 x the rated HSS torque (the NREL 5-MW ratio HSSBrTqF /
VS_RtTq = 28 116 / 43 094: a brake that holds the rotor and stops it from rated
speed after the blades have pitched).  Apply time: ``HSSBrDT``, else 0.6 s (NREL
5-MW).  Disc friction radius 0.35 m x (T / 28 116 N m)^(1/3) (geometric similarity
at constant lining pressure, anchor NREL 5-MW); linings f = 0.4; braking starts
below 100 bar.  The spring force then follows (eq 3.71).  The pump keeps the brake
released: its flow is in proportion to the spring force (cylinder volume; anchor
1.5 l/min for 0.2 MN) at 160 bar, phi_max 1.28 phi, eta 0.75; data-sheet leakages
and valve flows in proportion; the control valve passes the apply flow (eq 3.67 with
the apply time, down to 5 % of the brake-on pressure) + 5 %.  The HSS-equivalent
inertia is GenIner + J_rotor / GBRatio^2; the stick-friction speed quantum 8.1e-5
x rated generator speed (0.01 rad/s at 1174 rpm).

**Disc thermal network** (eqs 4.60-4.68).  Design: a full stop from rated speed at
the design torque heats the outer ring by 300 K (the design derivation finds the
conductances); the rings' masses scale with the stop energy 1/2 J Omega^2, which
keeps the adiabatic rise at 1.27 x the design rise (anchor: NREL 5-MW 200 kg outer,
150 kg inner ring for 35 MJ).

References: report 3.5, 4.4; Limpert, "Brake Design and Safety", 3rd ed., 2011, ch. 3.
"""
from __future__ import annotations

import math

from wtsim.model.sizing.base import Group, Sized, given
from wtsim.model.sizing.pumps import TwoStorageLaw, pump_motor, pump_section, two_storage_section
from wtsim.model.sizing.rated import RatedData

PUMP_PRESSURE_PA = 1.6e7
BRAKE_ON_PA = 1.0e7
FRICTION = 0.4
TORQUE_RATIO = 0.652446          # HSSBrTqF / VS_RtTq of the NREL 5-MW
ANCHOR_TORQUE = 28116.2
ANCHOR_RADIUS = 0.35
FLOW_PER_NEWTON = 1.24483e-10    # 1.5 l/min for 200.8 kN (NREL 5-MW file)
RING_KG_PER_J = 5.68999e-6       # 200 kg outer ring for the NREL 5-MW's 35.15 MJ
QUANTUM_PER_SPEED = 8.13606e-5   # 0.01 rad/s at the NREL 5-MW rated speed
LAW = TwoStorageLaw(anchor="anchor: NREL 5-MW brake hydraulics", pump_leak_ratio=0.02,
                    system_leak_ratio=1.0 / 150.0, relief_rated_ratio=2.0, relief_max_ratio=2.0, check_max_ratio=2.0,
                    valve_switch_s=0.1)


def design_torque(r: RatedData) -> tuple[float, str]:
    if r.hss_brake_torque_n_m:
        return r.hss_brake_torque_n_m, "ServoDyn HSSBrTqF"
    return TORQUE_RATIO * r.rated_torque_n_m, (f"{TORQUE_RATIO:.3f} x rated HSS torque (the deck gives none; "
                                               "NREL 5-MW HSSBrTqF / VS_RtTq)")


def apply_time(r: RatedData) -> tuple[float, str]:
    if r.hss_brake_deploy_s:
        return r.hss_brake_deploy_s, "ServoDyn HSSBrDT"
    return 0.6, "0.6 s: the deck gives none (NREL 5-MW HSSBrDT)"


def size_hss_brake(r: RatedData) -> Group:
    """``devices.hss_brake`` (eqs 3.62-3.71)."""
    t, t_note = design_torque(r)
    radius = ANCHOR_RADIUS * (t / ANCHOR_TORQUE) ** (1.0 / 3.0)
    spring = t / (FRICTION * radius)
    pump = pump_section(FLOW_PER_NEWTON * spring,
                        f"{FLOW_PER_NEWTON:.3g} m^3/s per N x spring force {spring / 1e3:.4g} kN (cylinder volume; "
                        "anchor: NREL 5-MW 1.5 l/min for 0.2 MN)",
                        PUMP_PRESSURE_PA, "160 bar brake hydraulics (class value)", 1.28, 0.75,
                        "class value, NREL 5-MW")
    motor, _ = pump_motor(pump)
    q = pump["rated_flow_m3_s"].v
    apply_s, apply_note = apply_time(r)
    c_s, g_sl = LAW.system_capacity(q, PUMP_PRESSURE_PA)
    p_max = LAW.highest_pressure_pa()
    g_sv = c_s * math.log(p_max / (0.05 * BRAKE_ON_PA)) / (apply_s - LAW.valve_switch_s) - g_sl
    return Group(
        "eqs 3.62-3.71",
        pump_motor=motor,
        pump=pump,
        hydraulics=two_storage_section(LAW, q, 1.05 * g_sv * p_max,
                                       f"1.05 x the flow of a {apply_s:g} s apply from {p_max / 1e5:g} bar (eq 3.67)"),
        design_torque_n_m=(given if r.hss_brake_torque_n_m else Sized)(t, t_note),
        brake_on_pressure_pa=Sized(BRAKE_ON_PA, "braking starts below 100 bar (assumption)"),
        friction_coefficient=Sized(FRICTION, "sintered linings (class value)"),
        disc_radius_m=Sized(radius, "0.35 m x (T / 28 116 N m)^(1/3) (similarity; anchor NREL 5-MW)"),
        apply_time_s=given(apply_s, apply_note),
        friction=Group("report 3.1.3", stick_factor=Sized(1.2, "stick / Coulomb (assumption)"),
                       speed_quantum_rad_s=Sized(QUANTUM_PER_SPEED * r.rated_gen_speed_rad_s,
                                                 "8.1e-5 x rated generator speed (numerics)")),
        hss_inertia_kg_m2=Sized(r.hss_inertia_kg_m2, "GenIner + rotor inertia / GBRatio^2"),
        substeps=Sized(4, "hydraulics and mechanics substeps (numerics)"),
    )


def size_brake_thermal(r: RatedData) -> Group:
    """``thermal.brake`` (eqs 4.60-4.68)."""
    e = r.stop_energy_j
    m_o = RING_KG_PER_J * e
    law = f"{RING_KG_PER_J:.4g} kg/J x stop energy {e / 1e6:.4g} MJ (anchor: NREL 5-MW 200 kg for 35.15 MJ)"
    return Group(
        "eqs 4.60-4.68",
        design_max_outer_rise_k=Sized(300.0, "full stop from rated speed at the design torque (assumption)"),
        design_speed_rad_s=given(r.rated_gen_speed_rad_s, "rated generator speed"),
        outer_ring=Group("braking track", mass_kg=Sized(m_o, law),
                         specific_heat_j_kg_k=Sized(460.0, "steel")),
        inner_ring=Group("disc hub", mass_kg=Sized(0.75 * m_o, "0.75 x the outer ring (anchor: NREL 5-MW 150 kg)"),
                         specific_heat_j_kg_k=Sized(460.0, "steel")),
        outer_to_surrounding_fraction=Sized(0.1, "assumption"),
        inner_to_surrounding_fraction=Sized(0.2, "assumption"),
    )

"""Generator: losses, water cooling circuit with roof radiator, thermal network.

**Losses** (report 3.3, eqs 3.37-3.39).  Rated shaft power P / GenEff (the torque
the controller commands at rated, ``VS_RtTq``, times rated speed); the generator's
own efficiency is GenEff x GBoxEff / eta_gbx (= GenEff / 0.97 when the deck lumps
the gearbox into GenEff, GenEff itself when the deck gives GBoxEff; see
:mod:`.gearbox`).  Stator voltage 690 V (low-voltage DFIG) while the rated stator
current stays within 5 kA, else 3.3 kV (medium voltage); cos phi 0.95.  The
rated loss Q = P_mech (1 - eta) splits into stator copper 46.5 %, rotor copper
29.6 % (anchor: the NREL 5-MW file's 66 and 42 kW of 142 kW; a direct drive's
permanent-magnet rotor: 5 %, stator 60 %, assumption) and the mechanical rest
(bearings 15 % + 15 % of it, ventilation the remainder, eq 3.39); the phase
resistances follow from the copper losses at the rated currents, rotor current
0.4 x stator current (turns ratio ~1:2.5).

**Water circuit** (eqs 3.40-3.50).  The water takes the gearbox HEX heat and 72.9 %
of the stator copper loss (the water jacket; the rest of the copper loss leaves by
the air gap and housing into the nacelle; anchor: NREL 5-MW 48 of 66 kW) with a
9.5 K rise over the circuit at rated (anchor: 300 l/min for 183 kW), so
phi = (Q_hex + Q_jacket) / (rho c 9.5 K).  Pump at 2.5 bar, phi_max 1.6 phi,
eta_drv 0.55; single-speed motor of :mod:`.motors`; pressure holder tau 2 s.
Radiator: out 38 degC at 25 degC ambient (chain), roof wind 0.8 x rated wind,
25 % still-air share, water volume 3.27e-4 m^3 per kW of duty (anchor 60 l for
183 kW).  The chain temperatures follow: generator water in = HEX water outlet
(eq 3.32), out = in + Q_jacket / (rho c phi) = radiator inlet.

**Thermal network** (eqs 4.46-4.59).  Rated temperatures of a class-F machine at a
B rise (design, as the NREL 5-MW file) and the chain's water temperatures; the
storages scale with the generator mass: 6.4737 (P/kW)^0.9223 kg for a high-speed
geared generator, 37.68 kg/(kN m) x rated torque for a direct drive (NREL cost
and scaling model, Fingersh et al. 2006), anchored at the NREL 5-MW split.

References: report 3.3, 4.4; Fingersh, Hand, Laxson, NREL/TP-500-40566 (2006);
Boldea, "Variable Speed Generators" (2015), ch. 2-3; Pyrhonen et al., "Design of
Rotating Electrical Machines" (2014), ch. 10.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from wtsim.model.sizing.base import Group, Sized, given, round_sig
from wtsim.model.sizing.gearbox import GearboxHeat, gearbox_efficiency
from wtsim.model.sizing.motors import motor_loss_w, pump_motor_kw
from wtsim.model.sizing.nacelle import AMBIENT_K, C0, RADIATOR_OUT_K, SURROUNDING_K
from wtsim.model.sizing.pumps import WATER, circuit_section, fluid_section, pump_motor, pump_section, rho_c
from wtsim.model.sizing.rated import RatedData

COS_PHI = 0.95
MAX_LV_CURRENT_A = 5000.0
STATOR_CU_SHARE = {False: 0.465, True: 0.60}       # by direct_drive
ROTOR_CU_SHARE = {False: 0.296, True: 0.05}
ROTOR_CURRENT_RATIO = 0.4
JACKET_SHARE = 0.729
CIRCUIT_RISE_K = 9.5
PUMP_PRESSURE_PA, PUMP_MAX_RATIO, PUMP_EFFICIENCY = 2.5e5, 1.6, 0.55
RADIATOR_M3_PER_W = 3.27332e-7      # 60 l for 183.3 kW (NREL 5-MW file)
#: storage shares of the generator mass law [-] and specific heats: the NREL 5-MW file's 1500, 7000,
#: 900, 5000, 5, 60, 6000, 150, 150 kg over the law's 16.70 t at 5 MW
MASS_SHARE = {"stator_cu": (0.0898212, 385.0), "stator_fe": (0.419165, 460.0), "rotor_cu": (0.0538927, 385.0),
              "rotor_fe": (0.299404, 460.0), "air": (2.99404e-4, 1005.0), "water": (3.59285e-3, 3700.0),
              "housing": (0.359285, 500.0), "front_bearing": (8.98212e-3, 460.0),
              "rear_bearing": (8.98212e-3, 460.0)}


def generator_mass_law_kg(r: RatedData) -> float:
    if r.direct_drive:
        return 37.68 * r.rated_torque_n_m / 1e3
    return 6.4737 * (r.rated_power_w / 1e3) ** 0.9223



def generator_efficiency(r: RatedData) -> float:
    """The generator's own rated efficiency (the gearbox loss is the gearbox model's)."""
    return r.generator_efficiency * r.gearbox_efficiency / gearbox_efficiency(r)


def stator_voltage_v(r: RatedData) -> float:
    """690 V while the rated stator current stays <= 5 kA, else 3.3 kV."""
    for v in (690.0, 3300.0, 6600.0):
        if r.rated_power_w / (math.sqrt(3.0) * v * COS_PHI) <= MAX_LV_CURRENT_A:
            return v
    return 11000.0


@dataclass(frozen=True)
class GeneratorHeat:
    loss_w: float
    stator_cu_w: float
    rotor_cu_w: float
    bearing_w: float           # front + rear
    jacket_w: float            # stator -> water
    to_nacelle_w: float
    water_flow_m3_s: float
    water_in_k: float          # generator inlet = HEX water outlet (or radiator outlet)
    water_out_k: float
    radiator_heat_w: float
    pump_loss_w: float
    stator_current_a: float


def generator_heat(r: RatedData, gbx: GearboxHeat | None) -> GeneratorHeat:
    p_mech = r.rated_gen_mech_power_w
    loss = p_mech * (1.0 - generator_efficiency(r))
    q_s = STATOR_CU_SHARE[r.direct_drive] * loss
    q_r = ROTOR_CU_SHARE[r.direct_drive] * loss
    q_b = 0.30 * (loss - q_s - q_r)
    jacket = JACKET_SHARE * q_s
    q_hex = gbx.hex_water_heat_w if gbx is not None else 0.0
    flow = round_sig((q_hex + jacket) / (rho_c(WATER) * CIRCUIT_RISE_K))
    w = rho_c(WATER) * flow
    t_in = RADIATOR_OUT_K + q_hex / w
    t_out = t_in + jacket / w
    p_hyd = PUMP_PRESSURE_PA * flow
    p_shaft = p_hyd / PUMP_EFFICIENCY
    i_s = r.rated_power_w / (math.sqrt(3.0) * stator_voltage_v(r) * COS_PHI)
    return GeneratorHeat(loss, q_s, q_r, q_b, jacket, q_s + q_r + q_b - jacket, flow, t_in, t_out,
                         w * (t_out - RADIATOR_OUT_K),
                         p_shaft - p_hyd + motor_loss_w(p_shaft, pump_motor_kw(p_shaft)), i_s)


def size_generator(r: RatedData, h: GeneratorHeat) -> Group:
    """``devices.generator`` (eqs 3.37-3.39)."""
    eta = generator_efficiency(r)
    dd = r.direct_drive
    i_s = h.stator_current_a
    i_r = ROTOR_CURRENT_RATIO * i_s
    s_share, r_share = STATOR_CU_SHARE[dd], ROTOR_CU_SHARE[dd]
    anchor = "assumption, permanent-magnet rotor" if dd else "anchor: NREL 5-MW file"
    return Group(
        "eqs 3.37-3.39",
        rated_mech_power_w=Sized(r.rated_gen_mech_power_w, "P / GenEff: rated torque VS_RtTq x rated speed"),
        rated_elec_power_w=given(r.rated_power_w, "rated power (VS_RtPwr)"),
        rated_speed_rad_s=given(r.rated_gen_speed_rad_s, "rated generator speed (PC_RefSpd)"),
        rated_efficiency=Sized(eta, "GenEff x GBoxEff / eta_gbx: the generator's own share"),
        stator_voltage_v=Sized(stator_voltage_v(r), "690 V while I_s,rat <= 5 kA, else 3.3 kV (assumption)"),
        stator_cos_phi=Sized(COS_PHI, "assumption"),
        stator_resistance_ohm=Sized(h.stator_cu_w / (3.0 * i_s ** 2),
                                    f"stator Cu = {s_share:g} x rated loss at I_s = {i_s:.0f} A ({anchor})"),
        rotor_resistance_ohm=Sized(h.rotor_cu_w / (3.0 * i_r ** 2),
                                   f"rotor Cu = {r_share:g} x rated loss at I_r = {i_r:.0f} A ({anchor})"),
        rotor_stator_current_ratio=Sized(ROTOR_CURRENT_RATIO, "assumption (turns ratio ~ 1:2.5)"),
        front_bearing_fraction=Sized(0.15, "of the rated mechanical loss (assumption)"),
        rear_bearing_fraction=Sized(0.15, "of the rated mechanical loss (assumption)"),
    )


def size_generator_cooling(r: RatedData, h: GeneratorHeat) -> Group:
    """``devices.generator_cooling`` (eqs 3.40-3.50)."""
    src = "gearbox HEX + " if not r.direct_drive else ""
    pump = pump_section(h.water_flow_m3_s,
                        f"{src}jacket {h.radiator_heat_w / 1e3:.4g} kW at a {CIRCUIT_RISE_K:g} K circuit rise "
                        "(anchor: NREL 5-MW 300 l/min)",
                        PUMP_PRESSURE_PA, "2.5 bar glycol water circuit (class value)", PUMP_MAX_RATIO,
                        PUMP_EFFICIENCY, "class value, NREL 5-MW")
    motor, kw = pump_motor(pump)
    return Group(
        "eqs 3.40-3.50",
        motor=motor,
        pump=pump,
        circuit=circuit_section(2.0, "pressure holder: large capacity, report", 0.5e5,
                                "0.5 bar pre-pressure of the holder (assumption)", kw),
        hex_resistance_fraction=(Sized(0.0, "no gearbox HEX in the loop (direct drive)") if r.direct_drive
                                 else Sized(0.3, "assumption: share of R_sys,rat (eq 3.43)")),
        radiator_resistance_fraction=Sized(0.3, "assumption: share of R_sys,rat"),
        water=fluid_section(WATER, "30 % glycol water"),
        radiator=Group(
            "eqs 3.45-3.50",
            rated_in_temp_k=Sized(h.water_out_k, "= generator water outlet at rated (chain)"),
            rated_out_temp_k=Sized(RADIATOR_OUT_K, "38 degC (chain)"),
            rated_ambient_temp_k=Sized(AMBIENT_K, "25 degC rated ambient (chain)"),
            rated_roof_wind_m_s=Sized(0.8 * r.rated_wind_m_s, "roof factor 0.8 x rated wind"),
            still_air_fraction=Sized(0.25, "assumption: radiation + natural convection share"),
            roof_wind_factor=Sized(0.8, "nacelle-roof speed-up below the rotor (assumption)"),
            water_volume_m3=Sized(RADIATOR_M3_PER_W * h.radiator_heat_w,
                                  f"3.27e-4 m^3/kW x {h.radiator_heat_w / 1e3:.4g} kW (anchor: NREL 5-MW 60 l)"),
        ),
        motor_substeps=Sized(4, "motor speed substeps (numerics)"),
    )


def size_generator_thermal(r: RatedData, h: GeneratorHeat) -> Group:
    """``thermal.generator`` (eqs 4.46-4.59)."""
    m_gen = generator_mass_law_kg(r)
    law = (f"37.68 kg/(kN m) x T_rat = {m_gen / 1e3:.4g} t (Fingersh 2006, direct drive)" if r.direct_drive
           else f"6.4737 (P/kW)^0.9223 kg = {m_gen / 1e3:.4g} t (Fingersh 2006, high-speed generator)")

    def mass(name, what):
        f, c = MASS_SHARE[name]
        return Group(what, mass_kg=Sized(f * m_gen, f"{f:.4g} x {law}; split of NREL 5-MW"),
                     specific_heat_j_kg_k=Sized(c, {385.0: "copper", 460.0: "steel", 1005.0: "air",
                                                    3700.0: "30 % glycol water", 500.0: "cast iron"}[c]))

    fixed = "class F at a B rise (design, as NREL 5-MW)"
    return Group(
        "eqs 4.46-4.59",
        rated_stator_cu_temp_k=Sized(C0 + 110.0, f"110 degC, {fixed}"),
        rated_stator_fe_temp_k=Sized(C0 + 95.0, f"95 degC, {fixed}"),
        rated_rotor_cu_temp_k=Sized(C0 + 120.0, f"120 degC, {fixed}"),
        rated_rotor_fe_temp_k=Sized(C0 + 105.0, f"105 degC, {fixed}"),
        rated_air_out_temp_k=Sized(C0 + 60.0, "60 degC air-gap outlet (design)"),
        rated_housing_temp_k=Sized(C0 + 55.0, "55 degC housing (design)"),
        rated_front_bearing_temp_k=Sized(C0 + 70.0, "70 degC (design)"),
        rated_rear_bearing_temp_k=Sized(C0 + 70.0, "70 degC (design)"),
        rated_water_in_temp_k=Sized(h.water_in_k, ("= radiator outlet (no gearbox HEX)" if r.direct_drive
                                                   else "= HEX water outlet, eq 3.32 (chain)")),
        rated_water_out_temp_k=Sized(h.water_out_k, f"in + jacket {h.jacket_w / 1e3:.4g} kW / (rho c phi) (chain)"),
        rated_surrounding_temp_k=Sized(SURROUNDING_K, "35 degC nacelle (chain)"),
        stator_to_air_fraction=Sized(0.15, "assumption: stator Cu loss to the air gap"),
        front_bearing_to_housing_fraction=Sized(0.5, "assumption"),
        rear_bearing_to_housing_fraction=Sized(0.5, "assumption"),
        rotor_section_coupling=Sized(0.05, "assumption"),
        stator_section_coupling=Sized(0.05, "assumption"),
        stator_cu=mass("stator_cu", "stator copper, three phases"),
        stator_fe=mass("stator_fe", "stator iron"),
        rotor_cu=mass("rotor_cu", "rotor copper" if not r.direct_drive else "rotor magnets"),
        rotor_fe=mass("rotor_fe", "rotor iron"),
        air=mass("air", "air-gap air"),
        water=mass("water", "jacket water"),
        housing=mass("housing", "housing"),
        front_bearing=mass("front_bearing", "front bearing"),
        rear_bearing=mass("rear_bearing", "rear bearing"),
    )

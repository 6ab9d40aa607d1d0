"""Gearbox: loss model, lubrication and cooling system, thermal network (geared turbines).

**Losses** (report 3.2, eqs 3.13-3.19): rated LSS torque and speed from the rated
generator torque (ROSCO ``VS_RtTq`` x ``GBRatio``) and speed; the rated efficiency is
ElastoDyn's ``GBoxEff`` when the deck gives one below 100 %, else 97 % (the deck
lumps the gearbox loss into ``GenEff``: a 3-stage gearbox loses ~1 % per stage,
and the generator keeps GenEff / 0.97).  Design speed and torque 1.5 and 1.25 x
rated (report example, Fig. 3.10); the torque-proportional loss C_T = 40 % of the
rated loss; bearing shares 10 % (slow shaft) and 15 % (fast shaft) of the rated loss
(assumptions of the NREL 5-MW file).

**Oil system** (eqs 3.20-3.36): the oil flow carries 87.7 % of the rated loss to the
heat exchanger at the rated 65 -> 46 degC oil temperature drop (anchor: NREL 5-MW,
250 l/min for 159 kW; the rest leaves the housing and bearings into the nacelle, as
the gearbox thermal network needs), phi = 0.877 Q_loss / (rho c dtheta).  Pump at
6 bar (splash lubrication class), phi_max = 1.6 phi, eta_drv = 0.6; the two-speed
drive of :mod:`.motors`.  Resistance shares of filter, bypass valve and HEX 30, 10
and 25 % of R_sys,rat; thermostatic valve switching at 45 degC; HEX volumes
proportional to its duty (8.6e-5 m^3 oil and 7.2e-5 m^3 water per kW, anchor NREL
5-MW plate HEX 12 l / 10 l for 139 kW).

**Thermal network** (eqs 4.38-4.45): rated temperatures of the chain
(:mod:`.nacelle`); the solid storages scale with the gearbox mass, which goes as the
rated LSS torque^0.759 (NREL cost and scaling model, Fingersh et al. 2006,
three-stage planetary/helical gearbox), anchored at the NREL 5-MW storages; the oil
mass is the sump filling, 95 s of rated flow (anchor: 350 kg for 250 l/min).

A direct drive (gear ratio 1) has none of these: the functions return ``None``.

References: report 3.2, 4.4; Anderson & Loewenthal, NASA TP-1622 (1980);
L. Fingersh, M. Hand, A. Laxson, "Wind Turbine Design Cost and Scaling Model",
NREL/TP-500-40566, 2006; ISO/TR 14179-1/-2 (gearbox thermal capacity).
"""
from __future__ import annotations

from dataclasses import dataclass

from wtsim.model.sizing.base import Group, Sized, given, round_sig
from wtsim.model.sizing.motors import (DAHLANDER_LOW_RATIO, motor_loss_w, motor_section, pump_motor_kw,
                                       standard_rating_at_most_kw)
from wtsim.model.sizing.nacelle import C0, RADIATOR_OUT_K, SURROUNDING_K
from wtsim.model.sizing.pumps import OIL, circuit_section, fluid_section, pump_motor, pump_section, rho_c
from wtsim.model.sizing.rated import RatedData

LUMPED_EFFICIENCY = 0.97
OIL_HEAT_SHARE = 0.877
SUMP_K, OIL_IN_K = C0 + 65.0, C0 + 46.0
MESH_K, HOUSING_K, SSB_K, FSB_K = C0 + 80.0, C0 + 50.0, C0 + 72.0, C0 + 82.0
HEX_OIL_LEAK, HEX_WATER_LEAK = 0.02, 0.01
PUMP_PRESSURE_PA, PUMP_MAX_RATIO, PUMP_EFFICIENCY = 6.0e5, 1.6, 0.6
MASS_EXPONENT = 0.759
#: storage mass [kg] per (rated LSS torque / MN m)^0.759, specific heat, what: the NREL 5-MW file's
#: 3000, 25000, 1000 and 200 kg at its 4.18 MN m
MASS_COEF = {"mesh": (1013.08, 460.0, "gears, steel"), "housing": (8442.31, 500.0, "housing, cast iron"),
             "ssb": (337.692, 460.0, "slow-shaft bearings"), "fsb": (67.5385, 460.0, "fast-shaft bearings")}
SUMP_FILL_S = 95.4545          # 350 kg of VG 320 for 250 l/min (NREL 5-MW file)
HEX_OIL_M3_PER_W = 8.61265e-8       # 12 l for 139.3 kW (NREL 5-MW file)
HEX_WATER_M3_PER_W = 7.17721e-8     # 10 l


def gearbox_efficiency(r: RatedData) -> float:
    """Rated gearbox efficiency: GBoxEff, or 97 % when the deck lumps it into GenEff."""
    if r.direct_drive:
        return 1.0
    return r.gearbox_efficiency if r.gearbox_efficiency < 1.0 else LUMPED_EFFICIENCY


def _efficiency_note(r: RatedData) -> str:
    if r.gearbox_efficiency < 1.0:
        return "ElastoDyn GBoxEff"
    return "assumption 3 x ~1 %/stage: the deck's GBoxEff 100 % lumps the loss into GenEff"


@dataclass(frozen=True)
class GearboxHeat:
    """The gearbox side of the rated heat balance."""

    loss_w: float              # (1 - eta) P_lss
    oil_flow_m3_s: float
    hex_oil_heat_w: float      # Q_1phi: oil -> HEX
    hex_water_heat_w: float    # Q_2phi: HEX -> water (eq 3.30-3.32)
    hex_leak_w: float
    to_nacelle_w: float        # housing and bearings
    pump_loss_w: float


def gearbox_heat(r: RatedData) -> GearboxHeat | None:
    if r.direct_drive:
        return None
    loss = (1.0 - gearbox_efficiency(r)) * r.rated_lss_torque_n_m * r.rated_rotor_speed_rad_s
    flow = round_sig(OIL_HEAT_SHARE * loss / (rho_c(OIL) * (SUMP_K - OIL_IN_K)))
    q1 = rho_c(OIL) * flow * (SUMP_K - OIL_IN_K)          # on the flow the section holds (eq 3.27)
    q12 = (1.0 - HEX_OIL_LEAK) * q1
    q2 = q12 / (1.0 + HEX_WATER_LEAK)
    p_hyd = PUMP_PRESSURE_PA * flow
    p_shaft = p_hyd / PUMP_EFFICIENCY
    return GearboxHeat(loss, flow, q1, q2, (q1 - q12) + (q12 - q2), loss - q1,
                       p_shaft - p_hyd + motor_loss_w(p_shaft, pump_motor_kw(p_shaft)))


def size_gearbox(r: RatedData) -> Group | None:
    """``devices.gearbox`` (eqs 3.13-3.19)."""
    if r.direct_drive:
        return None
    eta = gearbox_efficiency(r)
    return Group(
        "eqs 3.13-3.19",
        rated_torque_n_m=Sized(r.rated_lss_torque_n_m, f"VS_RtTq {r.rated_torque_n_m:.6g} N m x GBRatio (LSS)"),
        rated_speed_rad_s=Sized(r.rated_rotor_speed_rad_s, "rated generator speed / GBRatio"),
        rated_efficiency=given(eta, _efficiency_note(r)),
        gear_ratio=given(r.gear_ratio, "ElastoDyn GBRatio"),
        design_speed_ratio=Sized(1.5, "report example (Fig. 3.10)"),
        design_torque_ratio=Sized(1.25, "report example (Fig. 3.10)"),
        torque_loss_fraction=Sized(0.4 * (1.0 - eta), "C_T = 40 % of the rated torque loss (assumption)"),
        ssb_loss_fraction=Sized(0.10, "assumption: planet-carrier bearings"),
        fsb_loss_fraction=Sized(0.15, "assumption: HSS bearings"),
    )


def size_gearbox_oil(r: RatedData) -> Group | None:
    """``devices.gearbox_oil`` (eqs 3.20-3.36)."""
    h = gearbox_heat(r)
    if h is None:
        return None
    pump = pump_section(h.oil_flow_m3_s,
                        f"carries {OIL_HEAT_SHARE:g} x the {h.loss_w / 1e3:.4g} kW rated loss at 65 -> 46 degC "
                        "(anchor: NREL 5-MW 250 l/min)",
                        PUMP_PRESSURE_PA, "6 bar splash lubrication (class value)", PUMP_MAX_RATIO,
                        PUMP_EFFICIENCY, "class value, NREL 5-MW")
    motor_high, kw = pump_motor(pump)
    kw_low = standard_rating_at_most_kw(DAHLANDER_LOW_RATIO * kw)
    motor_low = motor_section(kw_low, f"largest rating <= {DAHLANDER_LOW_RATIO} x {kw:g} kW (4/8-pole Dahlander "
                                      "low-speed winding)", poles=8,
                              rotor_inertia_kg_m2=motor_high["rotor_inertia_kg_m2"].v)
    q1 = h.hex_oil_heat_w
    return Group(
        "eqs 3.20-3.36",
        motor_high=motor_high,
        motor_low=motor_low,
        pump=pump,
        circuit=circuit_section(0.5, "open system (atmospheric gearbox): small capacity, report", 1.0e5,
                                "1 bar static counter pressure (assumption)", kw),
        filter_resistance_fraction=Sized(0.30, "assumption: share of R_sys,rat (eq 3.24)"),
        valve_resistance_fraction=Sized(0.10, "assumption: share of R_sys,rat"),
        hex_resistance_fraction=Sized(0.25, "assumption: share of R_sys,rat"),
        filter_pollution=Sized(0.0, "clean filter"),
        oil=fluid_section(OIL, "ISO VG 320 gear oil"),
        thermo_valve=Group(
            "eq 3.26",
            switch_temp_k=Sized(C0 + 45.0, "45 degC, just below the 46 degC rated HEX outlet"),
            hysteresis_k=Sized(2.0, "wax-element thermostat class"),
            travel_time_s=Sized(60.0, "wax element"),
        ),
        heat_exchanger=Group(
            "eqs 3.27-3.36",
            rated_oil_in_temp_k=Sized(SUMP_K, "65 degC = gearbox sump (chain)"),
            rated_oil_out_temp_k=Sized(OIL_IN_K, "46 degC = gearbox oil inlet (chain)"),
            rated_water_in_temp_k=Sized(RADIATOR_OUT_K, "38 degC = radiator outlet (chain)"),
            rated_surrounding_temp_k=Sized(SURROUNDING_K, "35 degC nacelle (chain)"),
            oil_leak_fraction=Sized(HEX_OIL_LEAK, "assumption: 2 % of the oil heat to the nacelle"),
            water_leak_fraction=Sized(HEX_WATER_LEAK, "assumption: 1 % of the water heat"),
            oil_volume_m3=Sized(HEX_OIL_M3_PER_W * q1, f"8.6e-5 m^3/kW x {q1 / 1e3:.4g} kW duty (anchor: NREL 5-MW)"),
            water_volume_m3=Sized(HEX_WATER_M3_PER_W * q1,
                                  f"7.2e-5 m^3/kW x {q1 / 1e3:.4g} kW duty (anchor: NREL 5-MW)"),
        ),
        motor_substeps=Sized(4, "motor speed substeps (numerics)"),
    )


def size_gearbox_thermal(r: RatedData) -> Group | None:
    """``thermal.gearbox`` (eqs 4.38-4.45)."""
    h = gearbox_heat(r)
    if h is None:
        return None
    t_mnm = r.rated_lss_torque_n_m / 1e6

    def mass(name):
        k, c, what = MASS_COEF[name]
        return Group(what, mass_kg=Sized(k * t_mnm ** MASS_EXPONENT,
                                         f"{k:g} kg x (T_lss / MN m)^{MASS_EXPONENT} (Fingersh 2006 gearbox mass "
                                         "law; anchor NREL 5-MW)"),
                     specific_heat_j_kg_k=Sized(c, "steel" if c == 460.0 else "cast iron"))

    return Group(
        "eqs 4.38-4.45",
        rated_mesh_temp_k=Sized(MESH_K, "80 degC gear mesh (design)"),
        rated_oil_temp_k=Sized(SUMP_K, "65 degC sump = HEX oil inlet (chain)"),
        rated_housing_temp_k=Sized(HOUSING_K, "50 degC housing (design)"),
        rated_ssb_temp_k=Sized(SSB_K, "72 degC slow-shaft bearing (design)"),
        rated_fsb_temp_k=Sized(FSB_K, "82 degC fast-shaft bearing (design)"),
        rated_oil_in_temp_k=Sized(OIL_IN_K, "46 degC = HEX oil outlet (chain)"),
        rated_surrounding_temp_k=Sized(SURROUNDING_K, "35 degC nacelle (chain)"),
        ssb_to_oil_fraction=Sized(0.6, "assumption"),
        ssb_to_housing_fraction=Sized(0.3, "assumption"),
        fsb_to_oil_fraction=Sized(0.7, "assumption"),
        fsb_to_housing_fraction=Sized(0.2, "assumption"),
        mesh=mass("mesh"),
        oil=Group("sump oil", mass_kg=Sized(OIL["density_kg_m3"] * h.oil_flow_m3_s * SUMP_FILL_S,
                                            f"rho x {SUMP_FILL_S:.0f} s of rated flow (anchor: NREL 5-MW 350 kg)"),
                  specific_heat_j_kg_k=Sized(OIL["specific_heat_j_kg_k"], "ISO VG 320 gear oil")),
        housing=mass("housing"),
        ssb=mass("ssb"),
        fsb=mass("fsb"),
    )

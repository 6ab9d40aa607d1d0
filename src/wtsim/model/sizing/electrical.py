"""DFIG electrical section: machine, converter, DC link, transformer, cable, control.

Report 4.5; the derivation of the block's SI data from this section is
:func:`wtsim.dynamics.electric.dfig_params.derive_dfig_params`, whose docstring gives
the sources of the per-unit data.  Sized from the rated data:

* Pole pairs: the grid is 50 Hz (the report's European case).  Among the pole-pair
  numbers whose rated-speed slip stays within the converter's 1/3 rating, the one
  that centres the min .. rated generator speed range (smallest largest |slip|):
  3 for the NREL 5-MW's 670 .. 1174 rpm (1000 rpm synchronous, slip +0.33 .. -0.17).
* Stator voltage: 690 V while the rated stator current stays within 5 kA
  (:func:`wtsim.model.sizing.generator.stator_voltage_v`); rotor / stator turns
  ratio 3 (Abad et al. 2011); DC link 1150 V per 690 V of stator voltage.
* Machine impedances in per unit of the machine's own base (Abad et al. 2011, the
  2 MW 690 V example machine): per-unit data of a machine family are nearly
  independent of its size.
* Converter 1/3 of the rating (report 4.5.2), transformer 1.1 x the rating at 33 kV
  (IEC 60076-5 class impedances), 1 km of 33 kV XLPE 240 mm^2 cable; control and
  protection settings in per unit or as time constants, size-independent.

A direct drive has no DFIG: :func:`size_electrical` returns ``None`` (the PMSG is a
later issue).

References: report 4.5; G. Abad et al., "Doubly Fed Induction Machine",
Wiley-IEEE 2011; IEC 60076-5; Petersson 2005 (DC-link control).
"""
from __future__ import annotations

import math

from wtsim.model.sizing.base import Group, Sized, given
from wtsim.model.sizing.generator import stator_voltage_v
from wtsim.model.sizing.rated import RatedData

GRID_HZ = 50.0
CONVERTER_FRACTION = 0.3333


def slips(r: RatedData, pole_pairs: int) -> tuple[float, float]:
    """(slip at the minimum, slip at the rated generator speed)."""
    w_syn = 2.0 * math.pi * GRID_HZ / pole_pairs
    return 1.0 - r.min_gen_speed_rad_s / w_syn, 1.0 - r.rated_gen_speed_rad_s / w_syn


def pole_pairs(r: RatedData) -> int:
    """Pole pairs that centre the speed range, rated slip within the converter rating."""
    ok = [p for p in range(1, 21) if abs(slips(r, p)[1]) <= CONVERTER_FRACTION]
    if not ok:
        raise ValueError(f"no pole-pair number at {GRID_HZ:g} Hz puts the rated generator speed "
                         f"{r.rated_gen_speed_rad_s:.4g} rad/s within a slip of {CONVERTER_FRACTION:.3g}: "
                         "not a DFIG speed range")
    return min(ok, key=lambda p: max(abs(s) for s in slips(r, p)))


def size_electrical(r: RatedData) -> Group | None:
    """``electrical`` section (report 4.5) of a geared DFIG turbine; ``None`` for a direct drive."""
    if r.direct_drive:
        return None
    p = pole_pairs(r)
    s_min, s_rat = slips(r, p)
    n_syn = 60.0 * GRID_HZ / p
    v = stator_voltage_v(r)
    abad = "Abad 2011 2 MW 690 V machine, per unit (size-independent)"
    return Group(
        "report 4.5 (wtsim.dynamics.electric.dfig_params)",
        core_loss_share=Sized(1.0 / 3.0, "IEC 60034-2-1 segregation: iron a third (assumption)"),
        stray_load_share=Sized(1.0 / 3.0, "stray load a third; friction + windage the rest (assumption)"),
        reduced=Sized(False, "full model: stator and network transients"),
        substep_full_hz=Sized(5000.0, "PWM / control rate of a MW converter (2-5 kHz)"),
        substep_reduced_hz=Sized(1000.0, "reduced model"),
        rated_power_w=given(r.rated_power_w, "rated power (VS_RtPwr)"),
        stator_voltage_v=Sized(v, "690 V while I_s,rat <= 5 kA, else 3.3 kV (line-to-line rms)"),
        grid_frequency_hz=Sized(GRID_HZ, "50 Hz (the report's European grid)"),
        pole_pairs=Sized(p, f"{n_syn:.0f} rpm synchronous centres {r.min_gen_speed_rad_s * 30 / math.pi:.0f} .. "
                            f"{r.rated_gen_speed_rad_s * 30 / math.pi:.0f} rpm (slip {s_min:+.3f} .. {s_rat:+.3f})"),
        rotor_turns_ratio=Sized(3.0, "rotor / stator (Abad 2011: u = 1/3 stator / rotor)"),
        stator_resistance_pu=Sized(0.01092, f"{abad}: 2.6 mOhm"),
        rotor_resistance_pu=Sized(0.01218, f"{abad}: 2.9 mOhm referred"),
        stator_leakage_pu=Sized(0.1148, f"{abad}: 87 uH"),
        rotor_leakage_pu=Sized(0.1148, f"{abad}: 87 uH referred"),
        magnetizing_pu=Sized(3.299, f"{abad}: 2.5 mH"),
        converter_rating_fraction=Sized(CONVERTER_FRACTION, "report 4.5.2: about 1/3 of the generator"),
        rsc_current_limit_pu=Sized(1.2, "of rated stator current, referred (rated needs ~1.0)"),
        gsc_current_limit_pu=Sized(1.1, "of converter rated current"),
        max_modulation_index=Sized(1.0, "|v_ac| <= m v_dc / sqrt(2)"),
        filter_inductance_pu=Sized(0.2, "converter base (Abad: 0.18 pu)"),
        filter_resistance_pu=Sized(0.005, "converter base, X/R = 40"),
        dc_link_voltage_v=Sized(1150.0 * v / 690.0, "1150 V per 690 V of stator voltage (Abad 2011)"),
        dc_link_energy_time_constant_s=Sized(0.01, "(C v_dc^2 / 2) / converter rating"),
        transformer_rating_va=Sized(1.1 * r.rated_power_w, "1.1 x rated power"),
        transformer_hv_voltage_v=Sized(33000.0, "33 kV collection grid"),
        transformer_leakage_pu=Sized((0.03, 0.03, 0.03), "stator, converter, HV winding: 6 % short-circuit "
                                                         "impedance per LV winding (IEC 60076-5 class)"),
        transformer_resistance_pu=Sized((0.003, 0.003, 0.003), "X/R = 10 (distribution transformer class)"),
        transformer_capacitance_pu=Sized(0.01, "LV1 terminal (report's numerical capacitor)"),
        cable_length_m=Sized(1000.0, "1 km to the grid connection (assumption)"),
        cable_resistance_ohm_per_m=Sized(1.0e-4, "33 kV XLPE 3-core 240 mm^2 (data-sheet class)"),
        cable_inductance_h_per_m=Sized(3.5e-7, "33 kV XLPE 240 mm^2"),
        cable_capacitance_f_per_m=Sized(2.5e-10, "33 kV XLPE 240 mm^2"),
        rsc_current_time_constant_s=Sized(0.01, "report eq. 4.108"),
        torque_loop_time_constant_s=Sized(0.05, "IMC tuning (assumption)"),
        reactive_loop_time_constant_s=Sized(0.05, "IMC tuning (assumption)"),
        gsc_current_time_constant_s=Sized(0.002, "IMC tuning (assumption)"),
        dc_link_bandwidth_rad_s=Sized(50.0, "10x below the GSC loop (Petersson 2005)"),
        stator_reactive_power_setpoint_var=Sized(0.0, "unity power factor"),
        gsc_reactive_power_setpoint_var=Sized(0.0, "unity power factor"),
        crowbar_resistance_pu=Sized(0.2, "stator-referred (Morren & de Haan 2005)"),
        crowbar_trip_current_pu=Sized(1.8, "rotor current trip"),
        crowbar_release_current_pu=Sized(1.0, "release below"),
        crowbar_min_time_s=Sized(0.1, "minimum on-time"),
        crowbar_trip_dc_voltage_pu=Sized(1.3, "of the DC reference"),
        chopper_on_pu=Sized(1.10, "of the DC reference"),
        chopper_off_pu=Sized(1.05, "of the DC reference"),
        chopper_power_fraction=Sized(1.0, "sized to the converter rating"),
    )

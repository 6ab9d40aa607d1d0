"""The process file's ``electrical:`` section and the derivation of the DFIG block's
SI parameters from rated data (report section 4.5; data of a 5 MW-class DFIG).

One place for the electrical design data: :class:`ElectricalSpec` holds rated values,
per-unit machine and network data and controller time constants (every default is
the NREL 5-MW set in the ``electrical:`` section of ``turbines/nrel5mw/process.yaml``);
:func:`derive_dfig_params` turns them into the SI, stator-referred
:class:`~wtsim.dynamics.electric.dfig.DFIGParams`.

Choices and sources
-------------------
* Speed range and pole pairs.  The NREL 5-MW generator runs from 670 rpm (region-2
  start) to 1173.7 rpm (rated), with short excursions above.  A DFIG's converter
  covers a slip band of about +-30 % around synchronous speed, so the synchronous
  speed belongs near the middle of the range: 3 pole pairs at 50 Hz give 1000 rpm,
  slip +0.33 at 670 rpm (where the power is small) and -0.174 at rated, rated
  operation super-synchronous as in commercial DFIGs.  (2 pole pairs at 50 Hz,
  1500 rpm, would put rated speed at slip +0.22 and 670 rpm at +0.55; 3 pole pairs at
  60 Hz, 1200 rpm, puts 670 rpm at slip +0.44: both outside a 1/3-rated converter.)
  The report's example is European (50 Hz).
* Machine.  Per-unit values of the 2 MW, 690 V, 50 Hz DFIM of Abad et al. (2011,
  "Doubly Fed Induction Machine", Wiley-IEEE, the book's example machine: R_s =
  2.6 mOhm, R_r' = 2.9 mOhm, L_sigma = L_rsigma' = 87 uH, L_m = 2.5 mH, u = 1/3 stator/
  rotor turns, V_dc = 1150 V), kept in per unit and scaled to 5 MW at the same
  voltage (per-unit impedances of a machine family are nearly size-independent):
  R_s = 0.0109, R_r = 0.0122, L_s = L_r = 0.115, L_m = 3.30 pu.  Rotor/stator turns
  ratio 3 (rotor open-circuit voltage 2070 V at standstill; at |s| = 0.33 the rotor
  needs 0.33 * 690 * 3 ~ 690 V, within the RSC's 813 V at V_dc = 1150 V).
* Converter.  Rating 1/3 of the generator (report 4.5.2: "often about 1/3").  RSC
  current limit 1.2 pu of the rated stator current (referred): rated operation needs
  about 1.0 pu (0.9 pu torque current times L_ss/L_m plus 0.3 pu magnetising).  GSC
  limit 1.1 pu of its rating.  Filter 0.2 pu on the converter base (Abad's 400 uH
  for the 0.67 MVA converter of the 2 MW machine is 0.18 pu), X/R = 40.
* DC link.  1150 V (Abad's example; 690 V converters run 1050-1200 V).  Capacitance
  from a stored-energy time constant (1/2 C V^2) / S_conv = 10 ms: C = 25 mF.
* Transformer.  Three-winding 33/0.69/0.69 kV, 5.5 MVA (1.1 x rated), star-
  equivalent 0.03 pu leakage and 0.003 pu resistance per winding (6 % short-circuit
  impedance between each LV winding and HV, X/R = 10, typical for distribution
  transformers of this size, IEC 60076-5), magnetising branch neglected (report).
  LV1 terminal capacitance 0.01 pu susceptance (the report's numerical capacitor).
* Cable.  1 km of 33 kV XLPE 3-core 240 mm^2 (0.1 Ohm/km, 0.35 mH/km, 0.25 uF/km,
  datasheet class values) to a rigid grid; the grid block sets the far-end voltage.
* Control.  Rotor current loop tau_c = 10 ms (report eq. 4.108); torque and reactive
  loops 50 ms; GSC current loop 2 ms; DC-link bandwidth 50 rad/s (below the GSC loop
  by 10x, Petersson 2005).
* Protection.  Crowbar 0.2 pu (stator-referred; Morren & de Haan 2005 use a few tens
  of rotor resistances), trip at 1.8 pu rotor current or 1.3 pu DC voltage, release
  after 0.1 s below 1.0 pu; DC chopper on at 1.10 pu, off at 1.05 pu, sized to the
  converter rating.
* Numerics.  Full model at 5 kHz (the PWM/control rate of a MW converter, 2-5 kHz),
  reduced model at 1 kHz.
"""
from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator


LeakagePu = Annotated[float, Field(gt=0.0, le=0.5)]
ResistancePu = Annotated[float, Field(ge=0.0, le=0.1)]


class ElectricalSpec(BaseModel):
    """``electrical:`` section of the process file (DFIG, converter, transformer, cable)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    core_loss_share: float = Field(1 / 3, ge=0.0, le=1.0, description=(
        "share of the unmodelled rated loss (rated efficiency from the deck minus the "
        "modelled electrical losses) taken as iron loss [-]"))
    stray_load_share: float = Field(1 / 3, ge=0.0, le=1.0, description=(
        "share of the unmodelled rated loss taken as stray load loss; the rest is friction "
        "and windage [-]"))

    # ---------------------------------------------------------------- model / numerics
    reduced: bool = Field(False, description="reduced model: stator and network transients neglected [-]")
    substep_full_hz: float = Field(5000.0, gt=500.0, le=1e5, description="control/integration rate, full model [Hz]")
    substep_reduced_hz: float = Field(1000.0, gt=100.0, le=1e5, description="control/integration rate, reduced model [Hz]")
    # ---------------------------------------------------------------- rated data
    rated_power_w: float = Field(gt=1e4, le=5e7, description="generator rating, per-unit base [W]")
    stator_voltage_v: float = Field(690.0, gt=100.0, le=2e4, description="rated stator line-to-line RMS voltage [V]")
    grid_frequency_hz: float = Field(50.0, ge=40.0, le=70.0, description="nominal grid frequency [Hz]")
    pole_pairs: int = Field(3, ge=1, le=20, description="pole pairs [-]")
    rotor_turns_ratio: float = Field(3.0, gt=0.1, le=20.0, description="rotor/stator effective turns ratio [-]")
    # ---------------------------------------------------------------- machine (pu on the generator base)
    stator_resistance_pu: float = Field(0.01092, gt=0.0, le=0.2, description="R_s [pu]")
    rotor_resistance_pu: float = Field(0.01218, gt=0.0, le=0.2, description="R_r referred to the stator [pu]")
    stator_leakage_pu: float = Field(0.1148, gt=0.0, le=1.0, description="stator leakage inductance L_s [pu]")
    rotor_leakage_pu: float = Field(0.1148, gt=0.0, le=1.0, description="rotor leakage inductance L_r, referred [pu]")
    magnetizing_pu: float = Field(3.299, gt=0.5, le=20.0, description="magnetising inductance L_m [pu]")
    # ---------------------------------------------------------------- converter and DC link
    converter_rating_fraction: float = Field(0.3333, gt=0.05, le=1.0, description="converter rating / generator rating [-]")
    rsc_current_limit_pu: float = Field(1.2, gt=0.2, le=3.0, description="RSC current limit, pu of rated stator current (referred) [pu]")
    gsc_current_limit_pu: float = Field(1.1, gt=0.2, le=3.0, description="GSC current limit, pu of converter rated current [pu]")
    max_modulation_index: float = Field(1.0, gt=0.1, le=1.15, description="|v_ac,line rms| <= m v_dc / sqrt(2) [-]")
    filter_inductance_pu: float = Field(0.2, gt=0.01, le=1.0, description="GSC filter inductance, converter base [pu]")
    filter_resistance_pu: float = Field(0.005, gt=0.0, le=0.2, description="GSC filter resistance, converter base [pu]")
    dc_link_voltage_v: float = Field(1150.0, gt=100.0, le=2e4, description="DC-link voltage reference [V]")
    dc_link_energy_time_constant_s: float = Field(0.01, gt=1e-4, le=1.0,
                                                  description="(C v_dc^2 / 2) / converter rating [s]")
    # ---------------------------------------------------------------- transformer (pu on its own base)
    transformer_rating_va: float = Field(gt=1e4, le=1e8, description="transformer rating [VA]")
    transformer_hv_voltage_v: float = Field(33000.0, gt=100.0, le=4e5, description="HV winding line-to-line RMS voltage [V]")
    transformer_leakage_pu: tuple[LeakagePu, LeakagePu, LeakagePu] = Field(
        (0.03, 0.03, 0.03), description="star-equivalent leakage (stator, converter, HV winding) [pu]")
    transformer_resistance_pu: tuple[ResistancePu, ResistancePu, ResistancePu] = Field(
        (0.003, 0.003, 0.003), description="winding resistance (stator, converter, HV winding) [pu]")
    transformer_capacitance_pu: float = Field(0.01, gt=1e-4, le=0.5, description="LV1 terminal susceptance [pu]")
    # ---------------------------------------------------------------- cable (HV side)
    cable_length_m: float = Field(1000.0, gt=1.0, le=1e5, description="cable length to the grid connection [m]")
    cable_resistance_ohm_per_m: float = Field(1.0e-4, gt=0.0, le=1e-2, description="series resistance [ohm/m]")
    cable_inductance_h_per_m: float = Field(3.5e-7, gt=0.0, le=1e-5, description="series inductance [H/m]")
    cable_capacitance_f_per_m: float = Field(2.5e-10, gt=0.0, le=1e-8, description="shunt capacitance [F/m]")
    # ---------------------------------------------------------------- control
    rsc_current_time_constant_s: float = Field(0.01, gt=0.0, le=1.0, description="tau_c, rotor current loops (eq. 4.108) [s]")
    torque_loop_time_constant_s: float = Field(0.05, gt=0.0, le=10.0, description="closed-loop time constant, torque [s]")
    reactive_loop_time_constant_s: float = Field(0.05, gt=0.0, le=10.0, description="closed-loop time constant, stator Q [s]")
    gsc_current_time_constant_s: float = Field(0.002, gt=0.0, le=1.0, description="tau_c, GSC current loops [s]")
    dc_link_bandwidth_rad_s: float = Field(50.0, gt=0.0, le=1e4, description="alpha_d, DC-link loop [rad/s]")
    stator_reactive_power_setpoint_var: float = Field(0.0, ge=-5e7, le=5e7, description="stator Q set-point [var]")
    gsc_reactive_power_setpoint_var: float = Field(0.0, ge=-5e7, le=5e7, description="GSC Q set-point [var]")
    # ---------------------------------------------------------------- protection
    crowbar_resistance_pu: float = Field(0.2, gt=0.0, le=5.0, description="crowbar resistance, referred, generator base [pu]")
    crowbar_trip_current_pu: float = Field(1.8, gt=0.5, le=10.0, description="crowbar trip rotor current [pu]")
    crowbar_release_current_pu: float = Field(1.0, gt=0.05, le=5.0, description="crowbar release rotor current [pu]")
    crowbar_min_time_s: float = Field(0.1, ge=0.0, le=5.0, description="minimum crowbar on-time [s]")
    crowbar_trip_dc_voltage_pu: float = Field(1.3, gt=1.0, le=3.0, description="crowbar trip DC voltage, pu of reference [pu]")
    chopper_on_pu: float = Field(1.10, gt=1.0, le=2.0, description="DC chopper on, pu of the DC reference [pu]")
    chopper_off_pu: float = Field(1.05, gt=1.0, le=2.0, description="DC chopper off, pu of the DC reference [pu]")
    chopper_power_fraction: float = Field(1.0, gt=0.05, le=5.0,
                                          description="chopper power at switch-on / converter rating [-]")

    @model_validator(mode="after")
    def _order(self):
        if not self.chopper_off_pu < self.chopper_on_pu < self.crowbar_trip_dc_voltage_pu:
            raise ValueError("need chopper_off_pu < chopper_on_pu < crowbar_trip_dc_voltage_pu")
        if not self.crowbar_release_current_pu < self.rsc_current_limit_pu < self.crowbar_trip_current_pu:
            raise ValueError("need crowbar_release_current_pu < rsc_current_limit_pu < crowbar_trip_current_pu")
        return self

    # ---------------------------------------------------------------- bases
    @property
    def omega_base_rad_s(self) -> float:
        return 2.0 * np.pi * self.grid_frequency_hz

    @property
    def impedance_base_ohm(self) -> float:
        return self.stator_voltage_v ** 2 / self.rated_power_w

    @property
    def current_base_a(self) -> float:
        """Rated stator current as a power-invariant dq magnitude (sqrt(3) I_rms)."""
        return self.rated_power_w / self.stator_voltage_v

    @property
    def synchronous_speed_rad_s(self) -> float:
        return self.omega_base_rad_s / self.pole_pairs


def derive_dfig_params(spec: ElectricalSpec, *, max_torque_n_m: float, initial_torque_n_m: float = 0.0,
                       initial_gen_speed_rad_s: float | None = None,
                       initial_connected: bool = True, rated_efficiency: float | None = None,
                       rated_gen_speed_rad_s: float | None = None) -> DFIGParams:
    """SI, stator-referred DFIG block parameters from the design data (the one place).

    Bases: S_b = rated_power_w, V_b = stator_voltage_v, Z_b = V_b^2/S_b, L_b = Z_b/omega_b,
    I_b = S_b/V_b (dq magnitude).  Converter quantities on S_c = fraction * S_b, the
    transformer on its own rating (LV-referred), the cable referred to the LV side by
    a = V_HV/V_LV (R/a^2, L/a^2, C a^2).  DC capacitance C = 2 H S_c / V_dc^2, chopper
    resistance V_on^2 / (fraction * S_c)."""
    # the block's modules (compiled kernels) only for a plant with the DFIG: every run
    # reads this section of the process file
    from wtsim.dynamics.electric.dfig import DFIGParams
    wb = spec.omega_base_rad_s
    zb = spec.impedance_base_ohm
    lb = zb / wb
    ib = spec.current_base_a
    sc = spec.converter_rating_fraction * spec.rated_power_w
    zc = spec.stator_voltage_v ** 2 / sc
    zt = spec.stator_voltage_v ** 2 / spec.transformer_rating_va
    a2 = (spec.transformer_hv_voltage_v / spec.stator_voltage_v) ** 2
    L = spec.cable_length_m
    vdc = spec.dc_link_voltage_v
    ton = spec.chopper_on_pu * vdc
    return DFIGParams(
        reduced=spec.reduced,
        substep_hz=spec.substep_reduced_hz if spec.reduced else spec.substep_full_hz,
        pole_pairs=spec.pole_pairs,
        nominal_frequency_hz=spec.grid_frequency_hz,
        stator_voltage_v=spec.stator_voltage_v,
        stator_resistance_ohm=spec.stator_resistance_pu * zb,
        rotor_resistance_ohm=spec.rotor_resistance_pu * zb,
        stator_leakage_inductance_h=spec.stator_leakage_pu * lb,
        rotor_leakage_inductance_h=spec.rotor_leakage_pu * lb,
        magnetizing_inductance_h=spec.magnetizing_pu * lb,
        rotor_turns_ratio=spec.rotor_turns_ratio,
        filter_resistance_ohm=max(spec.filter_resistance_pu * zc, 1e-9),
        filter_inductance_h=spec.filter_inductance_pu * zc / wb,
        transformer_resistance_ohm=tuple(max(r * zt, 1e-9) for r in spec.transformer_resistance_pu),
        transformer_leakage_inductance_h=tuple(x * zt / wb for x in spec.transformer_leakage_pu),
        transformer_capacitance_f=spec.transformer_capacitance_pu / (wb * zt),
        cable_resistance_ohm=spec.cable_resistance_ohm_per_m * L / a2,
        cable_inductance_h=spec.cable_inductance_h_per_m * L / a2,
        cable_capacitance_f=spec.cable_capacitance_f_per_m * L * a2,
        dc_link_capacitance_f=2.0 * spec.dc_link_energy_time_constant_s * sc / vdc ** 2,
        dc_link_voltage_v=vdc,
        rsc_current_limit_a=spec.rsc_current_limit_pu * ib,
        gsc_current_limit_a=spec.gsc_current_limit_pu * sc / spec.stator_voltage_v,
        max_modulation_index=spec.max_modulation_index,
        rsc_current_time_constant_s=spec.rsc_current_time_constant_s,
        torque_loop_time_constant_s=spec.torque_loop_time_constant_s,
        reactive_loop_time_constant_s=spec.reactive_loop_time_constant_s,
        gsc_current_time_constant_s=spec.gsc_current_time_constant_s,
        dc_link_bandwidth_rad_s=spec.dc_link_bandwidth_rad_s,
        stator_reactive_power_setpoint_var=spec.stator_reactive_power_setpoint_var,
        gsc_reactive_power_setpoint_var=spec.gsc_reactive_power_setpoint_var,
        crowbar_resistance_ohm=spec.crowbar_resistance_pu * zb,
        crowbar_trip_current_a=spec.crowbar_trip_current_pu * ib,
        crowbar_release_current_a=spec.crowbar_release_current_pu * ib,
        crowbar_min_time_s=spec.crowbar_min_time_s,
        crowbar_trip_dc_voltage_v=spec.crowbar_trip_dc_voltage_pu * vdc,
        chopper_on_voltage_v=ton,
        chopper_off_voltage_v=spec.chopper_off_pu * vdc,
        chopper_resistance_ohm=ton ** 2 / (spec.chopper_power_fraction * sc),
        max_torque_n_m=max_torque_n_m,
        initial_torque_n_m=initial_torque_n_m,
        initial_gen_speed_rad_s=(spec.synchronous_speed_rad_s if initial_gen_speed_rad_s is None
                                 else initial_gen_speed_rad_s),
        initial_connected=initial_connected,
    ) if rated_efficiency is None else _with_rated_efficiency(
        derive_dfig_params(spec, max_torque_n_m=max_torque_n_m, initial_torque_n_m=initial_torque_n_m,
                           initial_gen_speed_rad_s=initial_gen_speed_rad_s,
                           initial_connected=initial_connected),
        spec, rated_efficiency, rated_gen_speed_rad_s)


def _with_rated_efficiency(pr, spec: ElectricalSpec, eta: float, w_rated: float | None):
    """Add the non-electrical generator losses so that the generator's efficiency at
    the rated point equals the deck's rated efficiency (ServoDyn GenEff).

    The electrical model computes copper, converter-filter, transformer and cable
    losses.  The rest of the rated loss, ``P_grid,model - eta P_mech``, is split as
    the loss segregation of IEC 60034-2-1 does into iron loss (scaling with V^2),
    friction and windage (scaling with speed^2) and stray load loss (scaling with
    torque^2), by ``core_loss_share`` and ``stray_load_share`` (stated assumption:
    the three of the same order, a third each, for a MW-class machine)."""
    from wtsim.dynamics.electric.dfig import dfig_output, pack_dfig_params
    from wtsim.dynamics.electric.dfig_control import steady_state
    w = float(w_rated if w_rated is not None else spec.synchronous_speed_rad_s)
    p_mech = spec.rated_power_w / eta
    p = pack_dfig_params(pr)
    x = steady_state(p, p_mech / w, w, 1.0)
    y = np.zeros(41)
    dfig_output(0.0, x, np.zeros(6), y, p)
    other = max(0.0, float(y[1]) - eta * p_mech)
    fw = max(0.0, 1.0 - spec.core_loss_share - spec.stray_load_share)
    return pr.model_copy(update={"core_loss_w": spec.core_loss_share * other,
                                 "friction_windage_loss_w": fw * other,
                                 "stray_load_loss_w": spec.stray_load_share * other,
                                 "rated_gen_speed_rad_s": w, "rated_torque_n_m": p_mech / w})

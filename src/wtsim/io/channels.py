"""Output channels: wtsim signals mapped to OpenFAST channel names and units.

Inside the simulator every quantity is SI with a snake_case name; at the output
boundary the recorder maps them to the names and units OpenFAST users know
(ElastoDyn, AeroDyn, ServoDyn, InflowWind output lists), so their tools read
wtsim's files unchanged.  One table: (OpenFAST name, unit, signal, element, scale),
value = scale * signal[element] + offset.  Channels whose signal a plant does not have
are left out of that run's file.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

RAD_S_TO_RPM = 30.0 / np.pi
RAD_TO_DEG = 180.0 / np.pi


@dataclass(frozen=True)
class Channel:
    name: str
    unit: str
    signal: str
    element: int = 0
    scale: float = 1.0
    description: str = ""
    offset: float = 0.0          # value = scale * signal + offset (e.g. K -> degC)


CHANNELS: tuple[Channel, ...] = (
    Channel("Wind1VelX", "m/s", "hub_wind_speed_m_s", 0, 1.0, "hub-height wind speed (InflowWind)"),
    Channel("RotSpeed", "rpm", "rotor_speed_rad_s", 0, RAD_S_TO_RPM, "rotor speed"),
    Channel("GenSpeed", "rpm", "gen_speed_rad_s", 0, RAD_S_TO_RPM, "generator speed"),
    Channel("GenPwr", "kW", "elec_power_w", 0, 1e-3, "electrical generator power"),
    Channel("GenTq", "kN-m", "gen_torque_n_m", 0, 1e-3, "generator torque (HSS)"),
    Channel("BldPitch1", "deg", "blade_pitch_rad", 0, RAD_TO_DEG, "blade 1 pitch angle"),
    Channel("BldPitch2", "deg", "blade_pitch_rad", 1, RAD_TO_DEG, "blade 2 pitch angle"),
    Channel("BldPitch3", "deg", "blade_pitch_rad", 2, RAD_TO_DEG, "blade 3 pitch angle"),
    Channel("RotThrust", "kN", "lss_axial_force_n", 0, 1e-3, "LSS axial force (thrust + rotor weight)"),
    Channel("RotTorq", "kN-m", "lss_torque_n_m", 0, 1e-3, "rotor torque (LSS)"),
    Channel("LSShftTq", "kN-m", "lss_torque_n_m", 0, 1e-3, "low-speed shaft torque"),
    Channel("RotPwr", "kW", "shaft_power_w", 0, 1e-3, "rotor (LSS) power"),
    Channel("Azimuth", "deg", "rotor_azimuth_rad", 0, RAD_TO_DEG, "azimuth of blade 1"),
    Channel("RtAeroFxh", "kN", "aero_thrust_n", 0, 1e-3, "aerodynamic rotor thrust"),
    Channel("RtAeroMxh", "kN-m", "aero_torque_n_m", 0, 1e-3, "aerodynamic rotor torque"),
    Channel("RtAeroPwr", "kW", "aero_power_w", 0, 1e-3, "aerodynamic rotor power"),
    Channel("RtTSR", "-", "tip_speed_ratio", 0, 1.0, "tip-speed ratio"),
    Channel("RtAeroCp", "-", "power_coefficient", 0, 1.0, "rotor power coefficient"),
    Channel("RtAeroCt", "-", "thrust_coefficient", 0, 1.0, "rotor thrust coefficient"),
    Channel("BlPitchCom1", "deg", "pitch_demand_rad", 0, RAD_TO_DEG, "blade 1 pitch command"),
    Channel("GenTqCom", "kN-m", "gen_torque_demand_n_m", 0, 1e-3, "generator torque command"),
    # flexible structure (--structure linear): ElastoDyn names, units and signs
    Channel("TTDspFA", "m", "tower_top_disp_fa_m", 0, 1.0, "tower-top fore-aft displacement"),
    Channel("TTDspSS", "m", "tower_top_disp_ss_m", 0, 1.0, "tower-top side-side displacement"),
    Channel("YawBrTAxp", "m/s^2", "tower_top_acc_fa_m_s2", 0, 1.0, "tower-top fore-aft acceleration"),
    Channel("YawBrTAyp", "m/s^2", "tower_top_acc_ss_m_s2", 0, 1.0, "tower-top side-side acceleration"),
    *(Channel(f"OoPDefl{b + 1}", "m", "blade_tip_oop_m", b, 1.0, f"blade {b + 1} out-of-plane tip deflection")
      for b in range(3)),
    *(Channel(f"IPDefl{b + 1}", "m", "blade_tip_ip_m", b, 1.0, f"blade {b + 1} in-plane tip deflection")
      for b in range(3)),
    *(Channel(f"RootMyc{b + 1}", "kN-m", "blade_root_myc_n_m", b, 1e-3, f"blade {b + 1} out-of-plane root moment")
      for b in range(3)),
    *(Channel(f"RootMxc{b + 1}", "kN-m", "blade_root_mxc_n_m", b, 1e-3, f"blade {b + 1} in-plane root moment")
      for b in range(3)),
    Channel("TwrBsMyt", "kN-m", "tower_base_my_n_m", 0, 1e-3, "tower-base fore-aft (pitching) moment"),
    Channel("TwrBsMxt", "kN-m", "tower_base_mx_n_m", 0, 1e-3, "tower-base side-side (roll) moment"),
    Channel("YawBrRDzt", "deg", "yaw_defl_rad", 0, RAD_TO_DEG, "elastic yaw deflection of the yaw bearing"),
    Channel("SDSWrkPt", "-", "sds_working_point", 0, 1.0, "fractional working-point index of the structural model"),
    Channel("TwrDragFx", "kN", "tower_drag_fa_n", 0, 1e-3, "aerodynamic fore-aft drag on the tower"),
    # offshore (waves, Morison loads, monopile): HydroDyn names and units where they exist
    Channel("Wave1Elev", "m", "wave_elevation_m", 0, 1.0, "wave elevation at the pile"),
    Channel("HydroFxi", "N", "hydro_shear_fa_n", 0, 1.0, "total hydrodynamic fore-aft force"),
    Channel("HydroFyi", "N", "hydro_shear_ss_n", 0, 1.0, "total hydrodynamic side-side force"),
    Channel("HydroMyi", "N-m", "hydro_mudline_my_n_m", 0, 1.0, "hydrodynamic fore-aft moment about the mudline"),
    Channel("MudMyt", "kN-m", "mudline_my_n_m", 0, 1e-3, "pile fore-aft bending moment at the mudline"),
    Channel("MudMxt", "kN-m", "mudline_mx_n_m", 0, 1e-3, "pile side-side bending moment at the mudline"),
    # electric conversion (DFIG model), OpenFAST-like names where they exist
    Channel("GenQ", "kvar", "gen_reactive_power_var", 0, 1e-3, "reactive power to the grid"),
    Channel("Udc", "V", "dc_link_voltage_v", 0, 1.0, "DC-link voltage"),
    Channel("StatPwr", "kW", "stator_power_w", 0, 1e-3, "stator active power"),
    Channel("RotElPwr", "kW", "rotor_power_w", 0, 1e-3, "rotor (RSC) power"),
    Channel("GscPwr", "kW", "gsc_power_w", 0, 1e-3, "grid-side converter power"),
    Channel("IsD", "A", "stator_current_d_a", 0, 1.0, "stator current d (stator-flux frame)"),
    Channel("IsQ", "A", "stator_current_q_a", 0, 1.0, "stator current q"),
    Channel("IrD", "A", "rotor_current_d_a", 0, 1.0, "rotor current d (rotor side)"),
    Channel("IrQ", "A", "rotor_current_q_a", 0, 1.0, "rotor current q"),
    Channel("VsD", "V", "stator_voltage_d_v", 0, 1.0, "stator voltage d (stator-flux frame)"),
    Channel("VsQ", "V", "stator_voltage_q_v", 0, 1.0, "stator voltage q"),
    Channel("VrD", "V", "rotor_voltage_d_v", 0, 1.0, "rotor voltage d (rotor side)"),
    Channel("VrQ", "V", "rotor_voltage_q_v", 0, 1.0, "rotor voltage q"),
    Channel("ElLoss", "kW", "electrical_loss_w", 0, 1e-3, "electrical losses"),
    Channel("ConvLim", "-", "converter_limit_flag", 0, 1.0, "converter limit flags (bitmask)"),
    Channel("GridV", "pu", "grid_voltage_pu", 0, 1.0, "grid voltage"),
    Channel("GridF", "Hz", "grid_frequency_hz", 0, 1.0, "grid frequency"),
    Channel("HSSBrTq", "kN-m", "hss_brake_torque_n_m", 0, 1e-3, "HSS brake torque"),
    # peripheral devices and thermal networks (--devices)
    Channel("GbxMeshT", "degC", "gbx_mesh_temp_k", 0, 1.0, "gearbox mesh temperature", -273.15),
    Channel("GbxOilT", "degC", "gbx_oil_sump_temp_k", 0, 1.0, "gearbox oil sump temperature", -273.15),
    Channel("GbxSsbT", "degC", "gbx_ssb_temp_k", 0, 1.0, "gearbox slow-shaft bearing temperature", -273.15),
    Channel("GbxFsbT", "degC", "gbx_fsb_temp_k", 0, 1.0, "gearbox fast-shaft bearing temperature", -273.15),
    Channel("GbxOilP", "bar", "gbx_oil_pressure_pa", 0, 1e-5, "gearbox oil pump pressure"),
    Channel("GbxOilQ", "l/min", "gbx_oil_flow_m3_s", 0, 6e4, "gearbox oil flow"),
    Channel("GbxLoss", "kW", "gbx_loss_w", 0, 1e-3, "gearbox losses"),
    Channel("GenStatT1", "degC", "gen_stator_winding_temp_k", 0, 1.0, "generator stator winding temperature, phase 1", -273.15),
    Channel("GenRotT1", "degC", "gen_rotor_winding_temp_k", 0, 1.0, "generator rotor winding temperature, phase 1", -273.15),
    Channel("GenBrgFT", "degC", "gen_front_bearing_temp_k", 0, 1.0, "generator front bearing temperature", -273.15),
    Channel("GenBrgRT", "degC", "gen_rear_bearing_temp_k", 0, 1.0, "generator rear bearing temperature", -273.15),
    Channel("GenWatT", "degC", "gen_water_out_temp_k", 0, 1.0, "generator cooling water outlet temperature", -273.15),
    Channel("GenWatQ", "l/min", "gen_water_flow_m3_s", 0, 6e4, "generator cooling water flow"),
    Channel("NacT", "degC", "nacelle_temp_k", 0, 1.0, "nacelle interior temperature", -273.15),
    Channel("BrkDiscT", "degC", "brake_disc_outer_temp_k", 0, 1.0, "brake disc outer temperature", -273.15),
    Channel("HSSBrP", "bar", "hss_brake_pressure_pa", 0, 1e-5, "HSS brake hydraulic pressure"),
    Channel("YawBrP", "bar", "yaw_brake_pressure_pa", 0, 1e-5, "yaw brake hydraulic pressure"),
    Channel("NacYaw", "deg", "nacelle_yaw_rad", 0, RAD_TO_DEG, "nacelle yaw angle"),
    Channel("YawMis", "deg", "yaw_misalignment_rad", 0, RAD_TO_DEG, "measured yaw misalignment"),
    Channel("PitMotI1", "A", "pitch_motor_current_a", 0, 1.0, "pitch motor current, blade 1"),
    Channel("PitMotI2", "A", "pitch_motor_current_a", 1, 1.0, "pitch motor current, blade 2"),
    Channel("PitMotI3", "A", "pitch_motor_current_a", 2, 1.0, "pitch motor current, blade 3"),
    Channel("GbxPmpI", "A", "gbx_oil_pump_current_a", 0, 1.0, "gearbox oil pump motor current"),
    Channel("GenWatP", "bar", "gen_water_pressure_pa", 0, 1e-5, "generator cooling water pump pressure"),
    Channel("GenPmpI", "A", "gen_water_pump_current_a", 0, 1.0, "generator water pump motor current"),
    Channel("YawPmpI", "A", "yaw_pump_current_a", 0, 1.0, "yaw brake pump motor current"),
    Channel("YawBrTq", "kN-m", "yaw_brake_torque_n_m", 0, 1e-3, "yaw brake (Coulomb) torque at the present pressure"),
    Channel("YawMotI1", "A", "yaw_motor_current_a", 0, 1.0, "yaw motor 1 current"),
    Channel("YawMotI2", "A", "yaw_motor_current_a", 1, 1.0, "yaw motor 2 current"),
    Channel("YawMotI3", "A", "yaw_motor_current_a", 2, 1.0, "yaw motor 3 current"),
    Channel("HSSPmpI", "A", "brake_pump_current_a", 0, 1.0, "HSS brake pump motor current"),
    Channel("HSSBrOn", "-", "hss_brake_applied", 0, 1.0, "HSS brake linings on the disc (0/1)"),
    Channel("SupState", "-", "supervisor_state", 0, 1.0,
            "supervisor state: 0 parked, 1 start-up, 2 production, 3 normal stop, 4 emergency"),
    Channel("SupTrip", "-", "trip_code", 0, 1.0, "latched trip: 0 none, 1 overspeed, 2 high wind, "
            "3 gearbox oil hot, 4 winding hot, 5 low oil pressure, 6 grid fault, 7 low wind, "
            "8 converter fault"),
)


def select(channels, signal_names) -> list[Channel]:
    have = set(signal_names)
    return [c for c in channels if c.signal in have]

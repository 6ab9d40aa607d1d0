# NREL 5-MW reference turbine, onshore (Jonkman et al. 2009, NREL/TP-500-38060).
# The OpenFAST deck is the one shipped with rosco==2.10.6; this file adds what the
# deck does not describe.  Units are SI unless the key says otherwise.
name: NREL 5-MW onshore
deck: rosco:Examples/Test_Cases/NREL-5MW/NREL-5MW.fst
rotor_performance: rosco:Examples/Test_Cases/NREL-5MW/Cp_Ct_Cq.NREL5MW.txt

simulation:
  step_s: 0.01                     # 100 Hz mechanics / aerodynamics

aero:                              # report 4.2
  model: bem                       # bem (report 4.2) | rotor_effective (Cp table, reduced)
  n_elements: 14                   # structural blade elements (flange + 13 lumped)
  layout: structural               # one aero element per structural element | aerodyn_nodes (the deck's
                                   # AeroDyn nodes, like for like with OpenFAST: 1 % less C_P, 5 us more a step)
  dynamic_inflow: true
  oblique_model: schepers

operation:                         # Jonkman 2009 table 1-1 and ch. 7
  rated_power_w: 5.0e6
  rated_gen_speed_rad_s: 122.9096  # 1173.7 rpm
  min_gen_speed_rad_s: 70.16224    # 670 rpm (baseline cut-in speed)
  cut_in_wind_m_s: 3.0
  cut_out_wind_m_s: 25.0

generator:
  model: torque_lag                # torque_lag (reduced) | dfig (electrical section below)
  torque_time_constant_s: 0.02     # converter torque loop, reduced model
  max_torque_n_m: 47402.91         # rated torque + 10 % (Jonkman 2009 ch. 7)

pitch_actuator:                    # report section 3.6, eq. 3.75 (report example values)
  natural_frequency_rad_s: 300.0
  damping_ratio: 0.5
  delay_s: 0.0
  max_rate_deg_s: 8.0              # Jonkman 2009 ch. 7: 8 deg/s
  min_angle_deg: -5.0
  max_angle_deg: 90.0

baseline_controller:               # NREL baseline constants (DISCON.F90; Jonkman 2009 ch. 7)
  corner_freq_rad_s: 1.570796      # 0.25 Hz speed filter
  pc_kp_s: 0.01882681
  pc_ki: 0.008068634
  pc_kk_rad: 0.1099965             # 6.302336 deg
  pc_ref_speed_rad_s: 122.9096     # 1173.7 rpm
  pc_min_pitch_rad: 0.0
  pc_max_pitch_rad: 1.570796
  pc_max_rate_rad_s: 0.1396263     # 8 deg/s
  vs_rated_gen_speed_rad_s: 121.6805   # 1161.963 rpm
  vs_rated_power_w: 5296610.0      # mechanical
  vs_max_torque_n_m: 47402.91
  vs_rgn2_k: 2.332287
  vs_cut_in_speed_rad_s: 70.16224  # 670 rpm
  vs_rgn2_speed_rad_s: 91.21091    # 871 rpm
  vs_slip_pc: 10.0
  vs_max_rate_n_m_s: 15000.0
  vs_rgn3_min_pitch_rad: 0.01745

supervisor:                        # status control (control/supervisor.py)
  overspeed_ratio: 1.2             # trip at 120 % rated generator speed
  brake_speed_ratio: 0.1           # HSS brake applied below 10 % rated speed
  normal_stop_rate_deg_s: 4.0
  emergency_rate_deg_s: 8.0        # = actuator limit
  max_gbx_oil_temp_c: 80.0         # device protection (with --devices): normal stop above
  max_gen_winding_temp_c: 155.0    # insulation class F
  min_gbx_oil_pressure_bar: 0.5    # with the oil pump at high speed, for 10 s

rosco:
  library: rosco:rosco/lib/libdiscon.so
  param_file: rosco:Examples/Test_Cases/NREL-5MW/DISCON.IN

# Electric conversion system (report 4.5), used with generator.model: dfig.
# Sources and derivation: wtsim.dynamics.electric.dfig_params.
electrical:
  # losses the electrical model does not compute, sized from the rated efficiency
  # (ServoDyn GenEff 94.4 %) and split as IEC 60034-2-1: iron / stray load / friction+windage
  core_loss_share: 0.3333333333333333
  stray_load_share: 0.3333333333333333
  reduced: false                    # true: stator/network transients neglected (batch runs)
  substep_full_hz: 5000.0           # control + integration rate, full model
  substep_reduced_hz: 1000.0        # reduced model
  # rated data: 3 pole pairs at 50 Hz -> 1000 rpm synchronous, centring the
  # 670..1173.7 rpm speed range (slip +0.33 .. -0.174)
  rated_power_w: 5.0e6
  stator_voltage_v: 690.0           # line-to-line RMS
  grid_frequency_hz: 50.0
  pole_pairs: 3
  rotor_turns_ratio: 3.0            # rotor/stator (Abad 2011 example: u = 1/3 stator/rotor)
  # machine: Abad et al. 2011, 2 MW 690 V example machine in per unit
  stator_resistance_pu: 0.01092     # 2.6 mOhm at 2 MW
  rotor_resistance_pu: 0.01218      # 2.9 mOhm referred
  stator_leakage_pu: 0.1148         # 87 uH
  rotor_leakage_pu: 0.1148          # 87 uH referred
  magnetizing_pu: 3.299             # 2.5 mH
  # converter and DC link
  converter_rating_fraction: 0.3333 # report 4.5.2: about 1/3 of the generator
  rsc_current_limit_pu: 1.2         # of rated stator current, referred
  gsc_current_limit_pu: 1.1         # of converter rated current
  max_modulation_index: 1.0         # |v_ac| <= m v_dc / sqrt(2)
  filter_inductance_pu: 0.2         # converter base
  filter_resistance_pu: 0.005       # converter base
  dc_link_voltage_v: 1150.0
  dc_link_energy_time_constant_s: 0.01   # -> C = 25 mF
  # three-winding transformer 33/0.69/0.69 kV (star equivalent, own base)
  transformer_rating_va: 5.5e6
  transformer_hv_voltage_v: 33000.0
  transformer_leakage_pu: [0.03, 0.03, 0.03]      # stator, converter, HV winding
  transformer_resistance_pu: [0.003, 0.003, 0.003]
  transformer_capacitance_pu: 0.01  # LV1 terminal (report's numerical capacitor)
  # 33 kV cable to the grid connection
  cable_length_m: 1000.0
  cable_resistance_ohm_per_m: 1.0e-4
  cable_inductance_h_per_m: 3.5e-7
  cable_capacitance_f_per_m: 2.5e-10
  # control (IMC tuning, report eqs 4.105, 4.117, 4.129)
  rsc_current_time_constant_s: 0.01 # report eq. 4.108
  torque_loop_time_constant_s: 0.05
  reactive_loop_time_constant_s: 0.05
  gsc_current_time_constant_s: 0.002
  dc_link_bandwidth_rad_s: 50.0
  stator_reactive_power_setpoint_var: 0.0
  gsc_reactive_power_setpoint_var: 0.0
  # protection
  crowbar_resistance_pu: 0.2
  crowbar_trip_current_pu: 1.8
  crowbar_release_current_pu: 1.0
  crowbar_min_time_s: 0.1
  crowbar_trip_dc_voltage_pu: 1.3
  chopper_on_pu: 1.10
  chopper_off_pu: 1.05
  chopper_power_fraction: 1.0

# Peripheral devices, thermal networks and sensor models (report ch. 3, 4.4);
# used with --devices.  Schemas and derivations: wtsim.devices.params.
devices:
  supply: {voltage_v: 400.0, frequency_hz: 50.0}     # auxiliary 400 V / 50 Hz

  gearbox:                                  # eqs 3.13-3.19
    rated_torque_n_m: 4180074.35            # 43 093.55 N m x 97 (LSS)
    rated_speed_rad_s: 1.2671093            # 122.9096 / 97
    rated_efficiency: 0.97                  # assumption (see header); report example 0.96
    gear_ratio: 97.0                        # ElastoDyn GBRatio
    design_speed_ratio: 1.5                 # report example (Fig. 3.10)
    design_torque_ratio: 1.25               # report example
    torque_loss_fraction: 0.012             # C_T = 40 % of the rated torque loss (assumption)
    ssb_loss_fraction: 0.10                 # assumption: planet-carrier bearings
    fsb_loss_fraction: 0.15                 # assumption: HSS bearings
    # loss table: default spur-gear breakdown (gearbox.default_loss_table)

  gearbox_oil:                              # eqs 3.20-3.36
    motor_high:                             # 4-pole winding, IE3 5.5 kW catalogue class
      rated_power_w: 5500.0
      rated_voltage_v: 400.0
      rated_frequency_hz: 50.0
      rated_speed_rad_s: 152.3672           # 1455 rpm
      rated_current_a: 11.0
      rated_cos_phi: 0.83
      pole_pairs: 2
      breakdown_torque_ratio: 3.0
      starting_torque_ratio: 2.3
      starting_current_ratio: 7.0
      rotor_inertia_kg_m2: 0.021
    motor_low:                              # 8-pole winding of the same Dahlander motor
      rated_power_w: 3000.0
      rated_voltage_v: 400.0
      rated_frequency_hz: 50.0
      rated_speed_rad_s: 75.3982            # 720 rpm
      rated_current_a: 8.6
      rated_cos_phi: 0.62
      pole_pairs: 4
      breakdown_torque_ratio: 2.5
      starting_torque_ratio: 2.0
      starting_current_ratio: 4.5
      rotor_inertia_kg_m2: 0.021
    pump:                                   # 250 l/min at 6 bar (assumption: ~1.6 l/min per kW loss)
      rated_pressure_pa: 6.0e5
      rated_flow_m3_s: 4.1666667e-3
      max_flow_m3_s: 6.6666667e-3           # 400 l/min virtual zero-pressure flow
      drive_efficiency: 0.6
    circuit:
      tau_s: 0.5                            # open system: small capacity
      pre_pressure_pa: 1.0e5                # 1 bar static counter pressure
      pipe_inertia_kg_m2: 0.01              # impeller + coupling
    filter_resistance_fraction: 0.30        # assumptions: share of R_sys,rat
    valve_resistance_fraction: 0.10
    hex_resistance_fraction: 0.25
    filter_pollution: 0.0
    oil: {density_kg_m3: 880.0, specific_heat_j_kg_k: 2000.0}   # ISO VG 320
    thermo_valve:
      switch_temp_k: 318.15                 # 45 degC
      hysteresis_k: 2.0
      travel_time_s: 60.0                   # wax element
    heat_exchanger:
      rated_oil_in_temp_k: 338.15           # 65 degC (sump)
      rated_oil_out_temp_k: 319.15          # 46 degC
      rated_water_in_temp_k: 311.15         # 38 degC (radiator outlet)
      rated_surrounding_temp_k: 308.15      # 35 degC nacelle
      oil_leak_fraction: 0.02
      water_leak_fraction: 0.01
      oil_volume_m3: 0.012
      water_volume_m3: 0.010
    motor_substeps: 4

  generator:                                # eqs 3.37-3.39
    rated_mech_power_w: 5296610.0           # VS_RtPwr (HSS)
    rated_elec_power_w: 5.0e6
    rated_speed_rad_s: 122.9096
    rated_efficiency: 0.9732                # see header
    stator_voltage_v: 690.0                 # assumption: low-voltage DFIG stator
    stator_cos_phi: 0.95
    stator_resistance_ohm: 1.13436e-3       # gives 22 kW copper loss per phase at 4404 A
    rotor_resistance_ohm: 4.51164e-3        # gives 14 kW per phase at 0.4 x 4404 A
    rotor_stator_current_ratio: 0.4         # assumption (turns ratio ~ 1:2.5)
    front_bearing_fraction: 0.15            # of the rated mechanical loss (34 kW)
    rear_bearing_fraction: 0.15

  generator_cooling:                        # eqs 3.40-3.50
    motor:                                  # 3 kW 4-pole
      rated_power_w: 3000.0
      rated_voltage_v: 400.0
      rated_frequency_hz: 50.0
      rated_speed_rad_s: 150.7964           # 1440 rpm
      rated_current_a: 6.3
      rated_cos_phi: 0.80
      pole_pairs: 2
      breakdown_torque_ratio: 3.0
      starting_torque_ratio: 2.4
      starting_current_ratio: 7.0
      rotor_inertia_kg_m2: 0.0095
    pump:                                   # 300 l/min glycol water at 2.5 bar
      rated_pressure_pa: 2.5e5
      rated_flow_m3_s: 5.0e-3
      max_flow_m3_s: 8.0e-3
      drive_efficiency: 0.55
    circuit:
      tau_s: 2.0                            # pressure holder: large capacity
      pre_pressure_pa: 0.5e5
      pipe_inertia_kg_m2: 0.005
    hex_resistance_fraction: 0.3
    radiator_resistance_fraction: 0.3
    water: {density_kg_m3: 1040.0, specific_heat_j_kg_k: 3700.0}   # 30 % glycol
    radiator:
      rated_in_temp_k: 320.676753           # generator water outlet at rated
      rated_out_temp_k: 311.15              # 38 degC
      rated_ambient_temp_k: 298.15          # 25 degC
      rated_roof_wind_m_s: 9.0              # 0.8 x 11.4 m/s
      still_air_fraction: 0.25
      roof_wind_factor: 0.8                 # nacelle-roof speed-up below the rotor (assumption)
      water_volume_m3: 0.06
    motor_substeps: 4

  yaw:                                      # eqs 3.51-3.61
    pump_motor:
      rated_power_w: 1100.0
      rated_voltage_v: 400.0
      rated_frequency_hz: 50.0
      rated_speed_rad_s: 147.6549           # 1410 rpm
      rated_current_a: 2.6
      rated_cos_phi: 0.78
      pole_pairs: 2
      breakdown_torque_ratio: 2.6
      starting_torque_ratio: 2.4
      starting_current_ratio: 5.5
      rotor_inertia_kg_m2: 0.0028
    pump: {rated_pressure_pa: 1.6e7, rated_flow_m3_s: 4.1666667e-5, max_flow_m3_s: 5.4e-5, drive_efficiency: 0.75}
    hydraulics:
      rated_check_valve_drop_pa: 1.0e6      # 10 bar at rated flow
      check_valve_opening_pa: 1.0e5
      pump_leakage_m3_s: 8.3333e-7          # 0.05 l/min (data-sheet class)
      system_leakage_m3_s: 3.3333e-7        # 0.02 l/min
      relief_rated_flow_m3_s: 5.0e-5
      relief_max_flow_m3_s: 8.3333e-5
      relief_switch_pa: 1.9e7
      relief_hysteresis_pa: 5.0e5
      check_valve_max_flow_m3_s: 8.3333e-5
      tau_pump_side_s: 1.0
      tau_system_side_s: 600.0              # accumulator
      control_valve_switch_time_s: 0.2
      control_valve_max_flow_m3_s: 3.3333e-4
    brake:
      design_torque_n_m: 1.5e7              # holding torque (assumption, ~1.5 x extreme yaw moment)
      design_pressure_pa: 1.5e7
      brake_on_pressure_pa: 2.0e6
      friction_coefficient: 0.4
      ring_radius_m: 1.7                    # tower-top diameter 3.87 m
      release_time_s: 2.0
    drives:
      motor:                                # 2.2 kW 4-pole yaw motor
        rated_power_w: 2200.0
        rated_voltage_v: 400.0
        rated_frequency_hz: 50.0
        rated_speed_rad_s: 149.7492         # 1430 rpm
        rated_current_a: 4.8
        rated_cos_phi: 0.80
        pole_pairs: 2
        breakdown_torque_ratio: 2.8
        starting_torque_ratio: 2.5
        starting_current_ratio: 6.5
        rotor_inertia_kg_m2: 0.006
      n_motors: 3
      gear_ratio: 17000.0                   # 0.5 deg/s at rated motor speed
      gear_efficiency: 0.85
      viscous_loss_fraction: 0.02
    nacelle_inertia_kg_m2: 2.60789e6        # ElastoDyn NacYIner
    bearing_friction_n_m: 2.0e5             # yaw-bearing Coulomb friction (assumption)
    friction: {stick_factor: 1.2, speed_quantum_rad_s: 1.0e-4}
    vane_time_constant_s: 10.0
    initial_yaw_rad: 0.0
    substeps: 4

  hss_brake:                                # eqs 3.62-3.71
    pump_motor:
      rated_power_w: 750.0
      rated_voltage_v: 400.0
      rated_frequency_hz: 50.0
      rated_speed_rad_s: 146.6077           # 1400 rpm
      rated_current_a: 1.9
      rated_cos_phi: 0.75
      pole_pairs: 2
      breakdown_torque_ratio: 2.6
      starting_torque_ratio: 2.4
      starting_current_ratio: 5.5
      rotor_inertia_kg_m2: 0.0019
    pump: {rated_pressure_pa: 1.6e7, rated_flow_m3_s: 2.5e-5, max_flow_m3_s: 3.2e-5, drive_efficiency: 0.75}
    hydraulics:
      rated_check_valve_drop_pa: 1.0e6
      check_valve_opening_pa: 1.0e5
      pump_leakage_m3_s: 5.0e-7
      system_leakage_m3_s: 1.6667e-7
      relief_rated_flow_m3_s: 5.0e-5
      relief_max_flow_m3_s: 5.0e-5
      relief_switch_pa: 1.9e7
      relief_hysteresis_pa: 5.0e5
      check_valve_max_flow_m3_s: 5.0e-5
      tau_pump_side_s: 1.0
      tau_system_side_s: 600.0
      control_valve_switch_time_s: 0.1
      control_valve_max_flow_m3_s: 1.0e-3
    design_torque_n_m: 28116.2              # NREL HSSBrTqF
    brake_on_pressure_pa: 1.0e7
    friction_coefficient: 0.4
    disc_radius_m: 0.35
    apply_time_s: 0.6                       # NREL HSSBrDT
    friction: {stick_factor: 1.2, speed_quantum_rad_s: 0.01}
    hss_inertia_kg_m2: 4653.47              # GenIner + rotor inertia / 97^2
    substeps: 4

  pitch_servo:                              # eqs 3.72-3.76
    mode: full
    gear_ratio: 1500.0                      # 8 deg/s at 2000 rpm motor speed
    motor_inertia_kg_m2: 0.05
    blade_pitch_inertia_kg_m2: 5000.0       # assumption (17.7 t blade)
    torque_constant_n_m_a: 2.0
    max_current_a: 200.0                    # 600 kN m at the blade
    natural_frequency_rad_s: 300.0          # report example (Fig. 3.44)
    damping_ratio: 0.5                      # report example
    position_gain_1_s: 20.0
    max_rate_rad_s: 0.1396263               # 8 deg/s (Jonkman 2009)
    bearing_friction_coefficient: 0.015     # report: 1-2 % of the bending moment
    friction: {stick_factor: 1.2, speed_quantum_rad_s: 0.05}
    min_angle_rad: -0.0872665
    max_angle_rad: 1.5707963
    delay_s: 0.0
    min_speed_setpoint_rad_s: 1.745329e-3   # 0.1 deg/s (report)
    rated_bending_moment_n_m: 1.0e7         # RootMyc1 ~ 8-10 MN m near rated
    substeps: 30

  auxiliary_logic:
    oil_pump_high_on_k: 313.15              # 40 degC
    oil_pump_high_off_k: 308.15
    water_pump_on_k: 313.15
    water_pump_off_k: 308.15
    yaw_pressure_on_pa: 1.4e7
    yaw_pressure_off_pa: 1.6e7
    brake_pressure_on_pa: 1.4e7
    brake_pressure_off_pa: 1.6e7
    yaw_start_error_rad: 0.1396263          # 8 deg
    yaw_stop_error_rad: 0.0174533           # 1 deg
    yaw_start_delay_s: 30.0
    yaw_brake_released_pa: 1.5e6

  hydraulics_rate_s: 0.01

thermal:
  ambient_temp_k: 298.15
  rate_s: 1.0
  brake_rate_s: 0.1
  nacelle:
    rated_heat_w: 9.74e4                    # rated release: gearbox 19.6 kW, generator 70.1 kW (housing,
                                            # bearings, air-gap air), HEX leak 4.1 kW, pumps 3.6 kW
    rated_temp_rise_k: 10.0                 # 35 degC at 25 degC outside
    capacity_j_k: 2.0e6                     # air + participating structure
  gearbox:                                  # eqs 4.38-4.45
    rated_mesh_temp_k: 353.15               # 80 degC
    rated_oil_temp_k: 338.15                # 65 degC
    rated_housing_temp_k: 323.15            # 50 degC
    rated_ssb_temp_k: 345.15                # 72 degC
    rated_fsb_temp_k: 355.15                # 82 degC
    rated_oil_in_temp_k: 319.15             # 46 degC
    rated_surrounding_temp_k: 308.15
    ssb_to_oil_fraction: 0.6
    ssb_to_housing_fraction: 0.3
    fsb_to_oil_fraction: 0.7
    fsb_to_housing_fraction: 0.2
    mesh: {mass_kg: 3000.0, specific_heat_j_kg_k: 460.0}
    oil: {mass_kg: 350.0, specific_heat_j_kg_k: 2000.0}
    housing: {mass_kg: 25000.0, specific_heat_j_kg_k: 500.0}
    ssb: {mass_kg: 1000.0, specific_heat_j_kg_k: 460.0}
    fsb: {mass_kg: 200.0, specific_heat_j_kg_k: 460.0}
  generator:                                # eqs 4.46-4.59
    rated_stator_cu_temp_k: 383.15          # 110 degC (class F, B-rise)
    rated_stator_fe_temp_k: 368.15
    rated_rotor_cu_temp_k: 393.15
    rated_rotor_fe_temp_k: 378.15
    rated_air_out_temp_k: 333.15
    rated_housing_temp_k: 328.15
    rated_front_bearing_temp_k: 343.15
    rated_rear_bearing_temp_k: 343.15
    rated_water_in_temp_k: 318.176753       # = HEX water outlet (eq 3.32)
    rated_water_out_temp_k: 320.676753
    rated_surrounding_temp_k: 308.15
    stator_to_air_fraction: 0.15
    front_bearing_to_housing_fraction: 0.5
    rear_bearing_to_housing_fraction: 0.5
    rotor_section_coupling: 0.05
    stator_section_coupling: 0.05
    stator_cu: {mass_kg: 1500.0, specific_heat_j_kg_k: 385.0}
    stator_fe: {mass_kg: 7000.0, specific_heat_j_kg_k: 460.0}
    rotor_cu: {mass_kg: 900.0, specific_heat_j_kg_k: 385.0}
    rotor_fe: {mass_kg: 5000.0, specific_heat_j_kg_k: 460.0}
    air: {mass_kg: 5.0, specific_heat_j_kg_k: 1005.0}
    water: {mass_kg: 60.0, specific_heat_j_kg_k: 3700.0}
    housing: {mass_kg: 6000.0, specific_heat_j_kg_k: 500.0}
    front_bearing: {mass_kg: 150.0, specific_heat_j_kg_k: 460.0}
    rear_bearing: {mass_kg: 150.0, specific_heat_j_kg_k: 460.0}
  brake:                                    # eqs 4.60-4.68
    design_max_outer_rise_k: 300.0          # full stop from rated speed at HSSBrTqF
    design_speed_rad_s: 122.9096
    outer_ring: {mass_kg: 200.0, specific_heat_j_kg_k: 460.0}
    inner_ring: {mass_kg: 150.0, specific_heat_j_kg_k: 460.0}
    outer_to_surrounding_fraction: 0.1
    inner_to_surrounding_fraction: 0.2

sensors:
  seed: 20070601
  channels:
    - {signal: gbx_oil_pressure_pa, name: meas_gbx_oil_pressure_pa, time_constant_s: 0.05, quantum: 1000.0, noise_std: 500.0}
    - {signal: gbx_oil_inlet_pressure_pa, name: meas_gbx_oil_inlet_pressure_pa, time_constant_s: 0.05, quantum: 1000.0, noise_std: 500.0}
    - {signal: gbx_oil_flow_m3_s, name: meas_gbx_oil_flow_m3_s, time_constant_s: 0.5, quantum: 1.0e-5}
    - {signal: gbx_oil_sump_temp_k, name: meas_gbx_oil_sump_temp_k, time_constant_s: 5.0, sample_period_s: 1.0, quantum: 0.1, noise_std: 0.05}
    - {signal: gbx_oil_inlet_temp_k, name: meas_gbx_oil_inlet_temp_k, time_constant_s: 5.0, sample_period_s: 1.0, quantum: 0.1, noise_std: 0.05}
    - {signal: gbx_mesh_temp_k, name: meas_gbx_mesh_temp_k, time_constant_s: 5.0, sample_period_s: 1.0, quantum: 0.1, noise_std: 0.05}
    - {signal: gbx_ssb_temp_k, name: meas_gbx_ssb_temp_k, time_constant_s: 5.0, sample_period_s: 1.0, quantum: 0.1, noise_std: 0.05}
    - {signal: gbx_fsb_temp_k, name: meas_gbx_fsb_temp_k, time_constant_s: 5.0, sample_period_s: 1.0, quantum: 0.1, noise_std: 0.05}
    - {signal: gbx_oil_pump_current_a, name: meas_gbx_oil_pump_current_a, time_constant_s: 0.1, quantum: 0.01}
    - {signal: gen_stator_winding_temp_k, name: meas_gen_stator_winding_temp_k, size: 3, time_constant_s: 5.0, sample_period_s: 1.0, quantum: 0.1, noise_std: 0.05}
    - {signal: gen_front_bearing_temp_k, name: meas_gen_front_bearing_temp_k, time_constant_s: 5.0, sample_period_s: 1.0, quantum: 0.1, noise_std: 0.05}
    - {signal: gen_rear_bearing_temp_k, name: meas_gen_rear_bearing_temp_k, time_constant_s: 5.0, sample_period_s: 1.0, quantum: 0.1, noise_std: 0.05}
    - {signal: gen_water_out_temp_k, name: meas_gen_water_out_temp_k, time_constant_s: 5.0, sample_period_s: 1.0, quantum: 0.1}
    - {signal: hex_water_out_temp_k, name: meas_gen_water_in_temp_k, time_constant_s: 5.0, sample_period_s: 1.0, quantum: 0.1}
    - {signal: gen_water_pressure_pa, name: meas_gen_water_pressure_pa, time_constant_s: 0.05, quantum: 1000.0, noise_std: 500.0}
    - {signal: gen_water_flow_m3_s, name: meas_gen_water_flow_m3_s, time_constant_s: 0.5, quantum: 1.0e-5}
    - {signal: gen_water_pump_current_a, name: meas_gen_water_pump_current_a, time_constant_s: 0.1, quantum: 0.01}
    - {signal: yaw_brake_pressure_pa, name: meas_yaw_brake_pressure_pa, time_constant_s: 0.02, quantum: 1.0e4, noise_std: 5.0e3}
    - {signal: yaw_pump_current_a, name: meas_yaw_pump_current_a, time_constant_s: 0.1, quantum: 0.01}
    - {signal: yaw_motor_current_a, name: meas_yaw_motor_current_a, size: 3, time_constant_s: 0.1, quantum: 0.01}
    - {signal: yaw_rate_rad_s, name: meas_yaw_rate_rad_s, time_constant_s: 0.1, quantum: 1.0e-5}
    - {signal: hss_brake_pressure_pa, name: meas_hss_brake_pressure_pa, time_constant_s: 0.02, quantum: 1.0e4, noise_std: 5.0e3}
    - {signal: hss_brake_applied, name: meas_hss_brake_applied}       # limit switch: linings on the disc
    - {signal: brake_pump_current_a, name: meas_brake_pump_current_a, time_constant_s: 0.1, quantum: 0.01}
    - {signal: brake_disc_outer_temp_k, name: meas_brake_lining_temp_k, time_constant_s: 2.0, sample_period_s: 0.1, quantum: 0.5}
    - {signal: pitch_motor_current_a, name: meas_pitch_motor_current_a, size: 3, time_constant_s: 0.005, quantum: 0.1}
    - {signal: nacelle_temp_k, name: meas_nacelle_temp_k, time_constant_s: 10.0, sample_period_s: 1.0, quantum: 0.1}
    # grid transducer at the point of connection (assumption: one-cycle rms, 5-cycle frequency)
    - {signal: grid_voltage_pu, name: meas_grid_voltage_pu, time_constant_s: 0.02, quantum: 1.0e-3}
    - {signal: grid_frequency_hz, name: meas_grid_frequency_hz, time_constant_s: 0.1, quantum: 0.01}

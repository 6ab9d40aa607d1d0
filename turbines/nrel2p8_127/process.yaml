# Process file of NREL-2p8-127.fst, written by `wtsim init` from the deck and its controller's parameter file (NREL-2p8-127_DISCON.IN).
# Every value says where it came from; edit any of them (the file is read as written).  Units are SI unless the key says otherwise.

name: NREL-2p8-127                              # the deck's file name

deck: "rosco:Examples/Test_Cases/NREL_2p8_127/NREL-2p8-127.fst" # OpenFAST main input file

rotor_performance: "rosco:Examples/Test_Cases/NREL_2p8_127/NREL-2p8-127_Cp_Ct_Cq.txt" # DISCON.IN PerfFileName

simulation:
  step_s: 0.01                                  # 100 Hz mechanics and aerodynamics

aero:
  model: bem                                    # report 4.2
  layout: aerodyn_nodes                         # the deck's AeroDyn blade nodes (like for like with OpenFAST)

operation:
  rated_power_w: 2800000.0                      # DISCON.IN VS_RtPwr
  rated_gen_speed_rad_s: 122.90967              # DISCON.IN PC_RefSpd (1173.7 rpm)
  min_gen_speed_rad_s: 37.63564                 # DISCON.IN VS_MinOMSpd
  optimal_tsr: 8.207                            # DISCON.IN VS_TSRopt
  cut_in_wind_m_s: 3.0                          # IEC design practice (all three reference turbines); override here
  cut_out_wind_m_s: 25.0                        # IEC design practice (all three reference turbines); override here

generator:
  model: torque_lag                             # reduced converter model; dfig: report 4.5
  torque_time_constant_s: 0.02                  # converter torque loop, reduced model
  max_torque_n_m: 26673.4                       # DISCON.IN VS_MaxTq

pitch_actuator:
  natural_frequency_rad_s: 300.0                # report example (eq. 3.75, Fig. 3.44)
  damping_ratio: 0.5                            # report example
  delay_s: 0.0                                  # none
  max_rate_deg_s: 9.99811                       # DISCON.IN PC_MaxRat
  min_angle_deg: -9.99983                       # DISCON.IN PC_MinPit
  max_angle_deg: 89.9544                        # DISCON.IN PC_MaxPit

baseline_controller:
  corner_freq_rad_s: 2.0708                     # F_LPFCornerFreq
  pc_kp_s: 0.0522967                            # k0 of GK = 1/(1 + theta/theta_K) fitted to PC_GS_KP
  pc_ki: 0.00168791                             # PC_GS_KI at its first angle, referred to 0 pitch by GK
  pc_kk_rad: 0.0688015                          # theta_K fitted to PC_GS_KP
  pc_ref_speed_rad_s: 122.90967                 # PC_RefSpd
  pc_min_pitch_rad: 0.0                         # PC_FinePit
  pc_max_pitch_rad: 1.57                        # PC_MaxPit
  pc_max_rate_rad_s: 0.1745                     # PC_MaxRat
  vs_rated_gen_speed_rad_s: 121.681             # 0.99 VS_RefSpd (DISCON.F90: 1161.963 of 1173.7 rpm)
  vs_rated_power_w: 2980380.747                 # mechanical: VS_RtPwr / GenEff
  vs_max_torque_n_m: 26673.4                    # VS_MaxTq
  vs_rgn2_k: 1.78667                            # VS_Rgn2K
  vs_cut_in_speed_rad_s: 37.63564               # VS_MinOMSpd
  vs_rgn2_speed_rad_s: 48.9263                  # 1.3 VS_MinOMSpd (DISCON.F90: 871 of 670 rpm)
  vs_slip_pc: 10.0                              # DISCON.F90 VS_SlPc
  vs_max_rate_n_m_s: 22000.0                    # VS_MaxRat
  vs_rgn3_min_pitch_rad: 0.01745                # DISCON.F90 VS_Rgn3MP (1 deg)

supervisor:
  emergency_rate_deg_s: 9.99811                 # the actuator's rate (DISCON.IN PC_MaxRat)
  normal_stop_rate_deg_s: 4.99906               # half the actuator's rate
  startup_rate_deg_s: 2.49953                   # a quarter of the actuator's rate

shaft_brake:
  full_torque_n_m: 15820.9                      # 0.652 x rated HSS torque (the deck gives none; NREL 5-MW HSSBrTqF / VS_RtTq)
  deploy_time_s: 0.6                            # 0.6 s: the deck gives none (NREL 5-MW HSSBrDT)

rosco:
  library: "rosco:rosco/lib/libdiscon.so"       # ServoDyn DLL_FileName 'DISCON_LIB_PATH' is not a file: the installed ROSCO
  param_file: "rosco:Examples/Test_Cases/NREL_2p8_127/NREL-2p8-127_DISCON.IN" # ServoDyn DLL_InFile

devices:                                        # report ch. 3 (wtsim.devices.params)
  supply:                                       # auxiliary supply
    voltage_v: 400.0                            # 400 V auxiliary supply
    frequency_hz: 50.0                          # 50 Hz
  gearbox:                                      # eqs 3.13-3.19
    rated_torque_n_m: 2.35211e+06               # VS_RtTq 24248.5 N m x GBRatio (LSS)
    rated_speed_rad_s: 1.26711                  # rated generator speed / GBRatio
    rated_efficiency: 0.955                     # ElastoDyn GBoxEff
    gear_ratio: 97.0                            # ElastoDyn GBRatio
    design_speed_ratio: 1.5                     # report example (Fig. 3.10)
    design_torque_ratio: 1.25                   # report example (Fig. 3.10)
    torque_loss_fraction: 0.018                 # C_T = 40 % of the rated torque loss (assumption)
    ssb_loss_fraction: 0.1                      # assumption: planet-carrier bearings
    fsb_loss_fraction: 0.15                     # assumption: HSS bearings
  gearbox_oil:                                  # eqs 3.20-3.36
    motor_high:                                 # 5.5 kW 4-pole, 400 V
      rated_power_w: 5500.0                     # first IEC 60072-1 rating >= 1.2 x pump shaft power 3.52 kW (eq 3.12)
      rated_voltage_v: 400.0                    # auxiliary supply 400 V
      rated_frequency_hz: 50.0                  # auxiliary supply 50 Hz
      rated_speed_rad_s: 152.354                # 1455 rpm: slip 0.0595 (P/kW)^-0.40 (IE3 4-pole catalogue law)
      rated_current_a: 10.6685                  # P / (sqrt 3 U eta cos phi), IE3 4-pole eta = 0.896 (IEC 60034-30-1)
      rated_cos_phi: 0.830484                   # IE3 4-pole catalogue law: 0.762 + 0.0925 log10(P/kW), <= 0.87
      pole_pairs: 2                             # 4-pole winding
      breakdown_torque_ratio: 3.03316           # IE3 4-pole catalogue law: 2.70 + 0.45 log10(P/kW)
      starting_torque_ratio: 2.28895            # IE3 4-pole catalogue law: 2.40 - 0.15 log10(P/kW)
      starting_current_ratio: 7.18073           # IE3 4-pole catalogue law: 5.7 + 2.0 log10(P/kW)
      rotor_inertia_kg_m2: 0.0208833            # IE3 4-pole catalogue law: 2.7e-3 kg m^2 (P/kW)^1.2
    motor_low:                                  # 3 kW 8-pole, 400 V
      rated_power_w: 3000.0                     # largest rating <= 0.55 x 5.5 kW (4/8-pole Dahlander low-speed winding)
      rated_voltage_v: 400.0                    # auxiliary supply 400 V
      rated_frequency_hz: 50.0                  # auxiliary supply 50 Hz
      rated_speed_rad_s: 75.5285                # 721 rpm: slip 0.0595 (P/kW)^-0.40 (IE3 4-pole catalogue law)
      rated_current_a: 8.35442                  # P / (sqrt 3 U eta cos phi), IE3 8-pole eta = 0.835 (IEC 60034-30-1)
      rated_cos_phi: 0.620723                   # Dahlander 8-pole winding (anchor: NREL 5-MW 3 kW winding): 0.77 x the 4-pole law
      pole_pairs: 4                             # 8-pole winding
      breakdown_torque_ratio: 2.5147            # Dahlander 8-pole winding (anchor: NREL 5-MW 3 kW winding): 4-pole law - 0.4
      starting_torque_ratio: 2.00245            # Dahlander 8-pole winding (anchor: NREL 5-MW 3 kW winding): 0.86 x the 4-pole law
      starting_current_ratio: 4.52488           # Dahlander 8-pole winding (anchor: NREL 5-MW 3 kW winding): 0.68 x the 4-pole law
      rotor_inertia_kg_m2: 0.0208833            # the same rotor as the high-speed winding
    pump:                                       # 211 l/min at 6 bar
      rated_pressure_pa: 600000.0               # 6 bar splash lubrication (class value)
      rated_flow_m3_s: 0.00351737               # carries 0.877 x the 134.1 kW rated loss at 65 -> 46 degC (anchor: NREL 5-MW 250 l/min)
      max_flow_m3_s: 0.00562779                 # 1.6 x rated flow (virtual zero-pressure point, class value, NREL 5-MW)
      drive_efficiency: 0.6                     # eta_drv incl. viscous friction (class value, NREL 5-MW)
    circuit:                                    # eqs 3.22-3.25
      tau_s: 0.5                                # open system (atmospheric gearbox): small capacity, report
      pre_pressure_pa: 100000.0                 # 1 bar static counter pressure (assumption)
      pipe_inertia_kg_m2: 0.0104416             # impeller + coupling: 0.5 x motor rotor inertia (anchor: NREL 5-MW)
    filter_resistance_fraction: 0.3             # assumption: share of R_sys,rat (eq 3.24)
    valve_resistance_fraction: 0.1              # assumption: share of R_sys,rat
    hex_resistance_fraction: 0.25               # assumption: share of R_sys,rat
    filter_pollution: 0.0                       # clean filter
    oil:                                        # ISO VG 320 gear oil
      density_kg_m3: 880.0                      # ISO VG 320 gear oil, data sheet
      specific_heat_j_kg_k: 2000.0              # ISO VG 320 gear oil, data sheet
    thermo_valve:                               # eq 3.26
      switch_temp_k: 318.15                     # 45 degC, just below the 46 degC rated HEX outlet
      hysteresis_k: 2.0                         # wax-element thermostat class
      travel_time_s: 60.0                       # wax element
    heat_exchanger:                             # eqs 3.27-3.36
      rated_oil_in_temp_k: 338.15               # 65 degC = gearbox sump (chain)
      rated_oil_out_temp_k: 319.15              # 46 degC = gearbox oil inlet (chain)
      rated_water_in_temp_k: 311.15             # 38 degC = radiator outlet (chain)
      rated_surrounding_temp_k: 308.15          # 35 degC nacelle (chain)
      oil_leak_fraction: 0.02                   # assumption: 2 % of the oil heat to the nacelle
      water_leak_fraction: 0.01                 # assumption: 1 % of the water heat
      oil_volume_m3: 0.0101303                  # 8.6e-5 m^3/kW x 117.6 kW duty (anchor: NREL 5-MW)
      water_volume_m3: 0.0084419                # 7.2e-5 m^3/kW x 117.6 kW duty (anchor: NREL 5-MW)
    motor_substeps: 4                           # motor speed substeps (numerics)
  generator:                                    # eqs 3.37-3.39
    rated_mech_power_w: 2.98038e+06             # P / GenEff: rated torque VS_RtTq x rated speed
    rated_elec_power_w: 2800000.0               # rated power (VS_RtPwr)
    rated_speed_rad_s: 122.90967                # rated generator speed (PC_RefSpd)
    rated_efficiency: 0.939477                  # GenEff x GBoxEff / eta_gbx: the generator's own share
    stator_voltage_v: 690.0                     # 690 V while I_s,rat <= 5 kA, else 3.3 kV (assumption)
    stator_cos_phi: 0.95                        # assumption
    stator_resistance_ohm: 0.00459698           # stator Cu = 0.465 x rated loss at I_s = 2466 A (anchor: NREL 5-MW file)
    rotor_resistance_ohm: 0.0182891             # rotor Cu = 0.296 x rated loss at I_r = 986 A (anchor: NREL 5-MW file)
    rotor_stator_current_ratio: 0.4             # assumption (turns ratio ~ 1:2.5)
    front_bearing_fraction: 0.15                # of the rated mechanical loss (assumption)
    rear_bearing_fraction: 0.15                 # of the rated mechanical loss (assumption)
  generator_cooling:                            # eqs 3.40-3.50
    motor:                                      # 3 kW 4-pole, 400 V
      rated_power_w: 3000.0                     # first IEC 60072-1 rating >= 1.2 x pump shaft power 2.18 kW (eq 3.12)
      rated_voltage_v: 400.0                    # auxiliary supply 400 V
      rated_frequency_hz: 50.0                  # auxiliary supply 50 Hz
      rated_speed_rad_s: 151.057                # 1442 rpm: slip 0.0595 (P/kW)^-0.40 (IE3 4-pole catalogue law)
      rated_current_a: 6.12483                  # P / (sqrt 3 U eta cos phi), IE3 4-pole eta = 0.877 (IEC 60034-30-1)
      rated_cos_phi: 0.806134                   # IE3 4-pole catalogue law: 0.762 + 0.0925 log10(P/kW), <= 0.87
      pole_pairs: 2                             # 4-pole winding
      breakdown_torque_ratio: 2.9147            # IE3 4-pole catalogue law: 2.70 + 0.45 log10(P/kW)
      starting_torque_ratio: 2.32843            # IE3 4-pole catalogue law: 2.40 - 0.15 log10(P/kW)
      starting_current_ratio: 6.65424           # IE3 4-pole catalogue law: 5.7 + 2.0 log10(P/kW)
      rotor_inertia_kg_m2: 0.0100904            # IE3 4-pole catalogue law: 2.7e-3 kg m^2 (P/kW)^1.2
    pump:                                       # 287.7 l/min at 2.5 bar
      rated_pressure_pa: 250000.0               # 2.5 bar glycol water circuit (class value)
      rated_flow_m3_s: 0.00479466               # gearbox HEX + jacket 175.3 kW at a 9.5 K circuit rise (anchor: NREL 5-MW 300 l/min)
      max_flow_m3_s: 0.00767146                 # 1.6 x rated flow (virtual zero-pressure point, class value, NREL 5-MW)
      drive_efficiency: 0.55                    # eta_drv incl. viscous friction (class value, NREL 5-MW)
    circuit:                                    # eqs 3.22-3.25
      tau_s: 2.0                                # pressure holder: large capacity, report
      pre_pressure_pa: 50000.0                  # 0.5 bar pre-pressure of the holder (assumption)
      pipe_inertia_kg_m2: 0.00504521            # impeller + coupling: 0.5 x motor rotor inertia (anchor: NREL 5-MW)
    hex_resistance_fraction: 0.3                # assumption: share of R_sys,rat (eq 3.43)
    radiator_resistance_fraction: 0.3           # assumption: share of R_sys,rat
    water:                                      # 30 % glycol water
      density_kg_m3: 1040.0                     # 30 % glycol water, data sheet
      specific_heat_j_kg_k: 3700.0              # 30 % glycol water, data sheet
    radiator:                                   # eqs 3.45-3.50
      rated_in_temp_k: 320.65                   # = generator water outlet at rated (chain)
      rated_out_temp_k: 311.15                  # 38 degC (chain)
      rated_ambient_temp_k: 298.15              # 25 degC rated ambient (chain)
      rated_roof_wind_m_s: 7.624                # roof factor 0.8 x rated wind
      still_air_fraction: 0.25                  # assumption: radiation + natural convection share
      roof_wind_factor: 0.8                     # nacelle-roof speed-up below the rotor (assumption)
      water_volume_m3: 0.0573726                # 3.27e-4 m^3/kW x 175.3 kW (anchor: NREL 5-MW 60 l)
    motor_substeps: 4                           # motor speed substeps (numerics)
  yaw:                                          # eqs 3.51-3.61
    pump_motor:                                 # 1.5 kW 4-pole, 400 V
      rated_power_w: 1500.0                     # first IEC 60072-1 rating >= 1.2 x pump shaft power 1.09 kW (eq 3.12)
      rated_voltage_v: 400.0                    # auxiliary supply 400 V
      rated_frequency_hz: 50.0                  # auxiliary supply 50 Hz
      rated_speed_rad_s: 149.133                # 1424 rpm: slip 0.0595 (P/kW)^-0.40 (IE3 4-pole catalogue law)
      rated_current_a: 3.26123                  # P / (sqrt 3 U eta cos phi), IE3 4-pole eta = 0.853 (IEC 60034-30-1)
      rated_cos_phi: 0.778288                   # IE3 4-pole catalogue law: 0.762 + 0.0925 log10(P/kW), <= 0.87
      pole_pairs: 2                             # 4-pole winding
      breakdown_torque_ratio: 2.77924           # IE3 4-pole catalogue law: 2.70 + 0.45 log10(P/kW)
      starting_torque_ratio: 2.37359            # IE3 4-pole catalogue law: 2.40 - 0.15 log10(P/kW)
      starting_current_ratio: 6.05218           # IE3 4-pole catalogue law: 5.7 + 2.0 log10(P/kW)
      rotor_inertia_kg_m2: 0.00439211           # IE3 4-pole catalogue law: 2.7e-3 kg m^2 (P/kW)^1.2
    pump:                                       # 3.076 l/min at 160 bar
      rated_pressure_pa: 1.6e+07                # 160 bar brake hydraulics (class value)
      rated_flow_m3_s: 5.12738e-05              # 1.89e-12 m^3/s per N x lining force 27.1 MN (cylinder volume; anchor: NREL 5-MW 2.5 l/min for 22 MN)
      max_flow_m3_s: 6.64508e-05                # 1.296 x rated flow (virtual zero-pressure point, class value, NREL 5-MW)
      drive_efficiency: 0.75                    # eta_drv incl. viscous friction (class value, NREL 5-MW)
    hydraulics:                                 # eqs 3.63-3.67
      rated_check_valve_drop_pa: 1.0e+06        # 10 bar at rated flow (valve class)
      check_valve_opening_pa: 100000.0          # 1 bar cracking pressure (valve class)
      pump_leakage_m3_s: 1.02548e-06            # 0.02 x pump flow (data-sheet class; anchor: NREL 5-MW yaw hydraulics)
      system_leakage_m3_s: 4.1019e-07           # 0.008 x pump flow (data-sheet class; anchor: NREL 5-MW yaw hydraulics)
      relief_rated_flow_m3_s: 6.15286e-05       # 1.2 x pump flow (anchor: NREL 5-MW yaw hydraulics)
      relief_max_flow_m3_s: 0.000102548         # 2 x pump flow (anchor: NREL 5-MW yaw hydraulics)
      relief_switch_pa: 1.9e+07                 # 190 bar, above the 160 bar pump rating (valve class)
      relief_hysteresis_pa: 500000.0            # 5 bar (valve class)
      check_valve_max_flow_m3_s: 0.000102548    # 2 x pump flow (anchor: NREL 5-MW yaw hydraulics)
      tau_pump_side_s: 1.0                      # tau_p, report: pump side small
      tau_system_side_s: 600.0                  # tau_s, accumulator: report > 10 tau_p
      control_valve_switch_time_s: 0.2          # solenoid valve class (anchor: NREL 5-MW yaw hydraulics)
      control_valve_max_flow_m3_s: 0.000424462  # 1.05 x the flow of a 2 s release from 195 bar (eq 3.56)
    brake:                                      # eqs 3.60-3.61
      design_torque_n_m: 1.11071e+07            # 1.5 x M_ext = 1.5 x 0.2 x T_rat x R (584.2 kN thrust; anchor: NREL 5-MW 15 MN m)
      design_pressure_pa: 1.5e+07               # rated system pressure: pump 160 bar - check valve 10 bar
      brake_on_pressure_pa: 2.0e+06             # linings touch at 20 bar (assumption)
      friction_coefficient: 0.4                 # organic linings (class value)
      ring_radius_m: 1.02295                    # 0.44 x tower-top diameter 2.325 m (AeroDyn TwrDiam)
      release_time_s: 2.0                       # assumption
    drives:                                     # eq 3.59
      motor:                                    # 2.2 kW 4-pole, 400 V
        rated_power_w: 2200.0                   # first IEC 60072-1 rating >= M_ext/16 x yaw rate / (3 x 0.85) = 1.58 kW
        rated_voltage_v: 400.0                  # auxiliary supply 400 V
        rated_frequency_hz: 50.0                # auxiliary supply 50 Hz
        rated_speed_rad_s: 150.261              # 1435 rpm: slip 0.0595 (P/kW)^-0.40 (IE3 4-pole catalogue law)
        rated_current_a: 4.61467                # P / (sqrt 3 U eta cos phi), IE3 4-pole eta = 0.867 (IEC 60034-30-1)
        rated_cos_phi: 0.793674                 # IE3 4-pole catalogue law: 0.762 + 0.0925 log10(P/kW), <= 0.87
        pole_pairs: 2                           # 4-pole winding
        breakdown_torque_ratio: 2.85409         # IE3 4-pole catalogue law: 2.70 + 0.45 log10(P/kW)
        starting_torque_ratio: 2.34864          # IE3 4-pole catalogue law: 2.40 - 0.15 log10(P/kW)
        starting_current_ratio: 6.38485         # IE3 4-pole catalogue law: 5.7 + 2.0 log10(P/kW)
        rotor_inertia_kg_m2: 0.00695458         # IE3 4-pole catalogue law: 2.7e-3 kg m^2 (P/kW)^1.2
      n_motors: 3                               # three drives (the yaw block's three motor-fault inputs)
      gear_ratio: 17312.8                       # rated motor speed / yaw rate 0.497 deg/s (blade tips at 0.55 m/s, within 0.3 .. 0.5 deg/s)
      gear_efficiency: 0.85                     # planetary yaw gear + pinion (class value)
      viscous_loss_fraction: 0.02               # assumption
    nacelle_inertia_kg_m2: 693579.6266          # ElastoDyn NacYIner
    bearing_friction_n_m: 54497.6               # 0.034 x tower-top weight (159.8 t) x ring radius (anchor: NREL 5-MW 0.2 MN m)
    friction:                                   # report 3.1.3
      stick_factor: 1.2                         # stick / Coulomb (assumption)
      speed_quantum_rad_s: 9.98109e-05          # 1.15 % of the yaw rate (numerics)
    vane_time_constant_s: 10.0                  # wind-vane low pass (assumption)
    initial_yaw_rad: 0.0                        # aligned
    substeps: 4                                 # hydraulics and mechanics substeps (numerics)
  hss_brake:                                    # eqs 3.62-3.71
    pump_motor:                                 # 0.55 kW 4-pole, 400 V
      rated_power_w: 550.0                      # first IEC 60072-1 rating >= 1.2 x pump shaft power 0.364 kW (eq 3.12)
      rated_voltage_v: 400.0                    # auxiliary supply 400 V
      rated_frequency_hz: 50.0                  # auxiliary supply 50 Hz
      rated_speed_rad_s: 145.209                # 1387 rpm: slip 0.0595 (P/kW)^-0.40 (IE3 4-pole catalogue law)
      rated_current_a: 1.33132                  # P / (sqrt 3 U eta cos phi), IE3 4-pole eta = 0.808 (IEC 60034-30-1)
      rated_cos_phi: 0.737984                   # IE3 4-pole catalogue law: 0.762 + 0.0925 log10(P/kW), <= 0.87
      pole_pairs: 2                             # 4-pole winding
      breakdown_torque_ratio: 2.58316           # IE3 4-pole catalogue law: 2.70 + 0.45 log10(P/kW)
      starting_torque_ratio: 2.43895            # IE3 4-pole catalogue law: 2.40 - 0.15 log10(P/kW)
      starting_current_ratio: 5.18073           # IE3 4-pole catalogue law: 5.7 + 2.0 log10(P/kW)
      rotor_inertia_kg_m2: 0.00131765           # IE3 4-pole catalogue law: 2.7e-3 kg m^2 (P/kW)^1.2
    pump:                                       # 1.022 l/min at 160 bar
      rated_pressure_pa: 1.6e+07                # 160 bar brake hydraulics (class value)
      rated_flow_m3_s: 1.70394e-05              # 1.24e-10 m^3/s per N x spring force 136.9 kN (cylinder volume; anchor: NREL 5-MW 1.5 l/min for 0.2 MN)
      max_flow_m3_s: 2.18104e-05                # 1.28 x rated flow (virtual zero-pressure point, class value, NREL 5-MW)
      drive_efficiency: 0.75                    # eta_drv incl. viscous friction (class value, NREL 5-MW)
    hydraulics:                                 # eqs 3.63-3.67
      rated_check_valve_drop_pa: 1.0e+06        # 10 bar at rated flow (valve class)
      check_valve_opening_pa: 100000.0          # 1 bar cracking pressure (valve class)
      pump_leakage_m3_s: 3.40788e-07            # 0.02 x pump flow (data-sheet class; anchor: NREL 5-MW brake hydraulics)
      system_leakage_m3_s: 1.13596e-07          # 0.006667 x pump flow (data-sheet class; anchor: NREL 5-MW brake hydraulics)
      relief_rated_flow_m3_s: 3.40788e-05       # 2 x pump flow (anchor: NREL 5-MW brake hydraulics)
      relief_max_flow_m3_s: 3.40788e-05         # 2 x pump flow (anchor: NREL 5-MW brake hydraulics)
      relief_switch_pa: 1.9e+07                 # 190 bar, above the 160 bar pump rating (valve class)
      relief_hysteresis_pa: 500000.0            # 5 bar (valve class)
      check_valve_max_flow_m3_s: 3.40788e-05    # 2 x pump flow (anchor: NREL 5-MW brake hydraulics)
      tau_pump_side_s: 1.0                      # tau_p, report: pump side small
      tau_system_side_s: 600.0                  # tau_s, accumulator: report > 10 tau_p
      control_valve_switch_time_s: 0.1          # solenoid valve class (anchor: NREL 5-MW brake hydraulics)
      control_valve_max_flow_m3_s: 0.000681525  # 1.05 x the flow of a 0.6 s apply from 195 bar (eq 3.67)
    design_torque_n_m: 15820.9                  # 0.652 x rated HSS torque (the deck gives none; NREL 5-MW HSSBrTqF / VS_RtTq)
    brake_on_pressure_pa: 1.0e+07               # braking starts below 100 bar (assumption)
    friction_coefficient: 0.4                   # sintered linings (class value)
    disc_radius_m: 0.288952                     # 0.35 m x (T / 28 116 N m)^(1/3) (similarity; anchor NREL 5-MW)
    apply_time_s: 0.6                           # 0.6 s: the deck gives none (NREL 5-MW HSSBrDT)
    friction:                                   # report 3.1.3
      stick_factor: 1.2                         # stick / Coulomb (assumption)
      speed_quantum_rad_s: 0.01                 # 8.1e-5 x rated generator speed (numerics)
    hss_inertia_kg_m2: 7051.49                  # GenIner + rotor inertia / GBRatio^2
    substeps: 4                                 # hydraulics and mechanics substeps (numerics)
  pitch_servo:                                  # eqs 3.72-3.76
    mode: full                                  # full PI speed servo with bearing friction
    gear_ratio: 1200.23                         # 2000 rpm motor top speed / pitch rate 10 deg/s
    motor_inertia_kg_m2: 0.0439408              # 0.05 kg m^2 x (T_peak / 400 N m)^(5/3) (similarity; anchor NREL 5-MW)
    blade_pitch_inertia_kg_m2: 3689.23          # 7.1e-5 x blade mass x R^2 (anchor: NREL 5-MW 5000 kg m^2)
    torque_constant_n_m_a: 2.0                  # PM servo on a fixed DC bus (class value, NREL 5-MW)
    max_current_a: 185.084                      # peak motor torque 370.2 N m / K_t; peak = 6 % of M_bend at the blade
    natural_frequency_rad_s: 300.0              # report example (Fig. 3.44)
    damping_ratio: 0.5                          # report example (Fig. 3.44)
    position_gain_1_s: 20.0                     # outer angle loop (assumption)
    max_rate_rad_s: 0.1745                      # DISCON PC_MaxRat
    bearing_friction_coefficient: 0.015         # report: 1-2 % of the bending moment
    friction:                                   # report 3.1.3
      stick_factor: 1.2                         # stick / Coulomb (assumption)
      speed_quantum_rad_s: 0.05                 # motor speed quantum (numerics)
    min_angle_rad: -0.261796                    # PC_MinPit - 5 deg (end stop margin)
    max_angle_rad: 1.57                         # PC_MaxPit (feather stop)
    delay_s: 0.0                                # no servo delay (report: 0.005 ms effective)
    min_speed_setpoint_rad_s: 0.00174533        # 0.1 deg/s (report)
    rated_bending_moment_n_m: 7.40476e+06       # T_rat / B x 0.6 R (584.2 kN thrust)
    substeps: 30                                # speed-loop substeps (numerics)
  auxiliary_logic:                              # default auxiliary logic
    oil_pump_high_on_k: 313.15                  # 40 degC: below the 45 degC thermostat (design)
    oil_pump_high_off_k: 308.15                 # 5 K hysteresis
    water_pump_on_k: 313.15                     # 40 degC oil or winding (design)
    water_pump_off_k: 308.15                    # 5 K hysteresis
    yaw_pressure_on_pa: 1.4e+07                 # 0.875 x yaw pump rated pressure
    yaw_pressure_off_pa: 1.6e+07                # yaw pump rated pressure
    brake_pressure_on_pa: 1.4e+07               # 0.875 x brake pump rated pressure
    brake_pressure_off_pa: 1.6e+07              # brake pump rated pressure
    yaw_start_error_rad: 0.139626               # 8 deg misalignment (assumption)
    yaw_stop_error_rad: 0.0174533               # 1 deg (assumption)
    yaw_start_delay_s: 30.0                     # misalignment must persist 30 s (assumption)
    yaw_brake_released_pa: 1.5e+06              # 0.75 x the yaw brake-on pressure
  hydraulics_rate_s: 0.01                       # device block step (numerics)

thermal:                                        # report 4.4
  ambient_temp_k: 298.15                        # 25 degC: rated ambient of the cooling chain (default scenario)
  rate_s: 1.0                                   # thermal blocks step: time constants of minutes
  brake_rate_s: 0.1                             # brake disc step: a stop lasts ~10-30 s
  nacelle:                                      # nacelle interior air, ventilated
    rated_heat_w: 112148.0                      # sum at rated: gearbox 16.5 kW, generator 89.1 kW, HEX leak 3.5 kW, pumps 3.1 kW
    rated_temp_rise_k: 10.0                     # 35 degC at 25 degC outside (design choice, as NREL 5-MW)
    capacity_j_k: 945727.0                      # 8.33 J/(kg K) x NacMass (air + structure; anchor: NREL 5-MW 2 MJ/K)
  gearbox:                                      # eqs 4.38-4.45
    rated_mesh_temp_k: 353.15                   # 80 degC gear mesh (design)
    rated_oil_temp_k: 338.15                    # 65 degC sump = HEX oil inlet (chain)
    rated_housing_temp_k: 323.15                # 50 degC housing (design)
    rated_ssb_temp_k: 345.15                    # 72 degC slow-shaft bearing (design)
    rated_fsb_temp_k: 355.15                    # 82 degC fast-shaft bearing (design)
    rated_oil_in_temp_k: 319.15                 # 46 degC = HEX oil outlet (chain)
    rated_surrounding_temp_k: 308.15            # 35 degC nacelle (chain)
    ssb_to_oil_fraction: 0.6                    # assumption
    ssb_to_housing_fraction: 0.3                # assumption
    fsb_to_oil_fraction: 0.7                    # assumption
    fsb_to_housing_fraction: 0.2                # assumption
    mesh:                                       # gears, steel
      mass_kg: 1939.01                          # 1013.08 kg x (T_lss / MN m)^0.759 (Fingersh 2006 gearbox mass law; anchor NREL 5-MW)
      specific_heat_j_kg_k: 460.0               # steel
    oil:                                        # sump oil
      mass_kg: 295.459                          # rho x 95 s of rated flow (anchor: NREL 5-MW 350 kg)
      specific_heat_j_kg_k: 2000.0              # ISO VG 320 gear oil
    housing:                                    # housing, cast iron
      mass_kg: 16158.4                          # 8442.31 kg x (T_lss / MN m)^0.759 (Fingersh 2006 gearbox mass law; anchor NREL 5-MW)
      specific_heat_j_kg_k: 500.0               # cast iron
    ssb:                                        # slow-shaft bearings
      mass_kg: 646.334                          # 337.692 kg x (T_lss / MN m)^0.759 (Fingersh 2006 gearbox mass law; anchor NREL 5-MW)
      specific_heat_j_kg_k: 460.0               # steel
    fsb:                                        # fast-shaft bearings
      mass_kg: 129.267                          # 67.5385 kg x (T_lss / MN m)^0.759 (Fingersh 2006 gearbox mass law; anchor NREL 5-MW)
      specific_heat_j_kg_k: 460.0               # steel
  generator:                                    # eqs 4.46-4.59
    rated_stator_cu_temp_k: 383.15              # 110 degC, class F at a B rise (design, as NREL 5-MW)
    rated_stator_fe_temp_k: 368.15              # 95 degC, class F at a B rise (design, as NREL 5-MW)
    rated_rotor_cu_temp_k: 393.15               # 120 degC, class F at a B rise (design, as NREL 5-MW)
    rated_rotor_fe_temp_k: 378.15               # 105 degC, class F at a B rise (design, as NREL 5-MW)
    rated_air_out_temp_k: 333.15                # 60 degC air-gap outlet (design)
    rated_housing_temp_k: 328.15                # 55 degC housing (design)
    rated_front_bearing_temp_k: 343.15          # 70 degC (design)
    rated_rear_bearing_temp_k: 343.15           # 70 degC (design)
    rated_water_in_temp_k: 317.336              # = HEX water outlet, eq 3.32 (chain)
    rated_water_out_temp_k: 320.65              # in + jacket 61.15 kW / (rho c phi) (chain)
    rated_surrounding_temp_k: 308.15            # 35 degC nacelle (chain)
    stator_to_air_fraction: 0.15                # assumption: stator Cu loss to the air gap
    front_bearing_to_housing_fraction: 0.5      # assumption
    rear_bearing_to_housing_fraction: 0.5       # assumption
    rotor_section_coupling: 0.05                # assumption
    stator_section_coupling: 0.05               # assumption
    stator_cu:                                  # stator copper, three phases
      mass_kg: 878.709                          # 0.08982 x 6.4737 (P/kW)^0.9223 kg = 9.783 t (Fingersh 2006, high-speed generator); split of NREL 5-MW
      specific_heat_j_kg_k: 385.0               # copper
    stator_fe:                                  # stator iron
      mass_kg: 4100.64                          # 0.4192 x 6.4737 (P/kW)^0.9223 kg = 9.783 t (Fingersh 2006, high-speed generator); split of NREL 5-MW
      specific_heat_j_kg_k: 460.0               # steel
    rotor_cu:                                   # rotor copper
      mass_kg: 527.225                          # 0.05389 x 6.4737 (P/kW)^0.9223 kg = 9.783 t (Fingersh 2006, high-speed generator); split of NREL 5-MW
      specific_heat_j_kg_k: 385.0               # copper
    rotor_fe:                                   # rotor iron
      mass_kg: 2929.03                          # 0.2994 x 6.4737 (P/kW)^0.9223 kg = 9.783 t (Fingersh 2006, high-speed generator); split of NREL 5-MW
      specific_heat_j_kg_k: 460.0               # steel
    air:                                        # air-gap air
      mass_kg: 2.92903                          # 0.0002994 x 6.4737 (P/kW)^0.9223 kg = 9.783 t (Fingersh 2006, high-speed generator); split of NREL 5-MW
      specific_heat_j_kg_k: 1005.0              # air
    water:                                      # jacket water
      mass_kg: 35.1484                          # 0.003593 x 6.4737 (P/kW)^0.9223 kg = 9.783 t (Fingersh 2006, high-speed generator); split of NREL 5-MW
      specific_heat_j_kg_k: 3700.0              # 30 % glycol water
    housing:                                    # housing
      mass_kg: 3514.84                          # 0.3593 x 6.4737 (P/kW)^0.9223 kg = 9.783 t (Fingersh 2006, high-speed generator); split of NREL 5-MW
      specific_heat_j_kg_k: 500.0               # cast iron
    front_bearing:                              # front bearing
      mass_kg: 87.8709                          # 0.008982 x 6.4737 (P/kW)^0.9223 kg = 9.783 t (Fingersh 2006, high-speed generator); split of NREL 5-MW
      specific_heat_j_kg_k: 460.0               # steel
    rear_bearing:                               # rear bearing
      mass_kg: 87.8709                          # 0.008982 x 6.4737 (P/kW)^0.9223 kg = 9.783 t (Fingersh 2006, high-speed generator); split of NREL 5-MW
      specific_heat_j_kg_k: 460.0               # steel
  brake:                                        # eqs 4.60-4.68
    design_max_outer_rise_k: 300.0              # full stop from rated speed at the design torque (assumption)
    design_speed_rad_s: 122.90967               # rated generator speed
    outer_ring:                                 # braking track
      mass_kg: 303.064                          # 5.69e-06 kg/J x stop energy 53.26 MJ (anchor: NREL 5-MW 200 kg for 35.15 MJ)
      specific_heat_j_kg_k: 460.0               # steel
    inner_ring:                                 # disc hub
      mass_kg: 227.298                          # 0.75 x the outer ring (anchor: NREL 5-MW 150 kg)
      specific_heat_j_kg_k: 460.0               # steel
    outer_to_surrounding_fraction: 0.1          # assumption
    inner_to_surrounding_fraction: 0.2          # assumption

sensors:                                        # device sensor models
  seed: 20070601                                # noise seed
  channels:
    - signal: gbx_oil_pressure_pa               # plant signal
      name: meas_gbx_oil_pressure_pa            # measurement signal
      time_constant_s: 0.05                     # pressure transmitter, 50 ms
      quantum: 1000.0                           # 0.01 bar resolution
      noise_std: 500.0                          # transmitter noise
    - signal: gbx_oil_inlet_pressure_pa         # plant signal
      name: meas_gbx_oil_inlet_pressure_pa      # measurement signal
      time_constant_s: 0.05                     # pressure transmitter, 50 ms
      quantum: 1000.0                           # 0.01 bar resolution
      noise_std: 500.0                          # transmitter noise
    - signal: gbx_oil_flow_m3_s                 # plant signal
      name: meas_gbx_oil_flow_m3_s              # measurement signal
      time_constant_s: 0.5                      # flow meter
      quantum: 5.0e-06                          # rated flow / 400, 1-2-5
    - signal: gbx_oil_sump_temp_k               # plant signal
      name: meas_gbx_oil_sump_temp_k            # measurement signal
      time_constant_s: 5.0                      # Pt100 in a thermowell
      sample_period_s: 1.0                      # 1 s scan
      quantum: 0.1                              # 0.1 K resolution
      noise_std: 0.05                           # Pt100 noise
    - signal: gbx_oil_inlet_temp_k              # plant signal
      name: meas_gbx_oil_inlet_temp_k           # measurement signal
      time_constant_s: 5.0                      # Pt100 in a thermowell
      sample_period_s: 1.0                      # 1 s scan
      quantum: 0.1                              # 0.1 K resolution
      noise_std: 0.05                           # Pt100 noise
    - signal: gbx_mesh_temp_k                   # plant signal
      name: meas_gbx_mesh_temp_k                # measurement signal
      time_constant_s: 5.0                      # Pt100 in a thermowell
      sample_period_s: 1.0                      # 1 s scan
      quantum: 0.1                              # 0.1 K resolution
      noise_std: 0.05                           # Pt100 noise
    - signal: gbx_ssb_temp_k                    # plant signal
      name: meas_gbx_ssb_temp_k                 # measurement signal
      time_constant_s: 5.0                      # Pt100 in a thermowell
      sample_period_s: 1.0                      # 1 s scan
      quantum: 0.1                              # 0.1 K resolution
      noise_std: 0.05                           # Pt100 noise
    - signal: gbx_fsb_temp_k                    # plant signal
      name: meas_gbx_fsb_temp_k                 # measurement signal
      time_constant_s: 5.0                      # Pt100 in a thermowell
      sample_period_s: 1.0                      # 1 s scan
      quantum: 0.1                              # 0.1 K resolution
      noise_std: 0.05                           # Pt100 noise
    - signal: gbx_oil_pump_current_a            # plant signal
      name: meas_gbx_oil_pump_current_a         # measurement signal
      time_constant_s: 0.1                      # rms
      quantum: 0.01                             # 0.01 A resolution
    - signal: gen_stator_winding_temp_k         # plant signal
      name: meas_gen_stator_winding_temp_k      # measurement signal
      size: 3                                   # one per element
      time_constant_s: 5.0                      # Pt100 in a thermowell
      sample_period_s: 1.0                      # 1 s scan
      quantum: 0.1                              # 0.1 K resolution
      noise_std: 0.05                           # Pt100 noise
    - signal: gen_front_bearing_temp_k          # plant signal
      name: meas_gen_front_bearing_temp_k       # measurement signal
      time_constant_s: 5.0                      # Pt100 in a thermowell
      sample_period_s: 1.0                      # 1 s scan
      quantum: 0.1                              # 0.1 K resolution
      noise_std: 0.05                           # Pt100 noise
    - signal: gen_rear_bearing_temp_k           # plant signal
      name: meas_gen_rear_bearing_temp_k        # measurement signal
      time_constant_s: 5.0                      # Pt100 in a thermowell
      sample_period_s: 1.0                      # 1 s scan
      quantum: 0.1                              # 0.1 K resolution
      noise_std: 0.05                           # Pt100 noise
    - signal: gen_water_out_temp_k              # plant signal
      name: meas_gen_water_out_temp_k           # measurement signal
      time_constant_s: 5.0                      # Pt100 in a thermowell
      sample_period_s: 1.0                      # 1 s scan
      quantum: 0.1                              # 0.1 K resolution
    - signal: hex_water_out_temp_k              # plant signal
      name: meas_gen_water_in_temp_k            # measurement signal
      time_constant_s: 5.0                      # Pt100 in a thermowell
      sample_period_s: 1.0                      # 1 s scan
      quantum: 0.1                              # 0.1 K resolution
    - signal: gen_water_pressure_pa             # plant signal
      name: meas_gen_water_pressure_pa          # measurement signal
      time_constant_s: 0.05                     # pressure transmitter, 50 ms
      quantum: 1000.0                           # 0.01 bar resolution
      noise_std: 500.0                          # transmitter noise
    - signal: gen_water_flow_m3_s               # plant signal
      name: meas_gen_water_flow_m3_s            # measurement signal
      time_constant_s: 0.5                      # flow meter
      quantum: 1.0e-05                          # rated flow / 400, 1-2-5
    - signal: gen_water_pump_current_a          # plant signal
      name: meas_gen_water_pump_current_a       # measurement signal
      time_constant_s: 0.1                      # current transducer rms
      quantum: 0.01                             # 0.01 A resolution
    - signal: yaw_brake_pressure_pa             # plant signal
      name: meas_yaw_brake_pressure_pa          # measurement signal
      time_constant_s: 0.02                     # hydraulic pressure transmitter
      quantum: 10000.0                          # 0.1 bar resolution
      noise_std: 5000.0                         # transmitter noise
    - signal: yaw_pump_current_a                # plant signal
      name: meas_yaw_pump_current_a             # measurement signal
      time_constant_s: 0.1                      # current transducer rms
      quantum: 0.01                             # 0.01 A resolution
    - signal: yaw_motor_current_a               # plant signal
      name: meas_yaw_motor_current_a            # measurement signal
      size: 3                                   # one per element
      time_constant_s: 0.1                      # current transducer rms
      quantum: 0.01                             # 0.01 A resolution
    - signal: yaw_rate_rad_s                    # plant signal
      name: meas_yaw_rate_rad_s                 # measurement signal
      time_constant_s: 0.1                      # gyro filter
      quantum: 1.0e-05                          # encoder-derived rate resolution
    - signal: hss_brake_pressure_pa             # plant signal
      name: meas_hss_brake_pressure_pa          # measurement signal
      time_constant_s: 0.02                     # hydraulic pressure transmitter
      quantum: 10000.0                          # 0.1 bar resolution
      noise_std: 5000.0                         # transmitter noise
    - signal: hss_brake_applied                 # plant signal
      name: meas_hss_brake_applied              # measurement signal
    - signal: brake_pump_current_a              # plant signal
      name: meas_brake_pump_current_a           # measurement signal
      time_constant_s: 0.1                      # current transducer rms
      quantum: 0.01                             # 0.01 A resolution
    - signal: brake_disc_outer_temp_k           # plant signal
      name: meas_brake_lining_temp_k            # measurement signal
      time_constant_s: 2.0                      # lining thermocouple
      sample_period_s: 0.1                      # 100 ms scan
      quantum: 0.5                              # 0.5 K resolution
    - signal: pitch_motor_current_a             # plant signal
      name: meas_pitch_motor_current_a          # measurement signal
      size: 3                                   # one per element
      time_constant_s: 0.005                    # drive current feedback
      quantum: 0.1                              # 0.1 A resolution
    - signal: nacelle_temp_k                    # plant signal
      name: meas_nacelle_temp_k                 # measurement signal
      time_constant_s: 10.0                     # room sensor
      sample_period_s: 1.0                      # 1 s scan
      quantum: 0.1                              # 0.1 K resolution
    - signal: grid_voltage_pu                   # plant signal
      name: meas_grid_voltage_pu                # measurement signal
      time_constant_s: 0.02                     # one-cycle rms (assumption)
      quantum: 0.001                            # 0.1 % resolution
    - signal: grid_frequency_hz                 # plant signal
      name: meas_grid_frequency_hz              # measurement signal
      time_constant_s: 0.1                      # 5-cycle frequency (assumption)
      quantum: 0.01                             # 10 mHz resolution

electrical:                                     # report 4.5 (wtsim.dynamics.electric.dfig_params)
  core_loss_share: 0.333333                     # IEC 60034-2-1 segregation: iron a third (assumption)
  stray_load_share: 0.333333                    # stray load a third; friction + windage the rest (assumption)
  reduced: false                                # full model: stator and network transients
  substep_full_hz: 5000.0                       # PWM / control rate of a MW converter (2-5 kHz)
  substep_reduced_hz: 1000.0                    # reduced model
  rated_power_w: 2800000.0                      # rated power (VS_RtPwr)
  stator_voltage_v: 690.0                       # 690 V while I_s,rat <= 5 kA, else 3.3 kV (line-to-line rms)
  grid_frequency_hz: 50.0                       # 50 Hz (the report's European grid)
  pole_pairs: 3                                 # 1000 rpm synchronous centres 359 .. 1174 rpm (slip +0.641 .. -0.174)
  rotor_turns_ratio: 3.0                        # rotor / stator (Abad 2011: u = 1/3 stator / rotor)
  stator_resistance_pu: 0.01092                 # Abad 2011 2 MW 690 V machine, per unit (size-independent): 2.6 mOhm
  rotor_resistance_pu: 0.01218                  # Abad 2011 2 MW 690 V machine, per unit (size-independent): 2.9 mOhm referred
  stator_leakage_pu: 0.1148                     # Abad 2011 2 MW 690 V machine, per unit (size-independent): 87 uH
  rotor_leakage_pu: 0.1148                      # Abad 2011 2 MW 690 V machine, per unit (size-independent): 87 uH referred
  magnetizing_pu: 3.299                         # Abad 2011 2 MW 690 V machine, per unit (size-independent): 2.5 mH
  converter_rating_fraction: 0.3333             # report 4.5.2: about 1/3 of the generator
  rsc_current_limit_pu: 1.2                     # of rated stator current, referred (rated needs ~1.0)
  gsc_current_limit_pu: 1.1                     # of converter rated current
  max_modulation_index: 1.0                     # |v_ac| <= m v_dc / sqrt(2)
  filter_inductance_pu: 0.2                     # converter base (Abad: 0.18 pu)
  filter_resistance_pu: 0.005                   # converter base, X/R = 40
  dc_link_voltage_v: 1150.0                     # 1150 V per 690 V of stator voltage (Abad 2011)
  dc_link_energy_time_constant_s: 0.01          # (C v_dc^2 / 2) / converter rating
  transformer_rating_va: 3.08e+06               # 1.1 x rated power
  transformer_hv_voltage_v: 33000.0             # 33 kV collection grid
  transformer_leakage_pu: [0.03, 0.03, 0.03]    # stator, converter, HV winding: 6 % short-circuit impedance per LV winding (IEC 60076-5 class)
  transformer_resistance_pu: [0.003, 0.003, 0.003] # X/R = 10 (distribution transformer class)
  transformer_capacitance_pu: 0.01              # LV1 terminal (report's numerical capacitor)
  cable_length_m: 1000.0                        # 1 km to the grid connection (assumption)
  cable_resistance_ohm_per_m: 0.0001            # 33 kV XLPE 3-core 240 mm^2 (data-sheet class)
  cable_inductance_h_per_m: 3.5e-07             # 33 kV XLPE 240 mm^2
  cable_capacitance_f_per_m: 2.5e-10            # 33 kV XLPE 240 mm^2
  rsc_current_time_constant_s: 0.01             # report eq. 4.108
  torque_loop_time_constant_s: 0.05             # IMC tuning (assumption)
  reactive_loop_time_constant_s: 0.05           # IMC tuning (assumption)
  gsc_current_time_constant_s: 0.002            # IMC tuning (assumption)
  dc_link_bandwidth_rad_s: 50.0                 # 10x below the GSC loop (Petersson 2005)
  stator_reactive_power_setpoint_var: 0.0       # unity power factor
  gsc_reactive_power_setpoint_var: 0.0          # unity power factor
  crowbar_resistance_pu: 0.2                    # stator-referred (Morren & de Haan 2005)
  crowbar_trip_current_pu: 1.8                  # rotor current trip
  crowbar_release_current_pu: 1.0               # release below
  crowbar_min_time_s: 0.1                       # minimum on-time
  crowbar_trip_dc_voltage_pu: 1.3               # of the DC reference
  chopper_on_pu: 1.1                            # of the DC reference
  chopper_off_pu: 1.05                          # of the DC reference
  chopper_power_fraction: 1.0                   # sized to the converter rating

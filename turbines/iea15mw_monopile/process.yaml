# Process file of IEA-15-240-RWT-Monopile.fst, written by `wtsim init` from the deck and its controller's parameter file (IEA-15-240-RWT-Monopile_DISCON.IN).
# Every value says where it came from; edit any of them (the file is read as written).  Units are SI unless the key says otherwise.

name: IEA-15-240-RWT-Monopile                   # the deck's file name

deck: "rosco:Examples/Test_Cases/IEA-15-240-RWT/IEA-15-240-RWT-Monopile/IEA-15-240-RWT-Monopile.fst" # OpenFAST main input file

rotor_performance: "rosco:Examples/Test_Cases/IEA-15-240-RWT/IEA-15-240-RWT/Cp_Ct_Cq.IEA15MW.txt" # DISCON.IN PerfFileName

simulation:
  step_s: 0.01                                  # 100 Hz mechanics and aerodynamics

aero:
  model: bem                                    # report 4.2
  layout: aerodyn_nodes                         # the deck's AeroDyn blade nodes (like for like with OpenFAST)

operation:
  rated_power_w: 15000000.0                     # DISCON.IN VS_RtPwr
  rated_gen_speed_rad_s: 0.79168                # DISCON.IN PC_RefSpd (7.56 rpm)
  min_gen_speed_rad_s: 0.5236                   # DISCON.IN VS_MinOMSpd
  optimal_tsr: 9.0                              # DISCON.IN VS_TSRopt
  cut_in_wind_m_s: 3.0                          # IEC design practice (all three reference turbines); override here
  cut_out_wind_m_s: 25.0                        # IEC design practice (all three reference turbines); override here

generator:
  model: torque_lag                             # reduced converter model (direct drive: the PMSG of a later issue)
  torque_time_constant_s: 0.02                  # converter torque loop, reduced model
  max_torque_n_m: 21765400.0                    # DISCON.IN VS_MaxTq

pitch_actuator:
  natural_frequency_rad_s: 300.0                # report example (eq. 3.75, Fig. 3.44)
  damping_ratio: 0.5                            # report example
  delay_s: 0.0                                  # none
  max_rate_deg_s: 1.99962                       # DISCON.IN PC_MaxRat
  min_angle_deg: 0.0                            # DISCON.IN PC_MinPit
  max_angle_deg: 89.9544                        # DISCON.IN PC_MaxPit

baseline_controller:
  corner_freq_rad_s: 1.0081                     # F_LPFCornerFreq
  pc_kp_s: 30.3631                              # k0 of GK = 1/(1 + theta/theta_K) fitted to PC_GS_KP
  pc_ki: 2.64804                                # PC_GS_KI at its first angle, referred to 0 pitch by GK
  pc_kk_rad: 0.00305649                         # theta_K fitted to PC_GS_KP
  pc_ref_speed_rad_s: 0.79168                   # PC_RefSpd
  pc_min_pitch_rad: 0.0                         # PC_FinePit
  pc_max_pitch_rad: 1.57                        # PC_MaxPit
  pc_max_rate_rad_s: 0.0349                     # PC_MaxRat
  vs_rated_gen_speed_rad_s: 0.780001            # 0.99 VS_RefSpd (DISCON.F90: 1161.963 of 1173.7 rpm)
  vs_rated_power_w: 15664814.74                 # mechanical: VS_RtPwr / GenEff
  vs_max_torque_n_m: 21765400.0                 # VS_MaxTq
  vs_rgn2_k: 38178400.0                         # VS_Rgn2K
  vs_cut_in_speed_rad_s: 0.5236                 # VS_MinOMSpd
  vs_rgn2_speed_rad_s: 0.68068                  # 1.3 VS_MinOMSpd (DISCON.F90: 871 of 670 rpm)
  vs_slip_pc: 10.0                              # DISCON.F90 VS_SlPc
  vs_max_rate_n_m_s: 4500000.0                  # VS_MaxRat
  vs_rgn3_min_pitch_rad: 0.01745                # DISCON.F90 VS_Rgn3MP (1 deg)

supervisor:
  emergency_rate_deg_s: 1.99962                 # the actuator's rate (DISCON.IN PC_MaxRat)
  normal_stop_rate_deg_s: 0.999811              # half the actuator's rate
  startup_rate_deg_s: 0.499906                  # a quarter of the actuator's rate

shaft_brake:
  full_torque_n_m: 1.29098e+07                  # 0.652 x rated HSS torque (the deck gives none; NREL 5-MW HSSBrTqF / VS_RtTq)
  deploy_time_s: 0.6                            # 0.6 s: the deck gives none (NREL 5-MW HSSBrDT)

rosco:
  library: "rosco:rosco/lib/libdiscon.so"       # ServoDyn DLL_FileName 'DISCON_LIB_PATH' is not a file: the installed ROSCO
  param_file: "rosco:Examples/Test_Cases/IEA-15-240-RWT/IEA-15-240-RWT-Monopile/IEA-15-240-RWT-Monopile_DISCON.IN" # ServoDyn DLL_InFile

devices:                                        # report ch. 3 (wtsim.devices.params)
  supply:                                       # auxiliary supply
    voltage_v: 400.0                            # 400 V auxiliary supply
    frequency_hz: 50.0                          # 50 Hz
  generator:                                    # eqs 3.37-3.39
    rated_mech_power_w: 1.56648e+07             # P / GenEff: rated torque VS_RtTq x rated speed
    rated_elec_power_w: 15000000.0              # rated power (VS_RtPwr)
    rated_speed_rad_s: 0.79168                  # rated generator speed (PC_RefSpd)
    rated_efficiency: 0.95756                   # GenEff x GBoxEff / eta_gbx: the generator's own share
    stator_voltage_v: 3300.0                    # 690 V while I_s,rat <= 5 kA, else 3.3 kV (assumption)
    stator_cos_phi: 0.95                        # assumption
    stator_resistance_ohm: 0.0174239            # stator Cu = 0.6 x rated loss at I_s = 2762 A (assumption, permanent-magnet rotor)
    rotor_resistance_ohm: 0.00907493            # rotor Cu = 0.05 x rated loss at I_r = 1105 A (assumption, permanent-magnet rotor)
    rotor_stator_current_ratio: 0.4             # assumption (turns ratio ~ 1:2.5)
    front_bearing_fraction: 0.15                # of the rated mechanical loss (assumption)
    rear_bearing_fraction: 0.15                 # of the rated mechanical loss (assumption)
  generator_cooling:                            # eqs 3.40-3.50
    motor:                                      # 5.5 kW 4-pole, 400 V
      rated_power_w: 5500.0                     # first IEC 60072-1 rating >= 1.2 x pump shaft power 3.62 kW (eq 3.12)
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
    pump:                                       # 477.3 l/min at 2.5 bar
      rated_pressure_pa: 250000.0               # 2.5 bar glycol water circuit (class value)
      rated_flow_m3_s: 0.00795464               # jacket 290.8 kW at a 9.5 K circuit rise (anchor: NREL 5-MW 300 l/min)
      max_flow_m3_s: 0.0127274                  # 1.6 x rated flow (virtual zero-pressure point, class value, NREL 5-MW)
      drive_efficiency: 0.55                    # eta_drv incl. viscous friction (class value, NREL 5-MW)
    circuit:                                    # eqs 3.22-3.25
      tau_s: 2.0                                # pressure holder: large capacity, report
      pre_pressure_pa: 50000.0                  # 0.5 bar pre-pressure of the holder (assumption)
      pipe_inertia_kg_m2: 0.0104416             # impeller + coupling: 0.5 x motor rotor inertia (anchor: NREL 5-MW)
    hex_resistance_fraction: 0.0                # no gearbox HEX in the loop (direct drive)
    radiator_resistance_fraction: 0.3           # assumption: share of R_sys,rat
    water:                                      # 30 % glycol water
      density_kg_m3: 1040.0                     # 30 % glycol water, data sheet
      specific_heat_j_kg_k: 3700.0              # 30 % glycol water, data sheet
    radiator:                                   # eqs 3.45-3.50
      rated_in_temp_k: 320.65                   # = generator water outlet at rated (chain)
      rated_out_temp_k: 311.15                  # 38 degC (chain)
      rated_ambient_temp_k: 298.15              # 25 degC rated ambient (chain)
      rated_roof_wind_m_s: 8.488                # roof factor 0.8 x rated wind
      still_air_fraction: 0.25                  # assumption: radiation + natural convection share
      roof_wind_factor: 0.8                     # nacelle-roof speed-up below the rotor (assumption)
      water_volume_m3: 0.0951849                # 3.27e-4 m^3/kW x 290.8 kW (anchor: NREL 5-MW 60 l)
    motor_substeps: 4                           # motor speed substeps (numerics)
  yaw:                                          # eqs 3.51-3.61
    pump_motor:                                 # 4 kW 4-pole, 400 V
      rated_power_w: 4000.0                     # first IEC 60072-1 rating >= 1.2 x pump shaft power 3.19 kW (eq 3.12)
      rated_voltage_v: 400.0                    # auxiliary supply 400 V
      rated_frequency_hz: 50.0                  # auxiliary supply 50 Hz
      rated_speed_rad_s: 151.712                # 1449 rpm: slip 0.0595 (P/kW)^-0.40 (IE3 4-pole catalogue law)
      rated_current_a: 7.96924                  # P / (sqrt 3 U eta cos phi), IE3 4-pole eta = 0.886 (IEC 60034-30-1)
      rated_cos_phi: 0.817691                   # IE3 4-pole catalogue law: 0.762 + 0.0925 log10(P/kW), <= 0.87
      pole_pairs: 2                             # 4-pole winding
      breakdown_torque_ratio: 2.97093           # IE3 4-pole catalogue law: 2.70 + 0.45 log10(P/kW)
      starting_torque_ratio: 2.30969            # IE3 4-pole catalogue law: 2.40 - 0.15 log10(P/kW)
      starting_current_ratio: 6.90412           # IE3 4-pole catalogue law: 5.7 + 2.0 log10(P/kW)
      rotor_inertia_kg_m2: 0.0142507            # IE3 4-pole catalogue law: 2.7e-3 kg m^2 (P/kW)^1.2
    pump:                                       # 8.968 l/min at 160 bar
      rated_pressure_pa: 1.6e+07                # 160 bar brake hydraulics (class value)
      rated_flow_m3_s: 0.000149467              # 1.89e-12 m^3/s per N x lining force 79.1 MN (cylinder volume; anchor: NREL 5-MW 2.5 l/min for 22 MN)
      max_flow_m3_s: 0.000193709                # 1.296 x rated flow (virtual zero-pressure point, class value, NREL 5-MW)
      drive_efficiency: 0.75                    # eta_drv incl. viscous friction (class value, NREL 5-MW)
    hydraulics:                                 # eqs 3.63-3.67
      rated_check_valve_drop_pa: 1.0e+06        # 10 bar at rated flow (valve class)
      check_valve_opening_pa: 100000.0          # 1 bar cracking pressure (valve class)
      pump_leakage_m3_s: 2.98934e-06            # 0.02 x pump flow (data-sheet class; anchor: NREL 5-MW yaw hydraulics)
      system_leakage_m3_s: 1.19574e-06          # 0.008 x pump flow (data-sheet class; anchor: NREL 5-MW yaw hydraulics)
      relief_rated_flow_m3_s: 0.00017936        # 1.2 x pump flow (anchor: NREL 5-MW yaw hydraulics)
      relief_max_flow_m3_s: 0.000298934         # 2 x pump flow (anchor: NREL 5-MW yaw hydraulics)
      relief_switch_pa: 1.9e+07                 # 190 bar, above the 160 bar pump rating (valve class)
      relief_hysteresis_pa: 500000.0            # 5 bar (valve class)
      check_valve_max_flow_m3_s: 0.000298934    # 2 x pump flow (anchor: NREL 5-MW yaw hydraulics)
      tau_pump_side_s: 1.0                      # tau_p, report: pump side small
      tau_system_side_s: 600.0                  # tau_s, accumulator: report > 10 tau_p
      control_valve_switch_time_s: 0.2          # solenoid valve class (anchor: NREL 5-MW yaw hydraulics)
      control_valve_max_flow_m3_s: 0.00123734   # 1.05 x the flow of a 2 s release from 195 bar (eq 3.56)
    brake:                                      # eqs 3.60-3.61
      design_torque_n_m: 9.05242e+07            # 1.5 x M_ext = 1.5 x 0.2 x T_rat x R (2500 kN thrust; anchor: NREL 5-MW 15 MN m)
      design_pressure_pa: 1.5e+07               # rated system pressure: pump 160 bar - check valve 10 bar
      brake_on_pressure_pa: 2.0e+06             # linings touch at 20 bar (assumption)
      friction_coefficient: 0.4                 # organic linings (class value)
      ring_radius_m: 2.86                       # 0.44 x tower-top diameter 6.5 m (AeroDyn TwrDiam)
      release_time_s: 2.0                       # assumption
    drives:                                     # eq 3.59
      motor:                                    # 11 kW 4-pole, 400 V
        rated_power_w: 11000.0                  # first IEC 60072-1 rating >= M_ext/16 x yaw rate / (3 x 0.85) = 7.74 kW
        rated_voltage_v: 400.0                  # auxiliary supply 400 V
        rated_frequency_hz: 50.0                # auxiliary supply 50 Hz
        rated_speed_rad_s: 153.498              # 1466 rpm: slip 0.0595 (P/kW)^-0.40 (IE3 4-pole catalogue law)
        rated_current_a: 20.2382                # P / (sqrt 3 U eta cos phi), IE3 4-pole eta = 0.914 (IEC 60034-30-1)
        rated_cos_phi: 0.858329                 # IE3 4-pole catalogue law: 0.762 + 0.0925 log10(P/kW), <= 0.87
        pole_pairs: 2                           # 4-pole winding
        breakdown_torque_ratio: 3.16863         # IE3 4-pole catalogue law: 2.70 + 0.45 log10(P/kW)
        starting_torque_ratio: 2.24379          # IE3 4-pole catalogue law: 2.40 - 0.15 log10(P/kW)
        starting_current_ratio: 7.5             # IE3 4-pole catalogue law: 5.7 + 2.0 log10(P/kW)
        rotor_inertia_kg_m2: 0.0479772          # IE3 4-pole catalogue law: 2.7e-3 kg m^2 (P/kW)^1.2
      n_motors: 3                               # three drives (the yaw block's three motor-fault inputs)
      gear_ratio: 29316.0                       # rated motor speed / yaw rate 0.3 deg/s (blade tips at 0.55 m/s, within 0.3 .. 0.5 deg/s)
      gear_efficiency: 0.85                     # planetary yaw gear + pinion (class value)
      viscous_loss_fraction: 0.02               # assumption
    nacelle_inertia_kg_m2: 32929058.0           # ElastoDyn NacYIner
    bearing_friction_n_m: 876844.0              # 0.034 x tower-top weight (919.5 t) x ring radius (anchor: NREL 5-MW 0.2 MN m)
    friction:                                   # report 3.1.3
      stick_factor: 1.2                         # stick / Coulomb (assumption)
      speed_quantum_rad_s: 6.02139e-05          # 1.15 % of the yaw rate (numerics)
    vane_time_constant_s: 10.0                  # wind-vane low pass (assumption)
    initial_yaw_rad: 0.0                        # aligned
    substeps: 4                                 # hydraulics and mechanics substeps (numerics)
  hss_brake:                                    # eqs 3.62-3.71
    pump_motor:                                 # 45 kW 4-pole, 400 V
      rated_power_w: 45000.0                    # first IEC 60072-1 rating >= 1.2 x pump shaft power 31.7 kW (eq 3.12)
      rated_voltage_v: 400.0                    # auxiliary supply 400 V
      rated_frequency_hz: 50.0                  # auxiliary supply 50 Hz
      rated_speed_rad_s: 155.041                # 1481 rpm: slip 0.0595 (P/kW)^-0.40 (IE3 4-pole catalogue law)
      rated_current_a: 79.2541                  # P / (sqrt 3 U eta cos phi), IE3 4-pole eta = 0.942 (IEC 60034-30-1)
      rated_cos_phi: 0.87                       # IE3 4-pole catalogue law: 0.762 + 0.0925 log10(P/kW), <= 0.87
      pole_pairs: 2                             # 4-pole winding
      breakdown_torque_ratio: 3.2               # IE3 4-pole catalogue law: 2.70 + 0.45 log10(P/kW)
      starting_torque_ratio: 2.15202            # IE3 4-pole catalogue law: 2.40 - 0.15 log10(P/kW)
      starting_current_ratio: 7.5               # IE3 4-pole catalogue law: 5.7 + 2.0 log10(P/kW)
      rotor_inertia_kg_m2: 0.260147             # IE3 4-pole catalogue law: 2.7e-3 kg m^2 (P/kW)^1.2
    pump:                                       # 89.28 l/min at 160 bar
      rated_pressure_pa: 1.6e+07                # 160 bar brake hydraulics (class value)
      rated_flow_m3_s: 0.00148792               # 1.24e-10 m^3/s per N x spring force 1.195e+04 kN (cylinder volume; anchor: NREL 5-MW 1.5 l/min for 0.2 MN)
      max_flow_m3_s: 0.00190454                 # 1.28 x rated flow (virtual zero-pressure point, class value, NREL 5-MW)
      drive_efficiency: 0.75                    # eta_drv incl. viscous friction (class value, NREL 5-MW)
    hydraulics:                                 # eqs 3.63-3.67
      rated_check_valve_drop_pa: 1.0e+06        # 10 bar at rated flow (valve class)
      check_valve_opening_pa: 100000.0          # 1 bar cracking pressure (valve class)
      pump_leakage_m3_s: 2.97584e-05            # 0.02 x pump flow (data-sheet class; anchor: NREL 5-MW brake hydraulics)
      system_leakage_m3_s: 9.91947e-06          # 0.006667 x pump flow (data-sheet class; anchor: NREL 5-MW brake hydraulics)
      relief_rated_flow_m3_s: 0.00297584        # 2 x pump flow (anchor: NREL 5-MW brake hydraulics)
      relief_max_flow_m3_s: 0.00297584          # 2 x pump flow (anchor: NREL 5-MW brake hydraulics)
      relief_switch_pa: 1.9e+07                 # 190 bar, above the 160 bar pump rating (valve class)
      relief_hysteresis_pa: 500000.0            # 5 bar (valve class)
      check_valve_max_flow_m3_s: 0.00297584     # 2 x pump flow (anchor: NREL 5-MW brake hydraulics)
      tau_pump_side_s: 1.0                      # tau_p, report: pump side small
      tau_system_side_s: 600.0                  # tau_s, accumulator: report > 10 tau_p
      control_valve_switch_time_s: 0.1          # solenoid valve class (anchor: NREL 5-MW brake hydraulics)
      control_valve_max_flow_m3_s: 0.0595123    # 1.05 x the flow of a 0.6 s apply from 195 bar (eq 3.67)
    design_torque_n_m: 1.29098e+07              # 0.652 x rated HSS torque (the deck gives none; NREL 5-MW HSSBrTqF / VS_RtTq)
    brake_on_pressure_pa: 1.0e+07               # braking starts below 100 bar (assumption)
    friction_coefficient: 0.4                   # sintered linings (class value)
    disc_radius_m: 2.70016                      # 0.35 m x (T / 28 116 N m)^(1/3) (similarity; anchor NREL 5-MW)
    apply_time_s: 0.6                           # 0.6 s: the deck gives none (NREL 5-MW HSSBrDT)
    friction:                                   # report 3.1.3
      stick_factor: 1.2                         # stick / Coulomb (assumption)
      speed_quantum_rad_s: 6.44116e-05          # 8.1e-5 x rated generator speed (numerics)
    hss_inertia_kg_m2: 3.52636e+08              # GenIner + rotor inertia / GBRatio^2
    substeps: 4                                 # hydraulics and mechanics substeps (numerics)
  pitch_servo:                                  # eqs 3.72-3.76
    mode: full                                  # full PI speed servo with bearing friction
    gear_ratio: 6001.13                         # 2000 rpm motor top speed / pitch rate 2 deg/s
    motor_inertia_kg_m2: 0.0992024              # 0.05 kg m^2 x (T_peak / 400 N m)^(5/3) (similarity; anchor NREL 5-MW)
    blade_pitch_inertia_kg_m2: 70845.3          # 7.1e-5 x blade mass x R^2 (anchor: NREL 5-MW 5000 kg m^2)
    torque_constant_n_m_a: 2.0                  # PM servo on a fixed DC bus (class value, NREL 5-MW)
    max_current_a: 301.69                       # peak motor torque 603.4 N m / K_t; peak = 6 % of M_bend at the blade
    natural_frequency_rad_s: 300.0              # report example (Fig. 3.44)
    damping_ratio: 0.5                          # report example (Fig. 3.44)
    position_gain_1_s: 20.0                     # outer angle loop (assumption)
    max_rate_rad_s: 0.0349                      # DISCON PC_MaxRat
    bearing_friction_coefficient: 0.015         # report: 1-2 % of the bending moment
    friction:                                   # report 3.1.3
      stick_factor: 1.2                         # stick / Coulomb (assumption)
      speed_quantum_rad_s: 0.05                 # motor speed quantum (numerics)
    min_angle_rad: -0.0872665                   # PC_MinPit - 5 deg (end stop margin)
    max_angle_rad: 1.57                         # PC_MaxPit (feather stop)
    delay_s: 0.0                                # no servo delay (report: 0.005 ms effective)
    min_speed_setpoint_rad_s: 0.00174533        # 0.1 deg/s (report)
    rated_bending_moment_n_m: 6.03495e+07       # T_rat / B x 0.6 R (2500 kN thrust)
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
    rated_heat_w: 213192.0                      # sum at rated: generator 211.1 kW, pumps 2.0 kW
    rated_temp_rise_k: 10.0                     # 35 degC at 25 degC outside (design choice, as NREL 5-MW)
    capacity_j_k: 5.37381e+06                   # 8.33 J/(kg K) x NacMass (air + structure; anchor: NREL 5-MW 2 MJ/K)
  generator:                                    # eqs 4.46-4.59
    rated_stator_cu_temp_k: 383.15              # 110 degC, class F at a B rise (design, as NREL 5-MW)
    rated_stator_fe_temp_k: 368.15              # 95 degC, class F at a B rise (design, as NREL 5-MW)
    rated_rotor_cu_temp_k: 393.15               # 120 degC, class F at a B rise (design, as NREL 5-MW)
    rated_rotor_fe_temp_k: 378.15               # 105 degC, class F at a B rise (design, as NREL 5-MW)
    rated_air_out_temp_k: 333.15                # 60 degC air-gap outlet (design)
    rated_housing_temp_k: 328.15                # 55 degC housing (design)
    rated_front_bearing_temp_k: 343.15          # 70 degC (design)
    rated_rear_bearing_temp_k: 343.15           # 70 degC (design)
    rated_water_in_temp_k: 311.15               # = radiator outlet (no gearbox HEX)
    rated_water_out_temp_k: 320.65              # in + jacket 290.8 kW / (rho c phi) (chain)
    rated_surrounding_temp_k: 308.15            # 35 degC nacelle (chain)
    stator_to_air_fraction: 0.15                # assumption: stator Cu loss to the air gap
    front_bearing_to_housing_fraction: 0.5      # assumption
    rear_bearing_to_housing_fraction: 0.5       # assumption
    rotor_section_coupling: 0.05                # assumption
    stator_section_coupling: 0.05               # assumption
    stator_cu:                                  # stator copper, three phases
      mass_kg: 66967.7                          # 0.08982 x 37.68 kg/(kN m) x T_rat = 745.6 t (Fingersh 2006, direct drive); split of NREL 5-MW
      specific_heat_j_kg_k: 385.0               # copper
    stator_fe:                                  # stator iron
      mass_kg: 312515.0                         # 0.4192 x 37.68 kg/(kN m) x T_rat = 745.6 t (Fingersh 2006, direct drive); split of NREL 5-MW
      specific_heat_j_kg_k: 460.0               # steel
    rotor_cu:                                   # rotor magnets
      mass_kg: 40180.6                          # 0.05389 x 37.68 kg/(kN m) x T_rat = 745.6 t (Fingersh 2006, direct drive); split of NREL 5-MW
      specific_heat_j_kg_k: 385.0               # copper
    rotor_fe:                                   # rotor iron
      mass_kg: 223226.0                         # 0.2994 x 37.68 kg/(kN m) x T_rat = 745.6 t (Fingersh 2006, direct drive); split of NREL 5-MW
      specific_heat_j_kg_k: 460.0               # steel
    air:                                        # air-gap air
      mass_kg: 223.226                          # 0.0002994 x 37.68 kg/(kN m) x T_rat = 745.6 t (Fingersh 2006, direct drive); split of NREL 5-MW
      specific_heat_j_kg_k: 1005.0              # air
    water:                                      # jacket water
      mass_kg: 2678.71                          # 0.003593 x 37.68 kg/(kN m) x T_rat = 745.6 t (Fingersh 2006, direct drive); split of NREL 5-MW
      specific_heat_j_kg_k: 3700.0              # 30 % glycol water
    housing:                                    # housing
      mass_kg: 267871.0                         # 0.3593 x 37.68 kg/(kN m) x T_rat = 745.6 t (Fingersh 2006, direct drive); split of NREL 5-MW
      specific_heat_j_kg_k: 500.0               # cast iron
    front_bearing:                              # front bearing
      mass_kg: 6696.77                          # 0.008982 x 37.68 kg/(kN m) x T_rat = 745.6 t (Fingersh 2006, direct drive); split of NREL 5-MW
      specific_heat_j_kg_k: 460.0               # steel
    rear_bearing:                               # rear bearing
      mass_kg: 6696.77                          # 0.008982 x 37.68 kg/(kN m) x T_rat = 745.6 t (Fingersh 2006, direct drive); split of NREL 5-MW
      specific_heat_j_kg_k: 460.0               # steel
  brake:                                        # eqs 4.60-4.68
    design_max_outer_rise_k: 300.0              # full stop from rated speed at the design torque (assumption)
    design_speed_rad_s: 0.79168                 # rated generator speed
    outer_ring:                                 # braking track
      mass_kg: 628.793                          # 5.69e-06 kg/J x stop energy 110.5 MJ (anchor: NREL 5-MW 200 kg for 35.15 MJ)
      specific_heat_j_kg_k: 460.0               # steel
    inner_ring:                                 # disc hub
      mass_kg: 471.595                          # 0.75 x the outer ring (anchor: NREL 5-MW 150 kg)
      specific_heat_j_kg_k: 460.0               # steel
    outer_to_surrounding_fraction: 0.1          # assumption
    inner_to_surrounding_fraction: 0.2          # assumption

sensors:                                        # device sensor models
  seed: 20070601                                # noise seed
  channels:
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
    - signal: radiator_out_temp_k               # plant signal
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

kind: monopile                                  # SubDyn + HydroDyn (CompSub = 1)

structure:
  model: linear                                 # the waves act through the flexible structure

substructure:
  water_depth_m: 30.0                           # OpenFAST WtrDpth
  tower_base_elevation_m: 15.0                  # ElastoDyn TowerBsHt
  pile_diameter_m: 10.0                         # SubDyn XsecD, length-weighted
  pile_wall_thickness_m: 0.0477432              # SubDyn XsecT, length-weighted (uniform pile, reduced)
  pile_density_kg_m3: 7800.0                    # SubDyn MatDens
  pile_youngs_modulus_pa: 2.0e+11               # SubDyn YoungE
  drag_coefficient: 1.0                         # HydroDyn SimplCd
  inertia_coefficient: 2.0                      # 1 + HydroDyn SimplCa

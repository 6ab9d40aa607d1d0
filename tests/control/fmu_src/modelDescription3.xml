<?xml version="1.0" encoding="UTF-8"?>
<!-- The baseline control law of wtsim (baseline_law.h) as an FMI 3.0 co-simulation FMU: the
     variables of modelDescription2.xml (the FMI 2.0 one) as Float64. -->
<fmiModelDescription fmiVersion="3.0" modelName="wtsim_baseline" instantiationToken="{6f3b2a52-wtsim-baseline-fmi3}"
    description="NREL 5-MW baseline torque and collective-pitch controller (Jonkman et al. 2009, ch. 7)"
    generationTool="wtsim test suite" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="wtsim_baseline" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false"/>
  <DefaultExperiment startTime="0.0" stepSize="0.02"/>
  <ModelVariables>
    <Float64 name="time" valueReference="999" causality="independent" variability="continuous"/>
    <Float64 name="corner_freq_rad_s" valueReference="0" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.corner_freq_rad_s" start="1.570796"/>
    <Float64 name="pc_kp_s" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.pc_kp_s" start="1.0"/>
    <Float64 name="pc_ki" valueReference="2" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.pc_ki" start="1.0"/>
    <Float64 name="pc_kk_rad" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.pc_kk_rad" start="1.0"/>
    <Float64 name="pc_ref_speed_rad_s" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.pc_ref_speed_rad_s" start="1.0"/>
    <Float64 name="pc_min_pitch_rad" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.pc_min_pitch_rad" start="0.0"/>
    <Float64 name="pc_max_pitch_rad" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.pc_max_pitch_rad" start="1.570796"/>
    <Float64 name="pc_max_rate_rad_s" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.pc_max_rate_rad_s" start="0.1"/>
    <Float64 name="vs_rated_gen_speed_rad_s" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.vs_rated_gen_speed_rad_s" start="1.0"/>
    <Float64 name="vs_rated_power_w" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.vs_rated_power_w" start="1.0"/>
    <Float64 name="vs_max_torque_n_m" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.vs_max_torque_n_m" start="1.0"/>
    <Float64 name="vs_rgn2_k" valueReference="11" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.vs_rgn2_k" start="1.0"/>
    <Float64 name="vs_cut_in_speed_rad_s" valueReference="12" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.vs_cut_in_speed_rad_s" start="0.5"/>
    <Float64 name="vs_rgn2_speed_rad_s" valueReference="13" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.vs_rgn2_speed_rad_s" start="0.75"/>
    <Float64 name="vs_slip_pc" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.vs_slip_pc" start="10.0"/>
    <Float64 name="vs_max_rate_n_m_s" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.vs_max_rate_n_m_s" start="1.0"/>
    <Float64 name="vs_rgn3_min_pitch_rad" valueReference="16" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.vs_rgn3_min_pitch_rad" start="0.01745"/>
    <Float64 name="fail_at_s" valueReference="17" causality="parameter" variability="fixed" initial="exact" description="fail every step from this time on (test of a failing FMU); 0: never" start="0.0"/>
    <Float64 name="meas_gen_speed_rad_s" valueReference="100" causality="input" variability="continuous" start="0.0"/>
    <Float64 name="meas_blade_pitch_rad[1]" valueReference="101" causality="input" variability="continuous" start="0.0"/>
    <Float64 name="meas_blade_pitch_rad[2]" valueReference="102" causality="input" variability="continuous" start="0.0"/>
    <Float64 name="meas_blade_pitch_rad[3]" valueReference="103" causality="input" variability="continuous" start="0.0"/>
    <Float64 name="meas_gen_torque_n_m" valueReference="104" causality="input" variability="continuous" start="0.0"/>
    <Float64 name="GenTq" valueReference="200" causality="output" variability="discrete" initial="exact" start="0.0"/>
    <Float64 name="pitch_demand_rad[1]" valueReference="201" causality="output" variability="discrete" initial="exact" start="0.0"/>
    <Float64 name="pitch_demand_rad[2]" valueReference="202" causality="output" variability="discrete" initial="exact" start="0.0"/>
    <Float64 name="pitch_demand_rad[3]" valueReference="203" causality="output" variability="discrete" initial="exact" start="0.0"/>
    <Float64 name="yaw_rate_demand_rad_s" valueReference="204" causality="output" variability="discrete" initial="exact" start="0.0"/>
    <Float64 name="gen_contactor" valueReference="205" causality="output" variability="discrete" initial="exact" start="1.0"/>
    <Float64 name="shaft_brake" valueReference="206" causality="output" variability="discrete" initial="exact" start="0.0"/>
    <Float64 name="fail_fatal" valueReference="18" causality="parameter" variability="fixed" initial="exact" description="the failure from fail_at_s on is fmi3Fatal, not fmi3Error (test of a failing FMU); 0: error" start="0.0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="200"/>
    <Output valueReference="201"/>
    <Output valueReference="202"/>
    <Output valueReference="203"/>
    <Output valueReference="204"/>
    <Output valueReference="205"/>
    <Output valueReference="206"/>
  </ModelStructure>
</fmiModelDescription>

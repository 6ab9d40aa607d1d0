<?xml version="1.0" encoding="UTF-8"?>
<!-- The baseline control law of wtsim (baseline_law.h) as an FMI 2.0 co-simulation FMU:
     parameters named as wtsim's BaselineParams, inputs and outputs named as wtsim's controller
     I/O map (the defaults of src/wtsim/control/fmu.py), except the torque demand "GenTq". -->
<fmiModelDescription fmiVersion="2.0" modelName="wtsim_baseline" guid="{6f3b2a52-wtsim-baseline-fmi2}"
    description="NREL 5-MW baseline torque and collective-pitch controller (Jonkman et al. 2009, ch. 7)"
    generationTool="wtsim test suite" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="wtsim_baseline" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <DefaultExperiment startTime="0.0" stepSize="0.02"/>
  <ModelVariables>
    <ScalarVariable name="corner_freq_rad_s" valueReference="0" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.corner_freq_rad_s">
      <Real start="1.570796"/>
    </ScalarVariable>
    <ScalarVariable name="pc_kp_s" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.pc_kp_s">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="pc_ki" valueReference="2" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.pc_ki">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="pc_kk_rad" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.pc_kk_rad">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="pc_ref_speed_rad_s" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.pc_ref_speed_rad_s">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="pc_min_pitch_rad" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.pc_min_pitch_rad">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="pc_max_pitch_rad" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.pc_max_pitch_rad">
      <Real start="1.570796"/>
    </ScalarVariable>
    <ScalarVariable name="pc_max_rate_rad_s" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.pc_max_rate_rad_s">
      <Real start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="vs_rated_gen_speed_rad_s" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.vs_rated_gen_speed_rad_s">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="vs_rated_power_w" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.vs_rated_power_w">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="vs_max_torque_n_m" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.vs_max_torque_n_m">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="vs_rgn2_k" valueReference="11" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.vs_rgn2_k">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="vs_cut_in_speed_rad_s" valueReference="12" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.vs_cut_in_speed_rad_s">
      <Real start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="vs_rgn2_speed_rad_s" valueReference="13" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.vs_rgn2_speed_rad_s">
      <Real start="0.75"/>
    </ScalarVariable>
    <ScalarVariable name="vs_slip_pc" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.vs_slip_pc">
      <Real start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="vs_max_rate_n_m_s" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.vs_max_rate_n_m_s">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="vs_rgn3_min_pitch_rad" valueReference="16" causality="parameter" variability="fixed" initial="exact" description="BaselineParams.vs_rgn3_min_pitch_rad">
      <Real start="0.01745"/>
    </ScalarVariable>
    <ScalarVariable name="fail_at_s" valueReference="17" causality="parameter" variability="fixed" initial="exact" description="fail every step from this time on (test of a failing FMU); 0: never">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="meas_gen_speed_rad_s" valueReference="100" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="meas_blade_pitch_rad[1]" valueReference="101" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="meas_blade_pitch_rad[2]" valueReference="102" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="meas_blade_pitch_rad[3]" valueReference="103" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="meas_gen_torque_n_m" valueReference="104" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="GenTq" valueReference="200" causality="output" variability="discrete" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="pitch_demand_rad[1]" valueReference="201" causality="output" variability="discrete" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="pitch_demand_rad[2]" valueReference="202" causality="output" variability="discrete" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="pitch_demand_rad[3]" valueReference="203" causality="output" variability="discrete" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="yaw_rate_demand_rad_s" valueReference="204" causality="output" variability="discrete" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gen_contactor" valueReference="205" causality="output" variability="discrete" initial="exact">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="shaft_brake" valueReference="206" causality="output" variability="discrete" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fail_fatal" valueReference="18" causality="parameter" variability="fixed" initial="exact" description="the failure from fail_at_s on is fmi2Fatal, not fmi2Error (test of a failing FMU); 0: error">
      <Real start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>

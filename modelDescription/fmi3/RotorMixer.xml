<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="RotorMixer"
  instantiationToken="{6d4efd3b-b1d3-324d-36f0-5ce89e38515e}"
  description="Rotor mixer (beyond the paper): four rotors in an X layout with thrust limits and a first-order motor lag, between controller and plant"
  generationTool="quadtool-fmu fmi2-export 0.1.0"
  version="1.0.0"
  copyright="Copyright (c) the quadtool-fmu developers"
  license="MIT OR Apache-2.0; texts in documentation/licenses/"
  variableNamingConvention="structured">
  <CoSimulation
    modelIdentifier="RotorMixer"
    canBeInstantiatedOnlyOncePerProcess="false"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"
    providesDirectionalDerivatives="false"
    providesAdjointDerivatives="false"
    providesPerElementDependencies="false"
    canHandleVariableCommunicationStepSize="true"
    maxOutputDerivativeOrder="0"
    providesIntermediateUpdate="false"
    mightReturnEarlyFromDoStep="false"
    canReturnEarlyAfterIntermediateUpdate="false"
    hasEventMode="false"
    providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, steps that end early, state save and restore"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi3Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi3Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi3Error (always logged)"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi3Fatal (always logged)"/>
    <Category name="logAll" description="Every FMI call with its arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="arm_length" valueReference="1" description="Distance l of each rotor from the centre of mass; rotor i at l (cos psi_i, sin psi_i, 0) in {B}, psi_i = 45, 135, 225, 315 deg" causality="parameter" variability="fixed" unit="m" min="0" start="0.2"/>
    <Float64 name="yaw_coefficient" valueReference="2" description="Drag torque per unit thrust c_tau: rotor i turns the body about D with s_i c_tau f_i, s = (+1, -1, +1, -1)" causality="parameter" variability="fixed" unit="m" min="0" start="0.016"/>
    <Float64 name="f_min" valueReference="3" description="Least thrust of one rotor (below 0: rotors that pull too, accepted with a warning)" causality="parameter" variability="fixed" unit="N" start="0"/>
    <Float64 name="f_max" valueReference="4" description="Greatest thrust of one rotor, above f_min" causality="parameter" variability="fixed" unit="N" start="6"/>
    <Float64 name="motor_time_constant" valueReference="5" description="Motor time constant T_m of the first-order lag f(t+h) = f_c + (f(t) - f_c) exp(-h/T_m); 0: the rotors follow at once" causality="parameter" variability="fixed" unit="s" min="0" start="0.02"/>
    <Float64 name="lambda_d" valueReference="6" description="Commanded thrust, along -D of {B}" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="tau_d" valueReference="7" description="Commanded torque, in {B}" causality="input" variability="continuous" unit="N.m" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="lambda" valueReference="8" description="Thrust the rotors deliver, sum of f_rotor" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="tau" valueReference="9" description="Torque the rotors deliver (M f), in {B}" causality="output" variability="continuous" initial="calculated" unit="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="f_rotor" valueReference="10" description="Thrust of each rotor" causality="output" variability="continuous" initial="calculated" unit="N">
      <Dimension start="4"/>
    </Float64>
    <Boolean name="saturated" valueReference="11" description="True when the allocation of the current command had to give part of it up (yaw, roll/pitch, thrust)" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="give_up" valueReference="12" description="Stage of the give-up order the allocation of the current command reached: 0 nothing, 1 part of the yaw torque, 2 all yaw and part of roll/pitch, 3 all torque and the thrust clamped" causality="output" variability="discrete" initial="calculated" min="0" max="3"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="8" dependencies="6" dependenciesKind="dependent"/>
    <Output valueReference="9" dependencies="6 7" dependenciesKind="dependent dependent"/>
    <Output valueReference="10" dependencies="6 7" dependenciesKind="dependent dependent"/>
    <Output valueReference="11" dependencies="6 7" dependenciesKind="dependent dependent"/>
    <Output valueReference="12" dependencies="6 7" dependenciesKind="dependent dependent"/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
  </ModelStructure>
</fmiModelDescription>

<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="RotorMixer"
  guid="{0dd62180-494f-4917-c0c3-4af5f754ba5e}"
  description="Rotor mixer (beyond the paper): four rotors in an X layout with thrust limits and a first-order motor lag, between controller and plant"
  generationTool="quadtool-fmu fmi2-export 0.1.0"
  version="1.0.0"
  copyright="Copyright (c) the quadtool-fmu developers"
  license="MIT OR Apache-2.0; texts in documentation/licenses/"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="RotorMixer"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>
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
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error (always logged)"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal (always logged)"/>
    <Category name="logAll" description="Every FMI call with its arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="arm_length" valueReference="0" description="Distance l of each rotor from the centre of mass; rotor i at l (cos psi_i, sin psi_i, 0) in {B}, psi_i = 45, 135, 225, 315 deg" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0.2"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="yaw_coefficient" valueReference="1" description="Drag torque per unit thrust c_tau: rotor i turns the body about D with s_i c_tau f_i, s = (+1, -1, +1, -1)" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0.016"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="f_min" valueReference="2" description="Least thrust of one rotor (below 0: rotors that pull too, accepted with a warning)" causality="parameter" variability="fixed">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="f_max" valueReference="3" description="Greatest thrust of one rotor, above f_min" causality="parameter" variability="fixed">
      <Real unit="N" start="6"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="motor_time_constant" valueReference="4" description="Motor time constant T_m of the first-order lag f(t+h) = f_c + (f(t) - f_c) exp(-h/T_m); 0: the rotors follow at once" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="0.02"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="lambda_d" valueReference="5" description="Commanded thrust, along -D of {B}" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="tau_d[1]" valueReference="6" description="Commanded torque, in {B}" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="tau_d[2]" valueReference="7" description="Commanded torque, in {B}" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="tau_d[3]" valueReference="8" description="Commanded torque, in {B}" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="lambda" valueReference="9" description="Thrust the rotors deliver, sum of f_rotor" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="tau[1]" valueReference="10" description="Torque the rotors deliver (M f), in {B}" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="tau[2]" valueReference="11" description="Torque the rotors deliver (M f), in {B}" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="tau[3]" valueReference="12" description="Torque the rotors deliver (M f), in {B}" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="f_rotor[1]" valueReference="13" description="Thrust of each rotor" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="f_rotor[2]" valueReference="14" description="Thrust of each rotor" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="f_rotor[3]" valueReference="15" description="Thrust of each rotor" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="f_rotor[4]" valueReference="16" description="Thrust of each rotor" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="saturated" valueReference="17" description="True when the allocation of the current command had to give part of it up (yaw, roll/pitch, thrust)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="give_up" valueReference="18" description="Stage of the give-up order the allocation of the current command reached: 0 nothing, 1 part of the yaw torque, 2 all yaw and part of roll/pitch, 3 all torque and the thrust clamped" causality="output" variability="discrete" initial="calculated">
      <Integer min="0" max="3"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="10" dependencies="6" dependenciesKind="dependent"/>
      <Unknown index="11" dependencies="6 7 8" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="12" dependencies="6 7 8" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="13" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="14" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="15" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="16" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="17" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="18" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="19" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

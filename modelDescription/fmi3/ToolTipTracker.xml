<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="ToolTipTracker"
  instantiationToken="{62b482eb-d2d5-1dee-f2e7-f255bab16cfb}"
  description="Tool-tip trajectory tracking law of Lee &amp; Ha, Sec. 4.1: desired force (14), allocation (8), attitude torque (15)"
  generationTool="quadtool-fmu 0.1.0"
  version="1.0.0"
  copyright="Copyright (c) the quadtool-fmu developers"
  license="MIT OR Apache-2.0; texts in documentation/licenses/"
  variableNamingConvention="structured">
  <CoSimulation
    modelIdentifier="ToolTipTracker"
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
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m.s">
      <BaseUnit kg="1" m="2" s="-1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="1/s" unit="1/s"/>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="N.m.s" unit="N.m.s"/>
    <Float64Type name="N.s/m" unit="N.s/m"/>
    <Float64Type name="N/m" unit="N/m"/>
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="kg.m2" unit="kg.m2"/>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="rad/s" unit="rad/s"/>
    <Float64Type name="rad/s2" unit="rad/s2"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, steps that end early, state save and restore"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi3Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi3Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi3Error (always logged)"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi3Fatal (always logged)"/>
    <Category name="logAll" description="Every FMI call with its arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="m" valueReference="1" description="The controller's estimate of the vehicle's mass" causality="parameter" variability="fixed" declaredType="kg" min="0" start="1"/>
    <Float64 name="J" valueReference="2" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed" declaredType="kg.m2" start="0.02 0 0 0 0.02 0 0 0 0.04">
      <Dimension start="3"/>
      <Dimension start="3"/>
    </Float64>
    <Float64 name="d" valueReference="3" description="The controller's estimate of the tool-tip offset d, in {B}" causality="parameter" variability="fixed" declaredType="m" start="0.3 0 -0.2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="g" valueReference="4" description="The controller's value of the gravitational acceleration" causality="parameter" variability="fixed" declaredType="m/s2" min="0" start="9.81"/>
    <Float64 name="k" valueReference="5" description="Position gain of the desired force (14)" causality="parameter" variability="fixed" declaredType="N/m" min="0" start="4"/>
    <Float64 name="b" valueReference="6" description="Velocity gain of the desired force (14)" causality="parameter" variability="fixed" declaredType="N.s/m" min="0" start="4"/>
    <Float64 name="alpha" valueReference="7" description="Angular-rate gain alpha of the attitude torque (15)" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="10"/>
    <Float64 name="beta" valueReference="8" description="Angular damping beta of the attitude torque (15)" causality="parameter" variability="fixed" declaredType="N.m.s" min="0" start="0.02"/>
    <Float64 name="force_sensor_gain" valueReference="9" description="The force sensor reads force_sensor_gain * f_e (1 = exact); the reading is cancelled in (14)" causality="parameter" variability="fixed" start="1"/>
    <Float64 name="yaw_acceleration" valueReference="10" description="Desired yaw angular acceleration w_dot_d[3], kept in row 2 of the allocation (8)" causality="parameter" variability="fixed" declaredType="rad/s2" start="0"/>
    <Float64 name="swing_damping" valueReference="11" description="Swing damping c beyond the paper: adds c m (x_dot - y_dot) to the desired force (14), damping the centre of mass's swing about the tool tip; 0 = the paper's law" causality="parameter" variability="fixed" declaredType="1/s" start="0"/>
    <Float64 name="y" valueReference="12" description="Tool-tip position y = x + R d, in {O}" causality="input" variability="continuous" declaredType="m" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="y_dot" valueReference="13" description="Tool-tip velocity, in {O}" causality="input" variability="continuous" declaredType="m/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="R" valueReference="14" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous" start="1 0 0 0 1 0 0 0 1">
      <Dimension start="3"/>
      <Dimension start="3"/>
    </Float64>
    <Float64 name="w" valueReference="15" description="Angular velocity of {B} relative to {O}, in {B}" causality="input" variability="continuous" declaredType="rad/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="y_d" valueReference="16" description="Desired tool-tip position, in {O}" causality="input" variability="continuous" declaredType="m" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="y_d_dot" valueReference="17" description="Desired tool-tip velocity, in {O}" causality="input" variability="continuous" declaredType="m/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="y_d_ddot" valueReference="18" description="Desired tool-tip acceleration, in {O}" causality="input" variability="continuous" declaredType="m/s2" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="f_e" valueReference="19" description="Worksite force on the tool tip, in {O}" causality="input" variability="continuous" declaredType="N" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="lambda" valueReference="20" description="Thrust command, from (8)" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="tau" valueReference="21" description="Torque command (15), in {B}" causality="output" variability="continuous" initial="calculated" declaredType="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="w_dot_d" valueReference="22" description="Desired angular acceleration, from (8), in {B}; w_dot_d[3] = yaw_acceleration" causality="output" variability="continuous" initial="calculated" declaredType="rad/s2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="u" valueReference="23" description="Tool-tip force the allocation (8) commands, in {O}: m y_d_ddot - b (y_dot - y_d_dot) - k e of (14), minus the sensed force force_sensor_gain * f_e, plus the swing term c m (x_dot - y_dot)" causality="output" variability="continuous" initial="calculated" declaredType="N">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="e" valueReference="24" description="Tracking error e = y - y_d, in {O}" causality="output" variability="continuous" initial="calculated" declaredType="m">
      <Dimension start="3"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="20" dependencies="12 13 14 15 16 17 18 19" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="21" dependencies="12 13 14 15 16 17 18 19" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="22" dependencies="12 13 14 15 16 17 18 19" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="23" dependencies="12 13 14 15 16 17 18 19" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="24" dependencies="12 16" dependenciesKind="dependent dependent"/>
    <InitialUnknown valueReference="20"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="22"/>
    <InitialUnknown valueReference="23"/>
    <InitialUnknown valueReference="24"/>
  </ModelStructure>
</fmiModelDescription>

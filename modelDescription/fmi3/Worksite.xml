<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Worksite"
  instantiationToken="{a22364b4-c8de-b1b4-631b-383ba36b8307}"
  description="Worksite contact of Lee &amp; Ha, Sec. 4.2: f_e = -B y_dot - K (y - y_s), tau_e = -B_rot R w"
  generationTool="quadtool-fmu 0.1.0"
  version="1.0.0"
  copyright="Copyright (c) the quadtool-fmu developers"
  license="MIT OR Apache-2.0; texts in documentation/licenses/"
  variableNamingConvention="structured">
  <CoSimulation
    modelIdentifier="Worksite"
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
    <Unit name="N.m.s">
      <BaseUnit kg="1" m="2" s="-1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="N.m.s" unit="N.m.s"/>
    <Float64Type name="N.s/m" unit="N.s/m"/>
    <Float64Type name="N/m" unit="N/m"/>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="rad/s" unit="rad/s"/>
  </TypeDefinitions>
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
    <Float64 name="K" valueReference="1" description="Contact stiffness" causality="parameter" variability="fixed" declaredType="N/m" min="0" start="500"/>
    <Float64 name="B" valueReference="2" description="Contact damping" causality="parameter" variability="fixed" declaredType="N.s/m" min="0" start="20"/>
    <Float64 name="y_s" valueReference="3" description="Anchor of the contact (the keyed hole's end), in {O}" causality="parameter" variability="fixed" declaredType="m" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="B_rot" valueReference="4" description="Rotational friction of the tool in the work site" causality="parameter" variability="fixed" declaredType="N.m.s" min="0" start="0"/>
    <Float64 name="y" valueReference="5" description="Tool-tip position y = x + R d, in {O}" causality="input" variability="continuous" declaredType="m" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="y_dot" valueReference="6" description="Tool-tip velocity, in {O}" causality="input" variability="continuous" declaredType="m/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="R" valueReference="7" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous" start="1 0 0 0 1 0 0 0 1">
      <Dimension start="3"/>
      <Dimension start="3"/>
    </Float64>
    <Float64 name="w" valueReference="8" description="Angular velocity of {B} relative to {O}, in {B}" causality="input" variability="continuous" declaredType="rad/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="f_e" valueReference="9" description="Worksite force on the tool tip, in {O}" causality="output" variability="continuous" initial="calculated" declaredType="N">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tau_e" valueReference="10" description="Worksite torque on the tool, in {O}" causality="output" variability="continuous" initial="calculated" declaredType="N.m">
      <Dimension start="3"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="9" dependencies="5 6" dependenciesKind="dependent dependent"/>
    <Output valueReference="10" dependencies="7 8" dependenciesKind="dependent dependent"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="10"/>
  </ModelStructure>
</fmiModelDescription>

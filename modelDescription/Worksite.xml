<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Worksite"
  guid="{1a7604d3-219d-3662-d20c-89c3579f0fd1}"
  description="Worksite contact of Lee &amp; Ha, Sec. 4.2: f_e = -B y_dot - K (y - y_s), tau_e = -B_rot R w"
  generationTool="quadtool-fmu 0.1.0"
  version="1.0.0"
  copyright="Copyright (c) the quadtool-fmu developers"
  license="MIT OR Apache-2.0; texts in documentation/licenses/"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="Worksite"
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
    <ScalarVariable name="K" valueReference="0" description="Contact stiffness" causality="parameter" variability="fixed">
      <Real unit="N/m" min="0" start="500"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="B" valueReference="1" description="Contact damping" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="20"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="y_s[1]" valueReference="2" description="Anchor of the contact (the keyed hole's end), in {O}" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="y_s[2]" valueReference="3" description="Anchor of the contact (the keyed hole's end), in {O}" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="y_s[3]" valueReference="4" description="Anchor of the contact (the keyed hole's end), in {O}" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="B_rot" valueReference="5" description="Rotational friction of the tool in the work site" causality="parameter" variability="fixed">
      <Real unit="N.m.s" min="0" start="0"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="y[1]" valueReference="6" description="Tool-tip position y = x + R d, in {O}" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="y[2]" valueReference="7" description="Tool-tip position y = x + R d, in {O}" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="y[3]" valueReference="8" description="Tool-tip position y = x + R d, in {O}" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="y_dot[1]" valueReference="9" description="Tool-tip velocity, in {O}" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="y_dot[2]" valueReference="10" description="Tool-tip velocity, in {O}" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="y_dot[3]" valueReference="11" description="Tool-tip velocity, in {O}" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="R[1,1]" valueReference="12" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="R[1,2]" valueReference="13" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="R[1,3]" valueReference="14" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="R[2,1]" valueReference="15" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="R[2,2]" valueReference="16" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="R[2,3]" valueReference="17" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="R[3,1]" valueReference="18" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="R[3,2]" valueReference="19" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="R[3,3]" valueReference="20" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="w[1]" valueReference="21" description="Angular velocity of {B} relative to {O}, in {B}" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="w[2]" valueReference="22" description="Angular velocity of {B} relative to {O}, in {B}" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="w[3]" valueReference="23" description="Angular velocity of {B} relative to {O}, in {B}" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="f_e[1]" valueReference="24" description="Worksite force on the tool tip, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="f_e[2]" valueReference="25" description="Worksite force on the tool tip, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="f_e[3]" valueReference="26" description="Worksite force on the tool tip, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="tau_e[1]" valueReference="27" description="Worksite torque on the tool, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="tau_e[2]" valueReference="28" description="Worksite torque on the tool, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="tau_e[3]" valueReference="29" description="Worksite torque on the tool, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="25" dependencies="7 10" dependenciesKind="dependent dependent"/>
      <Unknown index="26" dependencies="8 11" dependenciesKind="dependent dependent"/>
      <Unknown index="27" dependencies="9 12" dependenciesKind="dependent dependent"/>
      <Unknown index="28" dependencies="13 14 15 22 23 24" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="29" dependencies="16 17 18 22 23 24" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="30" dependencies="19 20 21 22 23 24" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="ToolTipTrajectory"
  guid="{465203bc-4c2d-41fc-e5a4-d378737f516d}"
  description="Desired tool-tip trajectory: saddle (Fig. 5), hold, or minimum-jerk approach; analytic derivatives"
  generationTool="quadtool-fmu 0.1.0"
  version="1.0.0"
  copyright="Copyright (c) the quadtool-fmu developers"
  license="MIT OR Apache-2.0; texts in documentation/licenses/"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="ToolTipTrajectory"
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
  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.001"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="shape" valueReference="0" description="1 = saddle (Fig. 5), 2 = hold at center, 3 = minimum-jerk approach from center to target" causality="parameter" variability="fixed">
      <Integer min="1" max="3" start="1"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="center[1]" valueReference="1" description="Centre of the saddle; hold point; start of the approach, in {O}" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="center[2]" valueReference="2" description="Centre of the saddle; hold point; start of the approach, in {O}" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="center[3]" valueReference="3" description="Centre of the saddle; hold point; start of the approach, in {O}" causality="parameter" variability="fixed">
      <Real unit="m" start="-1"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="radius" valueReference="4" description="Saddle radius r" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="omega" valueReference="5" description="Saddle angular frequency" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="1"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="amplitude" valueReference="6" description="Saddle height amplitude a: y_d[3] = center[3] - a cos(2 omega t)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="target[1]" valueReference="7" description="End point of the approach, in {O}" causality="parameter" variability="fixed">
      <Real unit="m" start="0.5"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="target[2]" valueReference="8" description="End point of the approach, in {O}" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="target[3]" valueReference="9" description="End point of the approach, in {O}" causality="parameter" variability="fixed">
      <Real unit="m" start="-1.5"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="duration" valueReference="10" description="Duration of the approach (shape 3; &gt; 0 there)" causality="parameter" variability="fixed">
      <Real unit="s" start="5"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="y_d[1]" valueReference="11" description="Desired tool-tip position, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="y_d[2]" valueReference="12" description="Desired tool-tip position, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="y_d[3]" valueReference="13" description="Desired tool-tip position, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="y_d_dot[1]" valueReference="14" description="Desired tool-tip velocity, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="y_d_dot[2]" valueReference="15" description="Desired tool-tip velocity, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="y_d_dot[3]" valueReference="16" description="Desired tool-tip velocity, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="y_d_ddot[1]" valueReference="17" description="Desired tool-tip acceleration, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="y_d_ddot[2]" valueReference="18" description="Desired tool-tip acceleration, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="y_d_ddot[3]" valueReference="19" description="Desired tool-tip acceleration, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

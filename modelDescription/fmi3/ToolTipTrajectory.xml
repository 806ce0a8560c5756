<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="ToolTipTrajectory"
  instantiationToken="{111fc334-04c9-4ee8-2ed8-6473bb444bf9}"
  description="Desired tool-tip trajectory: saddle (Fig. 5), hold, or minimum-jerk approach; analytic derivatives"
  generationTool="quadtool-fmu 0.1.0"
  version="1.0.0"
  copyright="Copyright (c) the quadtool-fmu developers"
  license="MIT OR Apache-2.0; texts in documentation/licenses/"
  variableNamingConvention="structured">
  <CoSimulation
    modelIdentifier="ToolTipTrajectory"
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
  <TypeDefinitions>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="rad/s" unit="rad/s"/>
    <Float64Type name="s" unit="s"/>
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
    <Int32 name="shape" valueReference="1" description="1 = saddle (Fig. 5), 2 = hold at center, 3 = minimum-jerk approach from center to target" causality="parameter" variability="fixed" min="1" max="3" start="1"/>
    <Float64 name="center" valueReference="2" description="Centre of the saddle; hold point; start of the approach, in {O}" causality="parameter" variability="fixed" declaredType="m" start="0 0 -1">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="radius" valueReference="3" description="Saddle radius r" causality="parameter" variability="fixed" declaredType="m" min="0" start="0.5"/>
    <Float64 name="omega" valueReference="4" description="Saddle angular frequency" causality="parameter" variability="fixed" declaredType="rad/s" start="1"/>
    <Float64 name="amplitude" valueReference="5" description="Saddle height amplitude a: y_d[3] = center[3] - a cos(2 omega t)" causality="parameter" variability="fixed" declaredType="m" start="0.2"/>
    <Float64 name="target" valueReference="6" description="End point of the approach, in {O}" causality="parameter" variability="fixed" declaredType="m" start="0.5 0 -1.5">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="duration" valueReference="7" description="Duration of the approach (shape 3; &gt; 0 there)" causality="parameter" variability="fixed" declaredType="s" start="5"/>
    <Float64 name="y_d" valueReference="8" description="Desired tool-tip position, in {O}" causality="output" variability="continuous" initial="calculated" declaredType="m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="y_d_dot" valueReference="9" description="Desired tool-tip velocity, in {O}" causality="output" variability="continuous" initial="calculated" declaredType="m/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="y_d_ddot" valueReference="10" description="Desired tool-tip acceleration, in {O}" causality="output" variability="continuous" initial="calculated" declaredType="m/s2">
      <Dimension start="3"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies=""/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="10"/>
  </ModelStructure>
</fmiModelDescription>

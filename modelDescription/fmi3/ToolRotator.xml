<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="ToolRotator"
  instantiationToken="{170411b4-37e7-366b-87fd-5a8fcd3f69dc}"
  description="Tool-rotation laws of Lee &amp; Ha, Sec. 4.2: screwdriver about N (17)-(19), vertical jack about E (20)"
  generationTool="quadtool-fmu 0.1.0"
  version="1.0.0"
  copyright="Copyright (c) the quadtool-fmu developers"
  license="MIT OR Apache-2.0; texts in documentation/licenses/"
  variableNamingConvention="structured">
  <CoSimulation
    modelIdentifier="ToolRotator"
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
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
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
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="1/s" unit="1/s"/>
    <Float64Type name="1/s2" unit="1/s2"/>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="kg.m2" unit="kg.m2"/>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="rad, displayed in deg" unit="rad" displayUnit="deg"/>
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
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous"/>
    <Int32 name="axis" valueReference="1" description="Rotation axis: 1 = N-axis (screwdriver, (17)-(19)), 2 = E-axis (vertical jack, (20))" causality="parameter" variability="fixed" min="1" max="2" start="1"/>
    <Float64 name="theta_max" valueReference="2" description="Amplitude of the desired angle theta_d = theta_max sin(omega t) (18), in (0, pi/2)" causality="parameter" variability="fixed" declaredType="rad, displayed in deg" min="0" max="1.5707963267948966" start="0.5235987755982989"/>
    <Float64 name="omega_ratio" valueReference="3" description="Frequency of theta_d as a multiple of omega_n = sqrt(g/|d3|) (1: the paper's (18))" causality="parameter" variability="fixed" min="0" start="1"/>
    <Float64 name="m" valueReference="4" description="The controller's estimate of the vehicle's mass" causality="parameter" variability="fixed" declaredType="kg" min="0" start="1"/>
    <Float64 name="J" valueReference="5" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed" declaredType="kg.m2" start="0.02 0 0 0 0.02 0 0 0 0.04">
      <Dimension start="3"/>
      <Dimension start="3"/>
    </Float64>
    <Float64 name="d" valueReference="6" description="The controller's estimate of the tool-tip offset d, in {B}" causality="parameter" variability="fixed" declaredType="m" start="0.3 0 -0.2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="g" valueReference="7" description="The controller's value of the gravitational acceleration" causality="parameter" variability="fixed" declaredType="m/s2" min="0" start="9.81"/>
    <Float64 name="alpha" valueReference="8" description="Angular-rate gain of the attitude torque (19)" causality="parameter" variability="fixed" declaredType="1/s" min="0" start="20"/>
    <Float64 name="beta" valueReference="9" description="Angle gain of the attitude torque (19)" causality="parameter" variability="fixed" declaredType="1/s2" min="0" start="100"/>
    <Float64 name="force_sensor_gain" valueReference="10" description="The sensors read force_sensor_gain * f_e and * tau_e (1 = exact); the reaction tau_c (4) is compensated from the readings" causality="parameter" variability="fixed" start="1"/>
    <Float64 name="R" valueReference="11" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous" start="1 0 0 0 1 0 0 0 1">
      <Dimension start="3"/>
      <Dimension start="3"/>
    </Float64>
    <Float64 name="w" valueReference="12" description="Angular velocity of {B} relative to {O}, in {B}" causality="input" variability="continuous" declaredType="rad/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="f_e" valueReference="13" description="Worksite force on the tool tip, in {O}" causality="input" variability="continuous" declaredType="N" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tau_e" valueReference="14" description="Worksite torque on the tool, in {O}" causality="input" variability="continuous" declaredType="N.m" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="lambda" valueReference="15" description="Thrust command: row 3 of (17) or of (20)" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="tau" valueReference="16" description="Torque command (19), in {B}" causality="output" variability="continuous" initial="calculated" declaredType="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="theta" valueReference="17" description="Measured tool angle about the chosen axis, from R" causality="output" variability="continuous" initial="calculated" declaredType="rad, displayed in deg"/>
    <Float64 name="theta_d" valueReference="18" description="Desired tool angle: theta_max sin(omega t) (18) for reference 1" causality="output" variability="continuous" initial="calculated" declaredType="rad, displayed in deg"/>
    <Float64 name="omega_n" valueReference="19" description="Natural frequency sqrt(g/|d3|) of the internal pendulum mode" causality="calculatedParameter" variability="fixed" initial="calculated" declaredType="rad/s"/>
    <Int32 name="reference" valueReference="20" description="Motion command theta_d: 1 = the paper's (18) theta_max sin(omega t); 2 = (18) under a smooth start envelope over ramp_time; 3 = the swing of least lateral contact force with the same theta_max and period (bang-bang in the phase plane of (17)/(20)), under the same envelope (docs/motion.md)" causality="parameter" variability="fixed" min="1" max="3" start="1"/>
    <Int32 name="governor" valueReference="21" description="1: keep the thrust command lambda &gt;= lambda_min at every evaluation (the jack's commanded acceleration is capped first, then lambda); 0: off (the paper's law)" causality="parameter" variability="fixed" min="0" max="1" start="0"/>
    <Float64 name="ramp_time" valueReference="22" description="Rise time of the start envelope of references 2 and 3 (theta_d, its rate and acceleration start at 0)" causality="parameter" variability="fixed" declaredType="s" min="0" start="1"/>
    <Float64 name="lambda_min" valueReference="23" description="Least thrust the governor keeps lambda at or above (governor = 1); must be below m g" causality="parameter" variability="fixed" declaredType="N" start="0.5"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="15" dependencies="11 12" dependenciesKind="dependent dependent"/>
    <Output valueReference="16" dependencies="11 12 13 14" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="17" dependencies="11" dependenciesKind="dependent"/>
    <Output valueReference="18" dependencies=""/>
    <InitialUnknown valueReference="15"/>
    <InitialUnknown valueReference="16"/>
    <InitialUnknown valueReference="17"/>
    <InitialUnknown valueReference="18"/>
    <InitialUnknown valueReference="19"/>
  </ModelStructure>
</fmiModelDescription>

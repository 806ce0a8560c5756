<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="ToolRotator"
  guid="{c7dfb57d-d736-2a9f-1d39-de64a4636b26}"
  description="Tool-rotation laws of Lee &amp; Ha, Sec. 4.2: screwdriver about N (17)-(19), vertical jack about E (20)"
  generationTool="quadtool-fmu 0.1.0"
  version="1.0.0"
  copyright="Copyright (c) the quadtool-fmu developers"
  license="MIT OR Apache-2.0; texts in documentation/licenses/"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="ToolRotator"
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
    <ScalarVariable name="axis" valueReference="0" description="Rotation axis: 1 = N-axis (screwdriver, (17)-(19)), 2 = E-axis (vertical jack, (20))" causality="parameter" variability="fixed">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="theta_max" valueReference="1" description="Amplitude of the desired angle theta_d = theta_max sin(omega t) (18), in (0, pi/2)" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" min="0" max="1.5707963267948966" start="0.5235987755982989"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="omega_ratio" valueReference="2" description="Frequency of theta_d as a multiple of omega_n = sqrt(g/|d3|) (1: the paper's (18))" causality="parameter" variability="fixed">
      <Real min="0" start="1"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="m" valueReference="3" description="The controller's estimate of the vehicle's mass" causality="parameter" variability="fixed">
      <Real unit="kg" min="0" start="1"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="J[1,1]" valueReference="4" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.02"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="J[1,2]" valueReference="5" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="J[1,3]" valueReference="6" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="J[2,1]" valueReference="7" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="J[2,2]" valueReference="8" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.02"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="J[2,3]" valueReference="9" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="J[3,1]" valueReference="10" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="J[3,2]" valueReference="11" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="J[3,3]" valueReference="12" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.04"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="d[1]" valueReference="13" description="The controller's estimate of the tool-tip offset d, in {B}" causality="parameter" variability="fixed">
      <Real unit="m" start="0.3"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="d[2]" valueReference="14" description="The controller's estimate of the tool-tip offset d, in {B}" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="d[3]" valueReference="15" description="The controller's estimate of the tool-tip offset d, in {B}" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.2"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="g" valueReference="16" description="The controller's value of the gravitational acceleration" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0" start="9.81"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="alpha" valueReference="17" description="Angular-rate gain of the attitude torque (19)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0" start="20"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="beta" valueReference="18" description="Angle gain of the attitude torque (19)" causality="parameter" variability="fixed">
      <Real unit="1/s2" min="0" start="100"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="force_sensor_gain" valueReference="19" description="The sensors read force_sensor_gain * f_e and * tau_e (1 = exact); the reaction tau_c (4) is compensated from the readings" causality="parameter" variability="fixed">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="R[1,1]" valueReference="20" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="R[1,2]" valueReference="21" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="R[1,3]" valueReference="22" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="R[2,1]" valueReference="23" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="R[2,2]" valueReference="24" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="R[2,3]" valueReference="25" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="R[3,1]" valueReference="26" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="R[3,2]" valueReference="27" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="R[3,3]" valueReference="28" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="w[1]" valueReference="29" description="Angular velocity of {B} relative to {O}, in {B}" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="w[2]" valueReference="30" description="Angular velocity of {B} relative to {O}, in {B}" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="w[3]" valueReference="31" description="Angular velocity of {B} relative to {O}, in {B}" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="f_e[1]" valueReference="32" description="Worksite force on the tool tip, in {O}" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="f_e[2]" valueReference="33" description="Worksite force on the tool tip, in {O}" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="f_e[3]" valueReference="34" description="Worksite force on the tool tip, in {O}" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="tau_e[1]" valueReference="35" description="Worksite torque on the tool, in {O}" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="tau_e[2]" valueReference="36" description="Worksite torque on the tool, in {O}" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="tau_e[3]" valueReference="37" description="Worksite torque on the tool, in {O}" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="lambda" valueReference="38" description="Thrust command: row 3 of (17) or of (20)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="tau[1]" valueReference="39" description="Torque command (19), in {B}" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="tau[2]" valueReference="40" description="Torque command (19), in {B}" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="tau[3]" valueReference="41" description="Torque command (19), in {B}" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="theta" valueReference="42" description="Measured tool angle about the chosen axis, from R" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="theta_d" valueReference="43" description="Desired tool angle: theta_max sin(omega t) (18) for reference 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="omega_n" valueReference="44" description="Natural frequency sqrt(g/|d3|) of the internal pendulum mode" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="reference" valueReference="45" description="Motion command theta_d: 1 = the paper's (18) theta_max sin(omega t); 2 = (18) under a smooth start envelope over ramp_time; 3 = the swing of least lateral contact force with the same theta_max and period (bang-bang in the phase plane of (17)/(20)), under the same envelope (docs/motion.md)" causality="parameter" variability="fixed">
      <Integer min="1" max="3" start="1"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="governor" valueReference="46" description="1: keep the thrust command lambda &gt;= lambda_min at every evaluation (the jack's commanded acceleration is capped first, then lambda); 0: off (the paper's law)" causality="parameter" variability="fixed">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="ramp_time" valueReference="47" description="Rise time of the start envelope of references 2 and 3 (theta_d, its rate and acceleration start at 0)" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="1"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="lambda_min" valueReference="48" description="Least thrust the governor keeps lambda at or above (governor = 1); must be below m g" causality="parameter" variability="fixed">
      <Real unit="N" start="0.5"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="39" dependencies="21 23 28 29 30 31" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="40" dependencies="21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="41" dependencies="21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="42" dependencies="21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="43" dependencies="21 23 28 29" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="44" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

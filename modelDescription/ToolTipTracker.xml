<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="ToolTipTracker"
  guid="{82e8b492-7b1e-4ef0-5a2b-10331c945c5b}"
  description="Tool-tip trajectory tracking law of Lee &amp; Ha, Sec. 4.1: desired force (14), allocation (8), attitude torque (15)"
  generationTool="quadtool-fmu 0.1.0"
  version="1.0.0"
  copyright="Copyright (c) the quadtool-fmu developers"
  license="MIT OR Apache-2.0; texts in documentation/licenses/"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="ToolTipTracker"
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
    <ScalarVariable name="m" valueReference="0" description="The controller's estimate of the vehicle's mass" causality="parameter" variability="fixed">
      <Real unit="kg" min="0" start="1"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="J[1,1]" valueReference="1" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.02"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="J[1,2]" valueReference="2" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="J[1,3]" valueReference="3" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="J[2,1]" valueReference="4" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="J[2,2]" valueReference="5" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.02"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="J[2,3]" valueReference="6" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="J[3,1]" valueReference="7" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="J[3,2]" valueReference="8" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="J[3,3]" valueReference="9" description="The controller's estimate of the rotational inertia J, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.04"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="d[1]" valueReference="10" description="The controller's estimate of the tool-tip offset d, in {B}" causality="parameter" variability="fixed">
      <Real unit="m" start="0.3"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="d[2]" valueReference="11" description="The controller's estimate of the tool-tip offset d, in {B}" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="d[3]" valueReference="12" description="The controller's estimate of the tool-tip offset d, in {B}" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.2"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="g" valueReference="13" description="The controller's value of the gravitational acceleration" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0" start="9.81"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="k" valueReference="14" description="Position gain of the desired force (14)" causality="parameter" variability="fixed">
      <Real unit="N/m" min="0" start="4"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="b" valueReference="15" description="Velocity gain of the desired force (14)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="4"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="alpha" valueReference="16" description="Angular-rate gain alpha of the attitude torque (15)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0" start="10"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="beta" valueReference="17" description="Angular damping beta of the attitude torque (15)" causality="parameter" variability="fixed">
      <Real unit="N.m.s" min="0" start="0.02"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="force_sensor_gain" valueReference="18" description="The force sensor reads force_sensor_gain * f_e (1 = exact); the reading is cancelled in (14)" causality="parameter" variability="fixed">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="yaw_acceleration" valueReference="19" description="Desired yaw angular acceleration w_dot_d[3], kept in row 2 of the allocation (8)" causality="parameter" variability="fixed">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="swing_damping" valueReference="20" description="Swing damping c beyond the paper: adds c m (x_dot - y_dot) to the desired force (14), damping the centre of mass's swing about the tool tip; 0 = the paper's law" causality="parameter" variability="fixed">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="y[1]" valueReference="21" description="Tool-tip position y = x + R d, in {O}" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="y[2]" valueReference="22" description="Tool-tip position y = x + R d, in {O}" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="y[3]" valueReference="23" description="Tool-tip position y = x + R d, in {O}" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="y_dot[1]" valueReference="24" description="Tool-tip velocity, in {O}" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="y_dot[2]" valueReference="25" description="Tool-tip velocity, in {O}" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="y_dot[3]" valueReference="26" description="Tool-tip velocity, in {O}" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="R[1,1]" valueReference="27" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="R[1,2]" valueReference="28" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="R[1,3]" valueReference="29" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="R[2,1]" valueReference="30" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="R[2,2]" valueReference="31" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="R[2,3]" valueReference="32" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="R[3,1]" valueReference="33" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="R[3,2]" valueReference="34" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="R[3,3]" valueReference="35" description="Rotation from {B} to {O}, row-major" causality="input" variability="continuous">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="w[1]" valueReference="36" description="Angular velocity of {B} relative to {O}, in {B}" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="w[2]" valueReference="37" description="Angular velocity of {B} relative to {O}, in {B}" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="w[3]" valueReference="38" description="Angular velocity of {B} relative to {O}, in {B}" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="y_d[1]" valueReference="39" description="Desired tool-tip position, in {O}" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="y_d[2]" valueReference="40" description="Desired tool-tip position, in {O}" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="y_d[3]" valueReference="41" description="Desired tool-tip position, in {O}" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="y_d_dot[1]" valueReference="42" description="Desired tool-tip velocity, in {O}" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="y_d_dot[2]" valueReference="43" description="Desired tool-tip velocity, in {O}" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="y_d_dot[3]" valueReference="44" description="Desired tool-tip velocity, in {O}" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="y_d_ddot[1]" valueReference="45" description="Desired tool-tip acceleration, in {O}" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="y_d_ddot[2]" valueReference="46" description="Desired tool-tip acceleration, in {O}" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="y_d_ddot[3]" valueReference="47" description="Desired tool-tip acceleration, in {O}" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="f_e[1]" valueReference="48" description="Worksite force on the tool tip, in {O}" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="f_e[2]" valueReference="49" description="Worksite force on the tool tip, in {O}" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="f_e[3]" valueReference="50" description="Worksite force on the tool tip, in {O}" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="lambda" valueReference="51" description="Thrust command, from (8)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="tau[1]" valueReference="52" description="Torque command (15), in {B}" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="tau[2]" valueReference="53" description="Torque command (15), in {B}" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="tau[3]" valueReference="54" description="Torque command (15), in {B}" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="w_dot_d[1]" valueReference="55" description="Desired angular acceleration, from (8), in {B}; w_dot_d[3] = yaw_acceleration" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="w_dot_d[2]" valueReference="56" description="Desired angular acceleration, from (8), in {B}; w_dot_d[3] = yaw_acceleration" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="w_dot_d[3]" valueReference="57" description="Desired angular acceleration, from (8), in {B}; w_dot_d[3] = yaw_acceleration" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="u[1]" valueReference="58" description="Tool-tip force the allocation (8) commands, in {O}: m y_d_ddot - b (y_dot - y_d_dot) - k e of (14), minus the sensed force force_sensor_gain * f_e, plus the swing term c m (x_dot - y_dot)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="u[2]" valueReference="59" description="Tool-tip force the allocation (8) commands, in {O}: m y_d_ddot - b (y_dot - y_d_dot) - k e of (14), minus the sensed force force_sensor_gain * f_e, plus the swing term c m (x_dot - y_dot)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="u[3]" valueReference="60" description="Tool-tip force the allocation (8) commands, in {O}: m y_d_ddot - b (y_dot - y_d_dot) - k e of (14), minus the sensed force force_sensor_gain * f_e, plus the swing term c m (x_dot - y_dot)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="e[1]" valueReference="61" description="Tracking error e = y - y_d, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="e[2]" valueReference="62" description="Tracking error e = y - y_d, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="e[3]" valueReference="63" description="Tracking error e = y - y_d, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="52" dependencies="22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="53" dependencies="22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="54" dependencies="22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="55" dependencies="22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="56" dependencies="22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="57" dependencies="22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies="22 25 28 29 30 37 38 39 40 43 46 49" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="60" dependencies="23 26 31 32 33 37 38 39 41 44 47 50" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="61" dependencies="24 27 34 35 36 37 38 39 42 45 48 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="62" dependencies="22 40" dependenciesKind="dependent dependent"/>
      <Unknown index="63" dependencies="23 41" dependenciesKind="dependent dependent"/>
      <Unknown index="64" dependencies="24 42" dependenciesKind="dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="QuadrotorTool"
  guid="{bade339f-4403-c5ba-2cd4-ef777d00851f}"
  description="Quadrotor with a rigidly attached tool (Lee &amp; Ha, eqs. (1), (2), (4)): rigid body on SE(3), RK4"
  generationTool="quadtool-fmu 0.1.0"
  version="1.0.0"
  copyright="Copyright (c) the quadtool-fmu developers"
  license="MIT OR Apache-2.0; texts in documentation/licenses/"
  variableNamingConvention="structured"
  numberOfEventIndicators="1">
  <ModelExchange
    modelIdentifier="QuadrotorTool"
    completedIntegratorStepNotNeeded="true"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>
  <CoSimulation
    modelIdentifier="QuadrotorTool"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>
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
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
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
    <ScalarVariable name="m" valueReference="0" description="Mass of the vehicle with its tool" causality="parameter" variability="fixed">
      <Real unit="kg" min="0" start="1"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="J[1,1]" valueReference="1" description="Rotational inertia J about the centre of mass, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.02"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="J[1,2]" valueReference="2" description="Rotational inertia J about the centre of mass, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="J[1,3]" valueReference="3" description="Rotational inertia J about the centre of mass, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="J[2,1]" valueReference="4" description="Rotational inertia J about the centre of mass, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="J[2,2]" valueReference="5" description="Rotational inertia J about the centre of mass, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.02"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="J[2,3]" valueReference="6" description="Rotational inertia J about the centre of mass, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="J[3,1]" valueReference="7" description="Rotational inertia J about the centre of mass, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="J[3,2]" valueReference="8" description="Rotational inertia J about the centre of mass, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="J[3,3]" valueReference="9" description="Rotational inertia J about the centre of mass, in {B}; symmetric positive definite" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.04"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="d[1]" valueReference="10" description="Tool-tip offset d from the centre of mass, in {B} (d3 &lt; 0: tool tip above the centre of mass)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.3"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="d[2]" valueReference="11" description="Tool-tip offset d from the centre of mass, in {B} (d3 &lt; 0: tool tip above the centre of mass)" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="d[3]" valueReference="12" description="Tool-tip offset d from the centre of mass, in {B} (d3 &lt; 0: tool tip above the centre of mass)" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.2"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="g" valueReference="13" description="Gravitational acceleration, along +D" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0" start="9.81"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="roll_start" valueReference="14" description="Initial roll angle (ZYX Euler)" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="pitch_start" valueReference="15" description="Initial pitch angle (ZYX Euler)" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="yaw_start" valueReference="16" description="Initial yaw angle (ZYX Euler)" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="max_angular_rate" valueReference="17" description="Escape threshold: |w| above it ends the simulation at the escape, with diverged = true and the last good state kept" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0" start="50"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="max_internal_step" valueReference="18" description="Longest internal RK4 step; each communication step is split into equal sub-steps no longer than this" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-7" start="0.001"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="lambda" valueReference="19" description="Thrust, along -D of {B}" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="tau[1]" valueReference="20" description="Control torque, in {B}" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="tau[2]" valueReference="21" description="Control torque, in {B}" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="tau[3]" valueReference="22" description="Control torque, in {B}" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="f_e[1]" valueReference="23" description="Worksite force on the tool tip, in {O}" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="f_e[2]" valueReference="24" description="Worksite force on the tool tip, in {O}" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="f_e[3]" valueReference="25" description="Worksite force on the tool tip, in {O}" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="tau_e[1]" valueReference="26" description="Worksite torque on the tool, in {O}" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="tau_e[2]" valueReference="27" description="Worksite torque on the tool, in {O}" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="tau_e[3]" valueReference="28" description="Worksite torque on the tool, in {O}" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="x[1]" valueReference="29" description="Centre-of-mass position, in {O} (NED)" causality="output" variability="continuous" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="x[2]" valueReference="30" description="Centre-of-mass position, in {O} (NED)" causality="output" variability="continuous" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="x[3]" valueReference="31" description="Centre-of-mass position, in {O} (NED)" causality="output" variability="continuous" initial="exact">
      <Real unit="m" start="-1"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="v[1]" valueReference="32" description="Centre-of-mass velocity, in {O}" causality="output" variability="continuous" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="v[2]" valueReference="33" description="Centre-of-mass velocity, in {O}" causality="output" variability="continuous" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="v[3]" valueReference="34" description="Centre-of-mass velocity, in {O}" causality="output" variability="continuous" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="w[1]" valueReference="35" description="Angular velocity of {B} relative to {O}, in {B}" causality="output" variability="continuous" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="w[2]" valueReference="36" description="Angular velocity of {B} relative to {O}, in {B}" causality="output" variability="continuous" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="w[3]" valueReference="37" description="Angular velocity of {B} relative to {O}, in {B}" causality="output" variability="continuous" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="R[1,1]" valueReference="38" description="Rotation from {B} to {O}, row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="R[1,2]" valueReference="39" description="Rotation from {B} to {O}, row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="R[1,3]" valueReference="40" description="Rotation from {B} to {O}, row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="R[2,1]" valueReference="41" description="Rotation from {B} to {O}, row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="R[2,2]" valueReference="42" description="Rotation from {B} to {O}, row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="R[2,3]" valueReference="43" description="Rotation from {B} to {O}, row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="R[3,1]" valueReference="44" description="Rotation from {B} to {O}, row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="R[3,2]" valueReference="45" description="Rotation from {B} to {O}, row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="R[3,3]" valueReference="46" description="Rotation from {B} to {O}, row-major" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="y[1]" valueReference="47" description="Tool-tip position y = x + R d, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="y[2]" valueReference="48" description="Tool-tip position y = x + R d, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="y[3]" valueReference="49" description="Tool-tip position y = x + R d, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="y_dot[1]" valueReference="50" description="Tool-tip velocity, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="y_dot[2]" valueReference="51" description="Tool-tip velocity, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="y_dot[3]" valueReference="52" description="Tool-tip velocity, in {O}" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="roll" valueReference="53" description="Roll angle (ZYX Euler) of R" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="pitch" valueReference="54" description="Pitch angle (ZYX Euler) of R" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="yaw" valueReference="55" description="Yaw angle (ZYX Euler) of R" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="diverged" valueReference="56" description="True once the motion escaped (non-finite state or |w| &gt; max_angular_rate); the state is the last good one" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="q[1]" valueReference="57" description="Attitude quaternion (scalar first) as integrated; R is the rotation of q/|q|" causality="local" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="q[2]" valueReference="58" description="Attitude quaternion (scalar first) as integrated; R is the rotation of q/|q|" causality="local" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="q[3]" valueReference="59" description="Attitude quaternion (scalar first) as integrated; R is the rotation of q/|q|" causality="local" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="q[4]" valueReference="60" description="Attitude quaternion (scalar first) as integrated; R is the rotation of q/|q|" causality="local" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="der(x[1])" valueReference="61" description="Time derivative of x" causality="local" variability="continuous">
      <Real derivative="30" unit="m/s"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="der(x[2])" valueReference="62" description="Time derivative of x" causality="local" variability="continuous">
      <Real derivative="31" unit="m/s"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="der(x[3])" valueReference="63" description="Time derivative of x" causality="local" variability="continuous">
      <Real derivative="32" unit="m/s"/>
    </ScalarVariable>
    <!-- 65 -->
    <ScalarVariable name="der(v[1])" valueReference="64" description="Time derivative of v, (1)" causality="local" variability="continuous">
      <Real derivative="33" unit="m/s2"/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="der(v[2])" valueReference="65" description="Time derivative of v, (1)" causality="local" variability="continuous">
      <Real derivative="34" unit="m/s2"/>
    </ScalarVariable>
    <!-- 67 -->
    <ScalarVariable name="der(v[3])" valueReference="66" description="Time derivative of v, (1)" causality="local" variability="continuous">
      <Real derivative="35" unit="m/s2"/>
    </ScalarVariable>
    <!-- 68 -->
    <ScalarVariable name="der(q[1])" valueReference="67" description="Time derivative of q: ½ q ⊗ (0, w)" causality="local" variability="continuous">
      <Real derivative="58" unit="1/s"/>
    </ScalarVariable>
    <!-- 69 -->
    <ScalarVariable name="der(q[2])" valueReference="68" description="Time derivative of q: ½ q ⊗ (0, w)" causality="local" variability="continuous">
      <Real derivative="59" unit="1/s"/>
    </ScalarVariable>
    <!-- 70 -->
    <ScalarVariable name="der(q[3])" valueReference="69" description="Time derivative of q: ½ q ⊗ (0, w)" causality="local" variability="continuous">
      <Real derivative="60" unit="1/s"/>
    </ScalarVariable>
    <!-- 71 -->
    <ScalarVariable name="der(q[4])" valueReference="70" description="Time derivative of q: ½ q ⊗ (0, w)" causality="local" variability="continuous">
      <Real derivative="61" unit="1/s"/>
    </ScalarVariable>
    <!-- 72 -->
    <ScalarVariable name="der(w[1])" valueReference="71" description="Time derivative of w, (2) with (4)" causality="local" variability="continuous">
      <Real derivative="36" unit="rad/s2"/>
    </ScalarVariable>
    <!-- 73 -->
    <ScalarVariable name="der(w[2])" valueReference="72" description="Time derivative of w, (2) with (4)" causality="local" variability="continuous">
      <Real derivative="37" unit="rad/s2"/>
    </ScalarVariable>
    <!-- 74 -->
    <ScalarVariable name="der(w[3])" valueReference="73" description="Time derivative of w, (2) with (4)" causality="local" variability="continuous">
      <Real derivative="38" unit="rad/s2"/>
    </ScalarVariable>
    <!-- 75 -->
    <ScalarVariable name="escape_indicator" valueReference="74" description="Event indicator of the escape (Prop. 2), max_angular_rate - |w|: where it reaches 0 the simulation ends" causality="local" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 76 -->
    <ScalarVariable name="x_start[1]" valueReference="75" description="Initial centre-of-mass position, in {O} (NED); a start value written to x[i] wins over x_start[i]" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 77 -->
    <ScalarVariable name="x_start[2]" valueReference="76" description="Initial centre-of-mass position, in {O} (NED); a start value written to x[i] wins over x_start[i]" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 78 -->
    <ScalarVariable name="x_start[3]" valueReference="77" description="Initial centre-of-mass position, in {O} (NED); a start value written to x[i] wins over x_start[i]" causality="parameter" variability="fixed">
      <Real unit="m" start="-1"/>
    </ScalarVariable>
    <!-- 79 -->
    <ScalarVariable name="v_start[1]" valueReference="78" description="Initial centre-of-mass velocity, in {O}; a start value written to v[i] wins over v_start[i]" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 80 -->
    <ScalarVariable name="v_start[2]" valueReference="79" description="Initial centre-of-mass velocity, in {O}; a start value written to v[i] wins over v_start[i]" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 81 -->
    <ScalarVariable name="v_start[3]" valueReference="80" description="Initial centre-of-mass velocity, in {O}; a start value written to v[i] wins over v_start[i]" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- 82 -->
    <ScalarVariable name="w_start[1]" valueReference="81" description="Initial angular velocity of {B}, in {B}; a start value written to w[i] wins over w_start[i]" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- 83 -->
    <ScalarVariable name="w_start[2]" valueReference="82" description="Initial angular velocity of {B}, in {B}; a start value written to w[i] wins over w_start[i]" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- 84 -->
    <ScalarVariable name="w_start[3]" valueReference="83" description="Initial angular velocity of {B}, in {B}; a start value written to w[i] wins over w_start[i]" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- 85 -->
    <ScalarVariable name="body_force[1]" valueReference="84" description="Rotor force off -D (the part not along the thrust axis), in {B}; 0 for rotors that all push along -D" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- 86 -->
    <ScalarVariable name="body_force[2]" valueReference="85" description="Rotor force off -D (the part not along the thrust axis), in {B}; 0 for rotors that all push along -D" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- 87 -->
    <ScalarVariable name="body_force[3]" valueReference="86" description="Rotor force off -D (the part not along the thrust axis), in {B}; 0 for rotors that all push along -D" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="30" dependencies="30" dependenciesKind="dependent"/>
      <Unknown index="31" dependencies="31" dependenciesKind="dependent"/>
      <Unknown index="32" dependencies="32" dependenciesKind="dependent"/>
      <Unknown index="33" dependencies="33" dependenciesKind="dependent"/>
      <Unknown index="34" dependencies="34" dependenciesKind="dependent"/>
      <Unknown index="35" dependencies="35" dependenciesKind="dependent"/>
      <Unknown index="36" dependencies="36" dependenciesKind="dependent"/>
      <Unknown index="37" dependencies="37" dependenciesKind="dependent"/>
      <Unknown index="38" dependencies="38" dependenciesKind="dependent"/>
      <Unknown index="39" dependencies="58 59 60 61" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="40" dependencies="58 59 60 61" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="41" dependencies="58 59 60 61" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="42" dependencies="58 59 60 61" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="43" dependencies="58 59 60 61" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="44" dependencies="58 59 60 61" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="45" dependencies="58 59 60 61" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="46" dependencies="58 59 60 61" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="47" dependencies="58 59 60 61" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="48" dependencies="30 58 59 60 61" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="49" dependencies="31 58 59 60 61" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="50" dependencies="32 58 59 60 61" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="51" dependencies="33 36 37 38 58 59 60 61" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="52" dependencies="34 36 37 38 58 59 60 61" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="53" dependencies="35 36 37 38 58 59 60 61" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="54" dependencies="58 59 60 61" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="55" dependencies="58 59 60 61" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="56" dependencies="58 59 60 61" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="57" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="62" dependencies="33" dependenciesKind="dependent"/>
      <Unknown index="63" dependencies="34" dependenciesKind="dependent"/>
      <Unknown index="64" dependencies="35" dependenciesKind="dependent"/>
      <Unknown index="65" dependencies="20 24 58 59 60 61 85 86 87" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="66" dependencies="20 25 58 59 60 61 85 86 87" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="67" dependencies="20 26 58 59 60 61 85 86 87" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="68" dependencies="36 37 38 59 60 61" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="69" dependencies="36 37 38 58 60 61" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="70" dependencies="36 37 38 58 59 61" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="71" dependencies="36 37 38 58 59 60" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="72" dependencies="21 22 23 24 25 26 27 28 29 36 37 38 58 59 60 61" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="73" dependencies="21 22 23 24 25 26 27 28 29 36 37 38 58 59 60 61" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="74" dependencies="21 22 23 24 25 26 27 28 29 36 37 38 58 59 60 61" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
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
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>

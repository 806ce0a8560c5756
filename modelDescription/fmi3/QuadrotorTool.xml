<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="QuadrotorTool"
  instantiationToken="{2d5db40b-cef8-8908-4ac0-d773f49574ef}"
  description="Quadrotor with a rigidly attached tool (Lee &amp; Ha, eqs. (1), (2), (4)): rigid body on SE(3), RK4"
  generationTool="quadtool-fmu 0.1.0"
  version="1.0.0"
  copyright="Copyright (c) the quadtool-fmu developers"
  license="MIT OR Apache-2.0; texts in documentation/licenses/"
  variableNamingConvention="structured">
  <ModelExchange
    modelIdentifier="QuadrotorTool"
    canBeInstantiatedOnlyOncePerProcess="false"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"
    providesDirectionalDerivatives="true"
    providesAdjointDerivatives="false"
    providesPerElementDependencies="false"
    needsCompletedIntegratorStep="false"
    providesEvaluateDiscreteStates="false"/>
  <CoSimulation
    modelIdentifier="QuadrotorTool"
    canBeInstantiatedOnlyOncePerProcess="false"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"
    providesDirectionalDerivatives="true"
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
  <TypeDefinitions>
    <Float64Type name="1/s" unit="1/s"/>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="kg.m2" unit="kg.m2"/>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="rad, displayed in deg" unit="rad" displayUnit="deg"/>
    <Float64Type name="rad/s" unit="rad/s"/>
    <Float64Type name="rad/s2" unit="rad/s2"/>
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
    <Float64 name="m" valueReference="1" description="Mass of the vehicle with its tool" causality="parameter" variability="fixed" declaredType="kg" min="0" start="1"/>
    <Float64 name="J" valueReference="2" description="Rotational inertia J about the centre of mass, in {B}; symmetric positive definite" causality="parameter" variability="fixed" declaredType="kg.m2" start="0.02 0 0 0 0.02 0 0 0 0.04">
      <Dimension start="3"/>
      <Dimension start="3"/>
    </Float64>
    <Float64 name="d" valueReference="3" description="Tool-tip offset d from the centre of mass, in {B} (d3 &lt; 0: tool tip above the centre of mass)" causality="parameter" variability="fixed" declaredType="m" start="0.3 0 -0.2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="g" valueReference="4" description="Gravitational acceleration, along +D" causality="parameter" variability="fixed" declaredType="m/s2" min="0" start="9.81"/>
    <Float64 name="roll_start" valueReference="5" description="Initial roll angle (ZYX Euler)" causality="parameter" variability="fixed" declaredType="rad, displayed in deg" start="0"/>
    <Float64 name="pitch_start" valueReference="6" description="Initial pitch angle (ZYX Euler)" causality="parameter" variability="fixed" declaredType="rad, displayed in deg" start="0"/>
    <Float64 name="yaw_start" valueReference="7" description="Initial yaw angle (ZYX Euler)" causality="parameter" variability="fixed" declaredType="rad, displayed in deg" start="0"/>
    <Float64 name="max_angular_rate" valueReference="8" description="Escape threshold: |w| above it ends the simulation at the escape, with diverged = true and the last good state kept" causality="parameter" variability="fixed" declaredType="rad/s" min="0" start="50"/>
    <Float64 name="max_internal_step" valueReference="9" description="Longest internal RK4 step; each communication step is split into equal sub-steps no longer than this" causality="parameter" variability="fixed" declaredType="s" min="1e-7" start="0.001"/>
    <Float64 name="lambda" valueReference="10" description="Thrust, along -D of {B}" causality="input" variability="continuous" declaredType="N" start="0"/>
    <Float64 name="tau" valueReference="11" description="Control torque, in {B}" causality="input" variability="continuous" declaredType="N.m" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="f_e" valueReference="12" description="Worksite force on the tool tip, in {O}" causality="input" variability="continuous" declaredType="N" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tau_e" valueReference="13" description="Worksite torque on the tool, in {O}" causality="input" variability="continuous" declaredType="N.m" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="x" valueReference="14" description="Centre-of-mass position, in {O} (NED)" causality="output" variability="continuous" initial="exact" declaredType="m" start="0 0 -1">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="v" valueReference="15" description="Centre-of-mass velocity, in {O}" causality="output" variability="continuous" initial="exact" declaredType="m/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="w" valueReference="16" description="Angular velocity of {B} relative to {O}, in {B}" causality="output" variability="continuous" initial="exact" declaredType="rad/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="R" valueReference="17" description="Rotation from {B} to {O}, row-major" causality="output" variability="continuous" initial="calculated">
      <Dimension start="3"/>
      <Dimension start="3"/>
    </Float64>
    <Float64 name="y" valueReference="18" description="Tool-tip position y = x + R d, in {O}" causality="output" variability="continuous" initial="calculated" declaredType="m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="y_dot" valueReference="19" description="Tool-tip velocity, in {O}" causality="output" variability="continuous" initial="calculated" declaredType="m/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="roll" valueReference="20" description="Roll angle (ZYX Euler) of R" causality="output" variability="continuous" initial="calculated" declaredType="rad, displayed in deg"/>
    <Float64 name="pitch" valueReference="21" description="Pitch angle (ZYX Euler) of R" causality="output" variability="continuous" initial="calculated" declaredType="rad, displayed in deg"/>
    <Float64 name="yaw" valueReference="22" description="Yaw angle (ZYX Euler) of R" causality="output" variability="continuous" initial="calculated" declaredType="rad, displayed in deg"/>
    <Boolean name="diverged" valueReference="23" description="True once the motion escaped (non-finite state or |w| &gt; max_angular_rate); the state is the last good one" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="q" valueReference="24" description="Attitude quaternion (scalar first) as integrated; R is the rotation of q/|q|" causality="local" variability="continuous">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="der(x)" valueReference="25" description="Time derivative of x" causality="local" variability="continuous" derivative="14" declaredType="m/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="der(v)" valueReference="26" description="Time derivative of v, (1)" causality="local" variability="continuous" derivative="15" declaredType="m/s2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="der(q)" valueReference="27" description="Time derivative of q: ½ q ⊗ (0, w)" causality="local" variability="continuous" derivative="24" declaredType="1/s">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="der(w)" valueReference="28" description="Time derivative of w, (2) with (4)" causality="local" variability="continuous" derivative="16" declaredType="rad/s2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="escape_indicator" valueReference="29" description="Event indicator of the escape (Prop. 2), max_angular_rate - |w|: where it reaches 0 the simulation ends" causality="local" variability="continuous" declaredType="rad/s"/>
    <Float64 name="x_start" valueReference="30" description="Initial centre-of-mass position, in {O} (NED); a start value written to x[i] wins over x_start[i]" causality="parameter" variability="fixed" declaredType="m" start="0 0 -1">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="v_start" valueReference="31" description="Initial centre-of-mass velocity, in {O}; a start value written to v[i] wins over v_start[i]" causality="parameter" variability="fixed" declaredType="m/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="w_start" valueReference="32" description="Initial angular velocity of {B}, in {B}; a start value written to w[i] wins over w_start[i]" causality="parameter" variability="fixed" declaredType="rad/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="body_force" valueReference="33" description="Rotor force off -D (the part not along the thrust axis), in {B}; 0 for rotors that all push along -D" causality="input" variability="continuous" declaredType="N" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="14" dependencies="14" dependenciesKind="dependent"/>
    <Output valueReference="15" dependencies="15" dependenciesKind="dependent"/>
    <Output valueReference="16" dependencies="16" dependenciesKind="dependent"/>
    <Output valueReference="17" dependencies="24" dependenciesKind="dependent"/>
    <Output valueReference="18" dependencies="14 24" dependenciesKind="dependent dependent"/>
    <Output valueReference="19" dependencies="15 16 24" dependenciesKind="dependent dependent dependent"/>
    <Output valueReference="20" dependencies="24" dependenciesKind="dependent"/>
    <Output valueReference="21" dependencies="24" dependenciesKind="dependent"/>
    <Output valueReference="22" dependencies="24" dependenciesKind="dependent"/>
    <Output valueReference="23" dependencies=""/>
    <ContinuousStateDerivative valueReference="25" dependencies="15" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="26" dependencies="10 12 24 33" dependenciesKind="dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="27" dependencies="16 24" dependenciesKind="dependent dependent"/>
    <ContinuousStateDerivative valueReference="28" dependencies="11 12 13 16 24" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="17"/>
    <InitialUnknown valueReference="18"/>
    <InitialUnknown valueReference="19"/>
    <InitialUnknown valueReference="20"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="22"/>
    <InitialUnknown valueReference="23"/>
    <InitialUnknown valueReference="24"/>
    <InitialUnknown valueReference="25"/>
    <InitialUnknown valueReference="26"/>
    <InitialUnknown valueReference="27"/>
    <InitialUnknown valueReference="28"/>
    <EventIndicator valueReference="29" dependencies="16" dependenciesKind="dependent"/>
  </ModelStructure>
</fmiModelDescription>

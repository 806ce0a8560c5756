<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="RotorMixer"
  instantiationToken="{0f4abb25-34ac-661d-ce28-b018c7242b34}"
  description="Rotor mixer (beyond the paper): quad X, hexa X, tilted hexa or custom rotors with thrust limits, a give-up order or bounded weighted least-squares allocation and a first-order motor lag, between controller and plant"
  generationTool="quadtool-fmu 0.1.0"
  version="1.0.0"
  copyright="Copyright (c) the quadtool-fmu developers"
  license="MIT OR Apache-2.0; texts in documentation/licenses/"
  variableNamingConvention="structured">
  <CoSimulation
    modelIdentifier="RotorMixer"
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
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="rad, displayed in deg" unit="rad" displayUnit="deg"/>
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
    <Float64 name="arm_length" valueReference="1" description="Distance l of each rotor from the centre of mass (layouts 1-3); rotor i at l (cos psi_i, sin psi_i, 0) in {B}" causality="parameter" variability="fixed" declaredType="m" min="0" start="0.2"/>
    <Float64 name="yaw_coefficient" valueReference="2" description="Drag torque per unit thrust c_tau: rotor i turns the body with -s_i c_tau f_i a_i (quad X: s_i c_tau f_i about D, s = (+1, -1, +1, -1))" causality="parameter" variability="fixed" declaredType="m" min="0" start="0.016"/>
    <Float64 name="f_min" valueReference="3" description="Least thrust of one rotor (below 0: rotors that pull too, accepted with a warning)" causality="parameter" variability="fixed" declaredType="N" start="0"/>
    <Float64 name="f_max" valueReference="4" description="Greatest thrust of one rotor, above f_min" causality="parameter" variability="fixed" declaredType="N" start="6"/>
    <Float64 name="motor_time_constant" valueReference="5" description="Motor time constant T_m of the first-order lag f(t+h) = f_c + (f(t) - f_c) exp(-h/T_m); 0: the rotors follow at once" causality="parameter" variability="fixed" declaredType="s" min="0" start="0.02"/>
    <Float64 name="lambda_d" valueReference="6" description="Commanded thrust, along -D of {B}" causality="input" variability="continuous" declaredType="N" start="0"/>
    <Float64 name="tau_d" valueReference="7" description="Commanded torque, in {B}" causality="input" variability="continuous" declaredType="N.m" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="lambda" valueReference="8" description="Thrust the rotors deliver, along -D (B f)" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="tau" valueReference="9" description="Torque the rotors deliver (B f), in {B}" causality="output" variability="continuous" initial="calculated" declaredType="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="f_rotor" valueReference="10" description="Thrust of each rotor (0 past the layout's rotor count)" causality="output" variability="continuous" initial="calculated" declaredType="N">
      <Dimension start="8"/>
    </Float64>
    <Boolean name="saturated" valueReference="11" description="True when the allocation of the current command had to give part of it up" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="give_up" valueReference="12" description="What the allocation of the current command gave up: allocation 1, the stage of its order: 0 nothing, 1 part of the yaw torque, 2 all yaw and part of roll/pitch, 3 all torque and the thrust clamped; allocation 2: 0 nothing, 4 part of the command (see unallocated)" causality="output" variability="discrete" initial="calculated" min="0" max="4"/>
    <Int32 name="layout" valueReference="13" description="Rotor layout: 1 = quad X (psi_i = 45 + 90 (i-1) deg, axes -D), 2 = hexa X (psi_i = 30 + 60 (i-1) deg, axes -D, spins alternating), 3 = tilted hexa (hexa X, each axis tilted about its arm by +tilt, -tilt, ...), 4 = custom (rotor_count, rotor_position, rotor_axis, rotor_spin)" causality="parameter" variability="fixed" min="1" max="4" start="1"/>
    <Int32 name="allocation" valueReference="14" description="Allocation: 1 = closed-form inverse with the give-up order yaw, roll/pitch, thrust (quad X only); 2 = bounded weighted least squares: minimise |W (B f - v_d)|^2 + eps |f - f_0|^2 over f_min &lt;= f &lt;= f_max, v = (lambda, tau1, tau2, tau3, F1, F2), solved exactly by an active-set method" causality="parameter" variability="fixed" min="1" max="2" start="1"/>
    <Float64 name="tilt" valueReference="15" description="Tilt of each axis of the tilted hexa (layout 3) about its arm, alternating in sign with the spin" causality="parameter" variability="fixed" declaredType="rad, displayed in deg" start="0"/>
    <Float64 name="weight_thrust" valueReference="16" description="Allocation 2: weight of the thrust error in W" causality="parameter" variability="fixed" min="0" start="100"/>
    <Float64 name="weight_roll_pitch" valueReference="17" description="Allocation 2: weight of the roll and pitch torque errors in W" causality="parameter" variability="fixed" min="0" start="1000"/>
    <Float64 name="weight_yaw" valueReference="18" description="Allocation 2: weight of the yaw torque error in W" causality="parameter" variability="fixed" min="0" start="1"/>
    <Float64 name="weight_lateral" valueReference="19" description="Allocation 2: weight of the lateral force (F1, F2; commanded 0) in W" causality="parameter" variability="fixed" min="0" start="100"/>
    <Float64 name="motor_time_constant_down" valueReference="20" description="Spin-down time constant: the lag of a rotor whose command is below its thrust; negative: motor_time_constant" causality="parameter" variability="fixed" declaredType="s" start="-1"/>
    <Int32 name="rotor_count" valueReference="21" description="Layout 4: number of rotors, 1 to 8" causality="parameter" variability="fixed" min="1" max="8" start="4"/>
    <Float64 name="rotor_position" valueReference="22" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed" declaredType="m" start="0.14142135623730953 0.1414213562373095 0 -0.1414213562373095 0.14142135623730953 0 -0.14142135623730953 -0.1414213562373095 0 0.14142135623730948 -0.14142135623730953 0 0 0 0 0 0 0 0 0 0 0 0 0">
      <Dimension start="8"/>
      <Dimension start="3"/>
    </Float64>
    <Float64 name="rotor_axis" valueReference="23" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed" start="0 0 -1 0 0 -1 0 0 -1 0 0 -1 0 0 0 0 0 0 0 0 0 0 0 0">
      <Dimension start="8"/>
      <Dimension start="3"/>
    </Float64>
    <Float64 name="rotor_spin" valueReference="24" description="Layout 4: spin s_i of each rotor, +1 or -1" causality="parameter" variability="fixed" start="1 -1 1 -1 0 0 0 0">
      <Dimension start="8"/>
    </Float64>
    <Float64 name="body_force" valueReference="25" description="Rotor force off -D (the part not along the thrust axis), in {B}; 0 for rotors that all push along -D" causality="output" variability="continuous" initial="calculated" declaredType="N">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="unallocated" valueReference="26" description="What the allocation gave up, before the lag: (lambda_d, tau_d) minus the allocated (lambda, tau)" causality="output" variability="continuous" initial="calculated" declaredType="N">
      <Dimension start="4"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="8" dependencies="6 7" dependenciesKind="dependent dependent"/>
    <Output valueReference="9" dependencies="6 7" dependenciesKind="dependent dependent"/>
    <Output valueReference="10" dependencies="6 7" dependenciesKind="dependent dependent"/>
    <Output valueReference="11" dependencies="6 7" dependenciesKind="dependent dependent"/>
    <Output valueReference="12" dependencies="6 7" dependenciesKind="dependent dependent"/>
    <Output valueReference="25" dependencies="6 7" dependenciesKind="dependent dependent"/>
    <Output valueReference="26" dependencies="6 7" dependenciesKind="dependent dependent"/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="25"/>
    <InitialUnknown valueReference="26"/>
  </ModelStructure>
</fmiModelDescription>

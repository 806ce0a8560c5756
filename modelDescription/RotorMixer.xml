<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="RotorMixer"
  guid="{6458d7d4-ed28-f879-3af3-d288b9e74a6a}"
  description="Rotor mixer (beyond the paper): quad X, hexa X, tilted hexa or custom rotors with thrust limits, a give-up order or bounded weighted least-squares allocation and a first-order motor lag, between controller and plant"
  generationTool="quadtool-fmu 0.1.0"
  version="1.0.0"
  copyright="Copyright (c) the quadtool-fmu developers"
  license="MIT OR Apache-2.0; texts in documentation/licenses/"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="RotorMixer"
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
    <ScalarVariable name="arm_length" valueReference="0" description="Distance l of each rotor from the centre of mass (layouts 1-3); rotor i at l (cos psi_i, sin psi_i, 0) in {B}" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0.2"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="yaw_coefficient" valueReference="1" description="Drag torque per unit thrust c_tau: rotor i turns the body with -s_i c_tau f_i a_i (quad X: s_i c_tau f_i about D, s = (+1, -1, +1, -1))" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0.016"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="f_min" valueReference="2" description="Least thrust of one rotor (below 0: rotors that pull too, accepted with a warning)" causality="parameter" variability="fixed">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="f_max" valueReference="3" description="Greatest thrust of one rotor, above f_min" causality="parameter" variability="fixed">
      <Real unit="N" start="6"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="motor_time_constant" valueReference="4" description="Motor time constant T_m of the first-order lag f(t+h) = f_c + (f(t) - f_c) exp(-h/T_m); 0: the rotors follow at once" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="0.02"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="lambda_d" valueReference="5" description="Commanded thrust, along -D of {B}" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="tau_d[1]" valueReference="6" description="Commanded torque, in {B}" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="tau_d[2]" valueReference="7" description="Commanded torque, in {B}" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="tau_d[3]" valueReference="8" description="Commanded torque, in {B}" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="lambda" valueReference="9" description="Thrust the rotors deliver, along -D (B f)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="tau[1]" valueReference="10" description="Torque the rotors deliver (B f), in {B}" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="tau[2]" valueReference="11" description="Torque the rotors deliver (B f), in {B}" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="tau[3]" valueReference="12" description="Torque the rotors deliver (B f), in {B}" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="f_rotor[1]" valueReference="13" description="Thrust of each rotor (0 past the layout's rotor count)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="f_rotor[2]" valueReference="14" description="Thrust of each rotor (0 past the layout's rotor count)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="f_rotor[3]" valueReference="15" description="Thrust of each rotor (0 past the layout's rotor count)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="f_rotor[4]" valueReference="16" description="Thrust of each rotor (0 past the layout's rotor count)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="f_rotor[5]" valueReference="17" description="Thrust of each rotor (0 past the layout's rotor count)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="f_rotor[6]" valueReference="18" description="Thrust of each rotor (0 past the layout's rotor count)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="f_rotor[7]" valueReference="19" description="Thrust of each rotor (0 past the layout's rotor count)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="f_rotor[8]" valueReference="20" description="Thrust of each rotor (0 past the layout's rotor count)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="saturated" valueReference="21" description="True when the allocation of the current command had to give part of it up" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="give_up" valueReference="22" description="What the allocation of the current command gave up: allocation 1, the stage of its order: 0 nothing, 1 part of the yaw torque, 2 all yaw and part of roll/pitch, 3 all torque and the thrust clamped; allocation 2: 0 nothing, 4 part of the command (see unallocated)" causality="output" variability="discrete" initial="calculated">
      <Integer min="0" max="4"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="layout" valueReference="23" description="Rotor layout: 1 = quad X (psi_i = 45 + 90 (i-1) deg, axes -D), 2 = hexa X (psi_i = 30 + 60 (i-1) deg, axes -D, spins alternating), 3 = tilted hexa (hexa X, each axis tilted about its arm by +tilt, -tilt, ...), 4 = custom (rotor_count, rotor_position, rotor_axis, rotor_spin)" causality="parameter" variability="fixed">
      <Integer min="1" max="4" start="1"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="allocation" valueReference="24" description="Allocation: 1 = closed-form inverse with the give-up order yaw, roll/pitch, thrust (quad X only); 2 = bounded weighted least squares: minimise |W (B f - v_d)|^2 + eps |f - f_0|^2 over f_min &lt;= f &lt;= f_max, v = (lambda, tau1, tau2, tau3, F1, F2), solved exactly by an active-set method" causality="parameter" variability="fixed">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="tilt" valueReference="25" description="Tilt of each axis of the tilted hexa (layout 3) about its arm, alternating in sign with the spin" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="weight_thrust" valueReference="26" description="Allocation 2: weight of the thrust error in W" causality="parameter" variability="fixed">
      <Real min="0" start="100"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="weight_roll_pitch" valueReference="27" description="Allocation 2: weight of the roll and pitch torque errors in W" causality="parameter" variability="fixed">
      <Real min="0" start="1000"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="weight_yaw" valueReference="28" description="Allocation 2: weight of the yaw torque error in W" causality="parameter" variability="fixed">
      <Real min="0" start="1"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="weight_lateral" valueReference="29" description="Allocation 2: weight of the lateral force (F1, F2; commanded 0) in W" causality="parameter" variability="fixed">
      <Real min="0" start="100"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="motor_time_constant_down" valueReference="30" description="Spin-down time constant: the lag of a rotor whose command is below its thrust; negative: motor_time_constant" causality="parameter" variability="fixed">
      <Real unit="s" start="-1"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="rotor_count" valueReference="31" description="Layout 4: number of rotors, 1 to 8" causality="parameter" variability="fixed">
      <Integer min="1" max="8" start="4"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="rotor_position[1,1]" valueReference="32" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0.14142135623730953"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="rotor_position[1,2]" valueReference="33" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0.1414213562373095"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="rotor_position[1,3]" valueReference="34" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="rotor_position[2,1]" valueReference="35" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.1414213562373095"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="rotor_position[2,2]" valueReference="36" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0.14142135623730953"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="rotor_position[2,3]" valueReference="37" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="rotor_position[3,1]" valueReference="38" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.14142135623730953"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="rotor_position[3,2]" valueReference="39" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.1414213562373095"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="rotor_position[3,3]" valueReference="40" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="rotor_position[4,1]" valueReference="41" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0.14142135623730948"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="rotor_position[4,2]" valueReference="42" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="-0.14142135623730953"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="rotor_position[4,3]" valueReference="43" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="rotor_position[5,1]" valueReference="44" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="rotor_position[5,2]" valueReference="45" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="rotor_position[5,3]" valueReference="46" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="rotor_position[6,1]" valueReference="47" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="rotor_position[6,2]" valueReference="48" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="rotor_position[6,3]" valueReference="49" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="rotor_position[7,1]" valueReference="50" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="rotor_position[7,2]" valueReference="51" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="rotor_position[7,3]" valueReference="52" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="rotor_position[8,1]" valueReference="53" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="rotor_position[8,2]" valueReference="54" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="rotor_position[8,3]" valueReference="55" description="Layout 4: position p_i of each rotor in {B}, row i" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="rotor_axis[1,1]" valueReference="56" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="rotor_axis[1,2]" valueReference="57" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="rotor_axis[1,3]" valueReference="58" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="-1"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="rotor_axis[2,1]" valueReference="59" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="rotor_axis[2,2]" valueReference="60" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="rotor_axis[2,3]" valueReference="61" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="-1"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="rotor_axis[3,1]" valueReference="62" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="rotor_axis[3,2]" valueReference="63" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 65 -->
    <ScalarVariable name="rotor_axis[3,3]" valueReference="64" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="-1"/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="rotor_axis[4,1]" valueReference="65" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 67 -->
    <ScalarVariable name="rotor_axis[4,2]" valueReference="66" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 68 -->
    <ScalarVariable name="rotor_axis[4,3]" valueReference="67" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="-1"/>
    </ScalarVariable>
    <!-- 69 -->
    <ScalarVariable name="rotor_axis[5,1]" valueReference="68" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 70 -->
    <ScalarVariable name="rotor_axis[5,2]" valueReference="69" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 71 -->
    <ScalarVariable name="rotor_axis[5,3]" valueReference="70" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 72 -->
    <ScalarVariable name="rotor_axis[6,1]" valueReference="71" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 73 -->
    <ScalarVariable name="rotor_axis[6,2]" valueReference="72" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 74 -->
    <ScalarVariable name="rotor_axis[6,3]" valueReference="73" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 75 -->
    <ScalarVariable name="rotor_axis[7,1]" valueReference="74" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 76 -->
    <ScalarVariable name="rotor_axis[7,2]" valueReference="75" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 77 -->
    <ScalarVariable name="rotor_axis[7,3]" valueReference="76" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 78 -->
    <ScalarVariable name="rotor_axis[8,1]" valueReference="77" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 79 -->
    <ScalarVariable name="rotor_axis[8,2]" valueReference="78" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 80 -->
    <ScalarVariable name="rotor_axis[8,3]" valueReference="79" description="Layout 4: thrust axis a_i of each rotor in {B}, row i (normalised; nonzero)" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 81 -->
    <ScalarVariable name="rotor_spin[1]" valueReference="80" description="Layout 4: spin s_i of each rotor, +1 or -1" causality="parameter" variability="fixed">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 82 -->
    <ScalarVariable name="rotor_spin[2]" valueReference="81" description="Layout 4: spin s_i of each rotor, +1 or -1" causality="parameter" variability="fixed">
      <Real start="-1"/>
    </ScalarVariable>
    <!-- 83 -->
    <ScalarVariable name="rotor_spin[3]" valueReference="82" description="Layout 4: spin s_i of each rotor, +1 or -1" causality="parameter" variability="fixed">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 84 -->
    <ScalarVariable name="rotor_spin[4]" valueReference="83" description="Layout 4: spin s_i of each rotor, +1 or -1" causality="parameter" variability="fixed">
      <Real start="-1"/>
    </ScalarVariable>
    <!-- 85 -->
    <ScalarVariable name="rotor_spin[5]" valueReference="84" description="Layout 4: spin s_i of each rotor, +1 or -1" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 86 -->
    <ScalarVariable name="rotor_spin[6]" valueReference="85" description="Layout 4: spin s_i of each rotor, +1 or -1" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 87 -->
    <ScalarVariable name="rotor_spin[7]" valueReference="86" description="Layout 4: spin s_i of each rotor, +1 or -1" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 88 -->
    <ScalarVariable name="rotor_spin[8]" valueReference="87" description="Layout 4: spin s_i of each rotor, +1 or -1" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 89 -->
    <ScalarVariable name="body_force[1]" valueReference="88" description="Rotor force off -D (the part not along the thrust axis), in {B}; 0 for rotors that all push along -D" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 90 -->
    <ScalarVariable name="body_force[2]" valueReference="89" description="Rotor force off -D (the part not along the thrust axis), in {B}; 0 for rotors that all push along -D" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 91 -->
    <ScalarVariable name="body_force[3]" valueReference="90" description="Rotor force off -D (the part not along the thrust axis), in {B}; 0 for rotors that all push along -D" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 92 -->
    <ScalarVariable name="unallocated[1]" valueReference="91" description="What the allocation gave up, before the lag: (lambda_d, tau_d) minus the allocated (lambda, tau)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 93 -->
    <ScalarVariable name="unallocated[2]" valueReference="92" description="What the allocation gave up, before the lag: (lambda_d, tau_d) minus the allocated (lambda, tau)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 94 -->
    <ScalarVariable name="unallocated[3]" valueReference="93" description="What the allocation gave up, before the lag: (lambda_d, tau_d) minus the allocated (lambda, tau)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 95 -->
    <ScalarVariable name="unallocated[4]" valueReference="94" description="What the allocation gave up, before the lag: (lambda_d, tau_d) minus the allocated (lambda, tau)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="10" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="11" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="12" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="13" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="14" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="15" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="16" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="17" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="18" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="19" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="20" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="21" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="22" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="23" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="89" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="90" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="93" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="94" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="95" dependencies="6 7 8 9" dependenciesKind="dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
